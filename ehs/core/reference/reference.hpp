#pragma once
/// \file The reference a scenario asks for: its kind and parameters (ReferenceSpec, one flat
/// set of keys in [reference]) and the trajectory made from them (Reference). Reference holds
/// the concrete trajectory in a std::variant, so the loop's call is a switch on the kind that
/// the compiler sees through, not a virtual call.

#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "ehs/core/reference/chirp.hpp"
#include "ehs/core/reference/multisine.hpp"
#include "ehs/core/reference/prefiltered_step.hpp"
#include "ehs/core/reference/scurve.hpp"
#include "ehs/core/reference/sinusoid.hpp"
#include "ehs/core/reference/table.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

enum class ReferenceType { sinusoid, multisine, scurve, step, chirp, csv };

[[nodiscard]] std::string_view to_string(ReferenceType type) noexcept;
/// The inverse of to_string(); throws std::invalid_argument listing the names.
[[nodiscard]] ReferenceType parse_reference_type(std::string_view name);

/// Every reference key; each kind reads the ones its header names. The defaults are the
/// paper's sinusoid, and for the other kinds values that stay inside the paper's stroke.
struct ReferenceSpec {
  ReferenceType type = ReferenceType::sinusoid;
  // sinusoid (and the offset of multisine and chirp, the start frequency and phase of chirp)
  double offset_m = 28e-3;
  double amplitude_m = 24.5e-3;
  double frequency_hz = 0.1;
  double phase_rad = -1.5707963267948966;
  // multisine
  std::vector<double> amplitudes_m{10e-3, 5e-3, 2e-3};
  std::vector<double> frequencies_hz{0.1, 0.35, 1.1};
  std::vector<double> phases_rad{};
  // chirp
  double end_frequency_hz = 2.0;
  double sweep_duration_s = 40.0;
  // scurve and step
  std::vector<double> waypoints_m{10e-3, 50e-3, 10e-3};
  double dwell_s = 2.0;
  double max_velocity_m_s = 0.01;
  double max_acceleration_m_s2 = 0.05;
  double max_jerk_m_s3 = 0.5;
  double prefilter_bandwidth_rad_s = 20.0;
  // csv: the file as given (resolved by ehs::io) and its samples
  std::string file;
  TableParams table;

  [[nodiscard]] SinusoidParams sinusoid() const noexcept;
  [[nodiscard]] MultiSineParams multisine() const;
  [[nodiscard]] ChirpParams chirp() const noexcept;
  [[nodiscard]] SCurveParams scurve() const;
  [[nodiscard]] PrefilteredStepParams step() const;

  /// The parameters of the chosen kind only.
  void validate(check::Problems& problems) const;
  void validate() const;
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
  [[nodiscard]] double cycle_s() const noexcept;

 private:
  ReferenceType type_;
  std::variant<Sinusoid, MultiSine, Chirp, SCurve, PrefilteredStep, TableTrajectory> v_;
};

/// Where y_d first leaves [lower, upper] over [0, duration], sampled every step_s (and at the
/// end): the time and the value. nullopt when it stays inside.
struct StrokeExit {
  double t_s = 0.0;
  double y_m = 0.0;
};
[[nodiscard]] std::optional<StrokeExit> leaves_stroke(const Reference& ref, double duration_s, double step_s,
                                                      double lower_m, double upper_m) noexcept;

}  // namespace ehs
