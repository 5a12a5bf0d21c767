#include "ehs/core/reference/reference.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ehs {

namespace {

template <class... Ks>
constexpr std::array<std::string_view, sizeof...(Ks)> names(TypeList<Ks...> /*registry*/) noexcept {
  return {Ks::kName...};
}
template <class... Ks>
constexpr std::array<std::string_view, sizeof...(Ks)> descriptions(TypeList<Ks...> /*registry*/) noexcept {
  return {Ks::kDescription...};
}
constexpr auto kNames = names(ReferenceRegistry{});
constexpr auto kDescriptions = descriptions(ReferenceRegistry{});

template <class Kind>
concept ChecksHorizon = requires(const typename Kind::Params& p, check::Problems& problems) {
  p.validate_horizon(problems, 1.0);
};

using Variant = typename detail::ReferenceParts<ReferenceRegistry>::Variant;

// The i-th kind's action, as a table of functions built from the registry.
template <class... Ks>
Variant make_reference_by_index(const ReferenceSpec& s, TypeList<Ks...> /*registry*/) {
  using Make = Variant (*)(const ReferenceSpec&);
  static constexpr Make kMakers[] = {
      [](const ReferenceSpec& spec) { return Variant(std::in_place_type<Ks>, spec.params_of<Ks>()); }...};
  return kMakers[s.type.index()](s);
}

template <class... Ks>
void validate_by_index(const ReferenceSpec& s, check::Problems& problems, double duration_s,
                       TypeList<Ks...> /*registry*/) {
  using Check = void (*)(const ReferenceSpec&, check::Problems&, double);
  static constexpr Check kChecks[] = {[](const ReferenceSpec& spec, check::Problems& p, double t) {
    const auto& params = spec.params_of<Ks>();
    if (t < 0.0) {
      params.validate(p);
    } else if constexpr (ChecksHorizon<Ks>) {
      params.validate_horizon(p, t);
    }
  }...};
  kChecks[s.type.index()](s, problems, duration_s);
}

}  // namespace

std::string_view ReferenceType::name() const noexcept { return kNames[index()]; }
std::string_view ReferenceType::description() const noexcept { return kDescriptions[index()]; }

ReferenceType parse_reference_type(std::string_view name) {
  std::string list;
  for (const auto t : ReferenceType::all()) {
    if (t.name() == name) return t;
    list.append(list.empty() ? "" : ", ").append(t.name());
  }
  throw std::invalid_argument("reference \"" + std::string(name) + "\": must be one of " + list);
}

void ReferenceSpec::validate(check::Problems& problems) const {
  validate_by_index(*this, problems, -1.0, ReferenceRegistry{});
}

void ReferenceSpec::validate() const { check::throw_if_invalid(*this); }

void ReferenceSpec::validate_horizon(check::Problems& problems, double duration_s) const {
  validate_by_index(*this, problems, duration_s, ReferenceRegistry{});
}

Reference::Reference(const ReferenceSpec& spec) : type_(spec.type), v_(make_reference_by_index(spec, ReferenceRegistry{})) {}

std::optional<StrokeExit> leaves_stroke(const Reference& ref, double duration_s, double step_s, double lower_m,
                                        double upper_m) noexcept {
  const auto n = static_cast<std::size_t>(std::ceil(duration_s / step_s));
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = std::min(duration_s, static_cast<double>(k) * step_s);
    const double y = ref.sample(t).y_m;
    if (!(y >= lower_m && y <= upper_m)) return StrokeExit{t, y};
  }
  return std::nullopt;
}

}  // namespace ehs
