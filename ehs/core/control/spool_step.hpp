#pragma once
/// \file The last step of a command-filtered backstepping design through the valve's spool
/// (Farrell, Polycarpou, Sharma & Dong, "Command filtered backstepping", IEEE Trans. Automatic
/// Control 54(6), 2009, eq. 6): a law that asks for the spool position x_vd gets it through a
/// second-order command filter limited to the spool's travel, and a spool step that makes the
/// law's own model of the spool follow the filtered command. Written once for the laws that
/// carry their design through the spool (cf_backstepping.hpp, arc.hpp).
///
///   command filter:  ẋ_c1 = x_c2,  ẋ_c2 = ω_f² (sat(x_vd) − x_c1) − 2 ζ_f ω_f x_c2
///   spool step, with the nominal plant's lag τ (first-order τ; second-order 2ζ/ω_n, its
///   first-order equivalent) and the model x̂_v (no spool sensor):
///     u = x̂_v + τ (x_c2 − k_s (x̂_v − x_c1)),   τ dx̂_v/dt = sat(u) − x̂_v
///   so that x̂_v − x_c1 decays at k_s; with a direct spool (τ = 0) u = x_c1.
/// The law then sees x_c1 where it asked for x_vd, and takes the difference out of its last
/// error with Farrell's compensating signal (eq. 11), which is the law's own.

#include <numbers>
#include <string_view>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

struct CommandFilterConfig {
  static constexpr std::string_view kSection = "command_filter";
  /// ω_f [rad/s], > 0. 200 rad/s, under the rig preset's 274 rad/s spool: the filter smooths the
  /// command the spool cannot follow (docs/comparison.md, section 7).
  double natural_frequency_rad_s = 200.0;
  double damping_ratio = 1.0;               ///< ζ_f [–], > 0
  /// k_s [1/s], > 0: how fast the spool model follows the filtered command; unset: 1/τ.
  double spool_gain_per_s = 0.0;
  bool compensation = true;                 ///< the compensated error (off: the uncompensated one)

  template <class V>
  static constexpr void describe(V& v);
  void validate(check::Problems& problems) const { check::check_value_bounds(problems, *this); }
  void validate() const { check::throw_if_invalid(*this); }

  /// In sampled mode the filter is advanced by explicit Euler: it needs ω_f T_s ≤ 0.5.
  void check_sample_time(double sample_time_s, check::Problems& problems) const {
    if (natural_frequency_rad_s * sample_time_s > 0.5) {
      problems.add("command_filter.natural_frequency_rad_s", natural_frequency_rad_s,
                   "must be <= 0.5/simulation.sample_time_s = " + check::format_value(0.5 / sample_time_s) +
                       " in sampled mode (the filter is advanced by explicit Euler)");
    }
  }
};

/// The filter and the spool step of one law: its states are [x_c1, x_c2, x̂_v].
class SpoolStep {
 public:
  SpoolStep() = default;
  /// Validates `config` (throws std::invalid_argument).
  SpoolStep(const CommandFilterConfig& config, const ActuatorParams& nominal)
      : SpoolStep((config.validate(), config), nominal, kPrevalidated) {}
  /// Without the check (controller.hpp: Prevalidated).
  SpoolStep(const CommandFilterConfig& config, const ActuatorParams& nominal, Prevalidated) noexcept
      : f_(config), spool_(nominal.spool) {
    if (nominal.valve_dynamics.is<FirstOrderSpool<>>()) {
      tau_s_ = nominal.valve_time_constant_s;
    } else if (nominal.valve_dynamics.is<SecondOrderSpool<>>()) {
      // 1/ω_n² s² + 2ζ/ω_n s + 1 ≈ 2ζ/ω_n s + 1 below ω_n: the lag the step inverts.
      tau_s_ = 2.0 * nominal.valve_damping_ratio / (2.0 * std::numbers::pi * nominal.valve_natural_frequency_hz);
    }
    k_s_ = f_.spool_gain_per_s > 0.0 ? f_.spool_gain_per_s : (tau_s_ > 0.0 ? 1.0 / tau_s_ : 0.0);
  }

  [[nodiscard]] const CommandFilterConfig& config() const noexcept { return f_; }
  /// τ of the spool the step inverts [s] (0: a direct spool).
  [[nodiscard]] double spool_time_constant_s() const noexcept { return tau_s_; }

  /// The spool command u for the law's request x_vd at the states x = [x_c1, x_c2, x̂_v];
  /// writes their rates to dx.
  [[nodiscard]] double command(double x_vd_m, const double* x, double* dx) const noexcept {
    const double w = f_.natural_frequency_rad_s;
    dx[0] = x[1];
    dx[1] = w * w * (sat(x_vd_m, spool_) - x[0]) - 2.0 * f_.damping_ratio * w * x[1];
    if (tau_s_ <= 0.0) {
      dx[2] = x[1];  // x̂_v = x_c1: the spool is where it is told to be
      return x[0];
    }
    const double u = x[2] + tau_s_ * (x[1] - k_s_ * (x[2] - x[0]));
    dx[2] = (sat(u, spool_) - x[2]) / tau_s_;
    return u;
  }

 private:
  CommandFilterConfig f_;
  SpoolLimits spool_;
  double tau_s_ = 0.0;
  double k_s_ = 0.0;
};

template <class V>
constexpr void CommandFilterConfig::describe(V& v) {
  using C = CommandFilterConfig;
  v.section(kSection);
  v.number("natural_frequency_rad_s", "rad/s", "> 0; <= 0.5/sample_time_s in sampled mode",
           "Natural frequency ω_f of the command filter (Farrell et al. 2009, eq. 6).", &C::natural_frequency_rad_s);
  v.number("damping_ratio", "-", "> 0", "Damping ratio ζ_f of the command filter.", &C::damping_ratio);
  v.number("spool_gain_per_s", "1/s", ">= 0", "Rate k_s at which the spool model follows the filtered command; 0: 1/τ.",
           &C::spool_gain_per_s);
  v.flag("compensation", "The compensated error z̄ = z − ξ in the robust term, σ and the adaptation (Farrell eq. 11).",
         &C::compensation);
}

}  // namespace ehs
