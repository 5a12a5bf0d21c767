#pragma once
/// \file The reference a scenario asks for: its kind (ReferenceType, one of registry.hpp's) and
/// the parameters of every kind (ReferenceSpec), and the trajectory made from them
/// (Reference). Reference holds the concrete trajectory in a std::variant, so the loop's call
/// is a switch on the kind that the compiler sees through, not a virtual call.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <tuple>
#include <variant>
#include <vector>

#include "ehs/core/reference/registry.hpp"
#include "ehs/core/util/registry_index.hpp"
#include "ehs/core/util/type_list.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

/// A registered reference, by its place in the registry; the default is the first (the
/// paper's sinusoid).
class ReferenceType : public RegistryIndex<ReferenceType, ReferenceRegistry> {
 public:
  [[nodiscard]] std::string_view name() const noexcept;
  [[nodiscard]] std::string_view description() const noexcept;
};

[[nodiscard]] inline std::string_view to_string(ReferenceType type) noexcept { return type.name(); }
/// The kind of that name; throws std::invalid_argument listing the names.
[[nodiscard]] ReferenceType parse_reference_type(std::string_view name);

namespace detail {
template <class List>
struct ReferenceParts;
template <class... Ks>
struct ReferenceParts<TypeList<Ks...>> {
  using Params = std::tuple<typename Ks::Params...>;
  using Variant = std::variant<Ks...>;
};
}  // namespace detail

/// Every reference parameter: the kind, and each kind's Params (the [reference] section).
struct ReferenceSpec {
  ReferenceType type{};
  typename detail::ReferenceParts<ReferenceRegistry>::Params params{};

  /// The parameters of kind K, e.g. params_of<Sinusoid>().frequency_hz.
  template <class Kind>
  [[nodiscard]] typename Kind::Params& params_of() noexcept {
    return std::get<typename Kind::Params>(params);
  }
  template <class Kind>
  [[nodiscard]] const typename Kind::Params& params_of() const noexcept {
    return std::get<typename Kind::Params>(params);
  }

  /// The parameters of the chosen kind only.
  void validate(check::Problems& problems) const;
  void validate() const;
  /// What the chosen kind requires of the horizon [0, duration_s] (a table must cover it).
  void validate_horizon(check::Problems& problems, double duration_s) const;
};

class Reference {
 public:
  /// Validates `spec` (throws std::invalid_argument) and builds its trajectory.
  explicit Reference(const ReferenceSpec& spec);

  [[nodiscard]] ReferenceSample sample(double t_s) const noexcept {
    return std::visit([t_s](const auto& r) noexcept { return r.sample(t_s); }, v_);
  }
  [[nodiscard]] ReferenceType type() const noexcept { return type_; }
  /// The reference's own cycle, for the final-cycle metric e_F: the period (sinusoid 1/f,
  /// multisine 1/min f, chirp 1/f₁), the last move with its dwell (scurve), one dwell (step);
  /// 0 when it has none (csv).
  [[nodiscard]] double cycle_s() const noexcept {
    return std::visit([](const auto& r) noexcept { return r.cycle_s(); }, v_);
  }
  /// The point-to-point moves of a step or scurve reference, in time order; none for the
  /// others (a sinusoid or a table is not a sequence of moves).
  [[nodiscard]] std::vector<Move> moves() const {
    return std::visit(
        [](const auto& r) -> std::vector<Move> {
          if constexpr (requires { r.moves(); }) {
            return r.moves();
          } else {
            return {};
          }
        },
        v_);
  }

 private:
  ReferenceType type_;
  typename detail::ReferenceParts<ReferenceRegistry>::Variant v_;
};

static_assert(Trajectory<Reference>);

/// Where y_d first leaves [lower, upper] over [0, duration], sampled every step_s (and at the
/// end): the time and the value. nullopt when it stays inside.
struct StrokeExit {
  double t_s = 0.0;
  double y_m = 0.0;
};
[[nodiscard]] std::optional<StrokeExit> leaves_stroke(const Reference& ref, double duration_s, double step_s,
                                                      double lower_m, double upper_m) noexcept;

}  // namespace ehs
