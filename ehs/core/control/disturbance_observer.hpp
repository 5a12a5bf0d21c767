#pragma once
/// \file Disturbance observers on the paper's two error equations: the integral action the
/// paper's law does not have. Eqs. (13) and (20) both read M ṡ = f + g, with s the error, M
/// known, f the lumped uncertain term the law bounds by ρ and fights with its robust term, and g
/// what the law knows:
///
///   (m/A_p) ṙ = f_r − e − p_L                  (13): s = r, M = m/A_p,  g = −e − p_L
///   θ_z1 ż   = f_z + r + θ_z0 x_v              (20): s = z, M = θ_z1,   g = r + θ_z0 x_v
///
/// f_r (eq. 14) holds the load, damping, spring and the desired motion's inertia, and on a real
/// rig friction; f_z (eq. 21) holds the flow the desired velocity needs, −θ_z2 ẏ_d, and ṗ_Ld. The
/// observer of each,
///
///   f̂ = q + L M s,   dq/dt = −L (g + f̂),
///
/// gives df̂/dt = L (f − f̂): f̂ follows f through a first-order lag of bandwidth L [rad/s], with
/// no derivative measured. The law adds f̂_r to its virtual control, p_Ld = (18) + f̂_r, and −f̂_z
/// to v of (25), so that (19) and (28) keep only the estimates' errors for the robust terms: a
/// constant load, Coulomb friction on a stroke or a steady flow are removed entirely, as an
/// integrator would remove them. A part of f the law already feeds forward (its friction
/// feed-forward p_k in p_Ld) goes into g, so that nothing is compensated twice. x_v is the
/// spool the law believes acts (its model of it, driven by the saturated command).

#include <cmath>
#include <string_view>
#include <utility>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

struct DisturbanceObserverConfig {
  static constexpr std::string_view kSection = "disturbance_observer";
  bool enabled = true;  ///< both observers on (off: f̂_r = f̂_z = 0, the law without integral action)
  /// L of the observer of f_r, eq. (13) [rad/s], > 0: slower than the pressure loop.
  double motion_bandwidth_rad_s = 30.0;
  /// L of the observer of f_z, eq. (20) [rad/s], > 0: slower than the spool.
  double pressure_bandwidth_rad_s = 30.0;

  template <class V>
  static constexpr void describe(V& v);
  void validate(check::Problems& problems) const { check::check_value_bounds(problems, *this); }
  void validate() const { check::throw_if_invalid(*this); }

  /// In sampled mode the observers are advanced by explicit Euler: each needs L T_s ≤ 0.5.
  void check_sample_time(double sample_time_s, check::Problems& problems) const {
    if (!enabled) return;
    for (const auto& [key, l] : {std::pair{"disturbance_observer.motion_bandwidth_rad_s", motion_bandwidth_rad_s},
                                 std::pair{"disturbance_observer.pressure_bandwidth_rad_s", pressure_bandwidth_rad_s}}) {
      if (l * sample_time_s > 0.5) {
        problems.add(key, l,
                     "must be <= 0.5/simulation.sample_time_s = " + check::format_value(0.5 / sample_time_s) +
                         " in sampled mode (the observer is advanced by explicit Euler)");
      }
    }
  }
};

/// The observer of one lumped term f in M ṡ = f + g: its state is q, in f's unit.
class LumpedTermObserver {
 public:
  LumpedTermObserver() = default;
  /// L [rad/s] and M; `enabled` false makes the estimate and the rate 0.
  LumpedTermObserver(bool enabled, double bandwidth_rad_s, double inertia) noexcept
      : enabled_(enabled), l_(enabled ? bandwidth_rad_s : 0.0), inertia_(inertia) {}

  [[nodiscard]] bool enabled() const noexcept { return enabled_; }
  [[nodiscard]] double bandwidth_rad_s() const noexcept { return l_; }
  /// M of M ṡ = f + g.
  [[nodiscard]] double inertia() const noexcept { return inertia_; }
  /// f̂ = q + L M s; 0 when off.
  [[nodiscard]] double estimate(double q, double s) const noexcept { return enabled_ ? q + l_ * inertia_ * s : 0.0; }
  /// dq/dt = −L (g + f̂); 0 when off.
  [[nodiscard]] double rate(double f_hat, double g) const noexcept { return enabled_ ? -l_ * (g + f_hat) : 0.0; }

 private:
  bool enabled_ = false;
  double l_ = 0.0;
  double inertia_ = 0.0;
};

/// The two observers of a law built on the paper's: of f_r (13) and f_z (20), their M from the
/// nominal plant, m/A_p and θ_z1 = V_t √ρ/(4 β_e C_d ω) (eq. 4).
struct PaperErrorObservers {
  PaperErrorObservers() = default;
  /// Validates `config` (throws std::invalid_argument).
  PaperErrorObservers(const DisturbanceObserverConfig& config, const ActuatorParams& nominal)
      : PaperErrorObservers((config.validate(), config), nominal, kPrevalidated) {}
  /// Without the check (controller.hpp: Prevalidated).
  PaperErrorObservers(const DisturbanceObserverConfig& config, const ActuatorParams& nominal, Prevalidated) noexcept
      : motion(config.enabled, config.motion_bandwidth_rad_s, nominal.mass_kg / nominal.piston_area_m2),
        pressure(config.enabled, config.pressure_bandwidth_rad_s,
                 nominal.half_volume_m3 * std::sqrt(nominal.oil_density_kg_m3) /
                     (4.0 * nominal.bulk_modulus_pa * nominal.discharge_coeff * nominal.area_gradient_m)) {}
  LumpedTermObserver motion;    ///< f_r of eq. (13), [Pa]
  LumpedTermObserver pressure;  ///< f_z of eq. (20), [m·√Pa]
};

template <class V>
constexpr void DisturbanceObserverConfig::describe(V& v) {
  using C = DisturbanceObserverConfig;
  v.section(kSection);
  v.flag("enabled",
         "Disturbance observers on eqs. (13) and (20): f̂_r is added to p_Ld and −f̂_z to v, the integral action of "
         "the laws built on the paper's (cf_backstepping).",
         &C::enabled);
  v.number("motion_bandwidth_rad_s", "rad/s", "> 0; <= 0.5/sample_time_s in sampled mode",
           "Bandwidth L of the observer of f_r (eq. 13): f̂_r follows f_r through 1/(1 + s/L).",
           &C::motion_bandwidth_rad_s);
  v.number("pressure_bandwidth_rad_s", "rad/s", "> 0; <= 0.5/sample_time_s in sampled mode",
           "Bandwidth L of the observer of f_z (eq. 20): f̂_z follows f_z through 1/(1 + s/L).",
           &C::pressure_bandwidth_rad_s);
}

}  // namespace ehs
