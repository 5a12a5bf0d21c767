#include "ehs/core/reference/reference.hpp"

#include <cmath>
#include <stdexcept>

namespace ehs {

namespace {
constexpr ReferenceType kTypes[] = {ReferenceType::sinusoid, ReferenceType::multisine, ReferenceType::scurve,
                                    ReferenceType::step, ReferenceType::chirp, ReferenceType::csv};

decltype(auto) make(const ReferenceSpec& s) {
  using V = std::variant<Sinusoid, MultiSine, Chirp, SCurve, PrefilteredStep, TableTrajectory>;
  switch (s.type) {
    case ReferenceType::multisine: return V(std::in_place_type<MultiSine>, s.multisine());
    case ReferenceType::chirp: return V(std::in_place_type<Chirp>, s.chirp());
    case ReferenceType::scurve: return V(std::in_place_type<SCurve>, s.scurve());
    case ReferenceType::step: return V(std::in_place_type<PrefilteredStep>, s.step());
    case ReferenceType::csv: return V(std::in_place_type<TableTrajectory>, s.table);
    case ReferenceType::sinusoid: break;
  }
  return V(std::in_place_type<Sinusoid>, s.sinusoid());
}
}  // namespace

std::string_view to_string(ReferenceType type) noexcept {
  switch (type) {
    case ReferenceType::sinusoid: return "sinusoid";
    case ReferenceType::multisine: return "multisine";
    case ReferenceType::scurve: return "scurve";
    case ReferenceType::step: return "step";
    case ReferenceType::chirp: return "chirp";
    case ReferenceType::csv: return "csv";
  }
  return "sinusoid";
}

ReferenceType parse_reference_type(std::string_view name) {
  std::string names;
  for (const auto t : kTypes) {
    if (to_string(t) == name) return t;
    names.append(names.empty() ? "" : ", ").append(to_string(t));
  }
  throw std::invalid_argument("reference \"" + std::string(name) + "\": must be one of " + names);
}

SinusoidParams ReferenceSpec::sinusoid() const noexcept {
  return {offset_m, amplitude_m, frequency_hz, phase_rad};
}
MultiSineParams ReferenceSpec::multisine() const {
  return {offset_m, amplitudes_m, frequencies_hz, phases_rad};
}
ChirpParams ReferenceSpec::chirp() const noexcept {
  return {offset_m, amplitude_m, frequency_hz, end_frequency_hz, sweep_duration_s, phase_rad};
}
SCurveParams ReferenceSpec::scurve() const {
  return {waypoints_m, dwell_s, max_velocity_m_s, max_acceleration_m_s2, max_jerk_m_s3};
}
PrefilteredStepParams ReferenceSpec::step() const { return {waypoints_m, dwell_s, prefilter_bandwidth_rad_s}; }

void ReferenceSpec::validate(check::Problems& problems) const {
  switch (type) {
    case ReferenceType::sinusoid: sinusoid().validate(problems); break;
    case ReferenceType::multisine: multisine().validate(problems); break;
    case ReferenceType::chirp: chirp().validate(problems); break;
    case ReferenceType::scurve: scurve().validate(problems); break;
    case ReferenceType::step: step().validate(problems); break;
    case ReferenceType::csv:
      if (file.empty()) {
        problems.add_text("reference.file", "\"\"", "reference.type = \"csv\" needs the CSV file of t, y_d");
      } else {
        table.validate(problems, file);
      }
      break;
  }
}

void ReferenceSpec::validate() const { check::throw_if_invalid(*this); }

Reference::Reference(const ReferenceSpec& spec) : type_(spec.type), v_(make(spec)) {}

double Reference::cycle_s() const noexcept {
  return std::visit(
      [](const auto& r) noexcept -> double {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, Sinusoid>) {
          return r.params().frequency_hz > 0.0 ? 1.0 / r.params().frequency_hz : 0.0;
        } else if constexpr (std::is_same_v<T, TableTrajectory>) {
          return 0.0;
        } else {
          return r.cycle_s();
        }
      },
      v_);
}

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
