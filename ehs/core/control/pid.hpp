#pragma once
/// \file PID position controller with a filtered derivative, velocity feed-forward and anti-windup:
/// the industrial baseline (Åström & Hägglund, "Advanced PID Control", ISA 2006, §3.5 and
/// §3.6; Jelali & Kroll, "Hydraulic Servo-systems", Springer 2003, §7.2).
///
///   e = y_d − y
///   D = K_d N (e − x_f),        dx_f/dt = N (e − x_f)      filtered derivative K_d s/(1 + s/N)
///   v = K_p e + x_I + D + K_ff ẏ_d,   u = v
/// with the integral state x_I (which already carries K_i) and one of three anti-windup laws:
///   back-calculation:        dx_I/dt = K_i e + (sat(v) − v)/T_t
///   clamping (conditional):  dx_I/dt = 0 when v is saturated and e drives it further out,
///                            i.e. (v − sat v)·e > 0; else K_i e
///   none:                    dx_I/dt = K_i e
/// sat() is the valve's spool limits u_l, u_u (eq. 8), which the controller knows.
/// Signals: e, u; r = ė (the unfiltered error rate, from ẏ_d − ẏ); the others stay 0.

#include <string_view>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/control/sampled_controller.hpp"
#include "ehs/core/model/valve.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

enum class AntiWindup {
  back_calculation,  ///< Feed sat(v) − v back into the integrator with time constant T_t.
  clamping,          ///< Conditional integration: stop integrating while it deepens saturation.
  none,              ///< Plain integration (to show what windup does).
};

[[nodiscard]] std::string_view to_string(AntiWindup a) noexcept;
/// "back_calculation", "clamping" or "none"; throws std::invalid_argument listing them.
[[nodiscard]] AntiWindup parse_anti_windup(std::string_view name);

/// Gains tuned on the paper scenario (docs/comparison.md says how).
struct PidConfig {
  double k_p = 75.0;              ///< Proportional gain K_p [m/m], ≥ 0.
  double k_i = 3000.0;            ///< Integral gain K_i [1/s], ≥ 0.
  double k_d = 0.0;               ///< Derivative gain K_d [s], ≥ 0 (tuning found no gain from it here).
  double derivative_filter_rad_s = 2000.0;  ///< Derivative filter bandwidth N [rad/s], > 0.
  /// Velocity feed-forward K_ff [s], ≥ 0: u += K_ff ẏ_d. 0.55 is the nominal plant's inverse
  /// velocity gain at steady speed, (A_p + C_tl b/A_p)/(C_d ω √(p_s/ρ)) = 0.547 s.
  double feedforward_s = 0.55;
  AntiWindup anti_windup = AntiWindup::back_calculation;
  double tracking_time_s = 0.01;  ///< Back-calculation time constant T_t [s], > 0.

  void validate(check::Problems& problems) const;
  void validate() const;
};

class Pid : public SampledController<Pid, 2> {
 public:
  static constexpr std::string_view kName = "pid";

  /// Validates `config` (throws std::invalid_argument); `spool` are the valve's limits.
  Pid(const PidConfig& config, const SpoolLimits& spool);

  [[nodiscard]] const PidConfig& config() const noexcept { return c_; }
  /// x_c = [x_I, x_f] = 0.
  [[nodiscard]] StateVector initial_state() const noexcept { return {0.0, 0.0}; }

  /// dx_I/dt for the anti-windup law, given e and the unsaturated output v.
  [[nodiscard]] double integrator_rate(double e_m, double v_m) const noexcept;

  void evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& xc,
                StateVector& dxc, ControlSignals& out) const noexcept;
  [[nodiscard]] StateVector project(const StateVector& xc) const noexcept { return xc; }

 private:
  PidConfig c_;
  SpoolLimits spool_;
};

static_assert(ContinuousController<Pid>);

}  // namespace ehs
