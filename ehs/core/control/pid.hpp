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
/// Signals: e, u; r = ė (the unfiltered error rate, from ẏ_d − ẏ); the others stay 0. Its
/// own (kSignals): the four terms of v, so that a run shows which one drives the spool.

#include <string_view>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/control/sampled_controller.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/util/type_list.hpp"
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
  static constexpr std::string_view kSection = "pid";
  double k_p = 75.0;              ///< Proportional gain K_p [m/m], ≥ 0.
  double k_i = 3000.0;            ///< Integral gain K_i [1/s], ≥ 0.
  double k_d = 0.0;               ///< Derivative gain K_d [s], ≥ 0 (tuning found no gain from it here).
  double derivative_filter_rad_s = 2000.0;  ///< Derivative filter bandwidth N [rad/s], > 0.
  /// Velocity feed-forward K_ff [s], ≥ 0: u += K_ff ẏ_d. 0.55 is the nominal plant's inverse
  /// velocity gain at steady speed, (A_p + C_tl b/A_p)/(C_d ω √(p_s/ρ)) = 0.547 s.
  double feedforward_s = 0.55;
  AntiWindup anti_windup = AntiWindup::back_calculation;
  double tracking_time_s = 0.01;  ///< Back-calculation time constant T_t [s], > 0.

  /// The scenario keys, parameters.hpp.
  template <class V>
  static constexpr void describe(V& v);
  void validate(check::Problems& problems) const;
  void validate() const;
};

class Pid : public SampledController<Pid, 2> {
 public:
  // ---- the registry's entry (registry.hpp)
  static constexpr std::string_view kName = "pid";
  static constexpr std::string_view kDescription =
      "PID with filtered derivative, velocity feed-forward and anti-windup (back-calculation, clamping or none; "
      "Astrom & Hagglund 2006)";
  using Configs = TypeList<PidConfig>;
  static constexpr bool kUsesNominalPlant = false;  ///< only the spool limits, which it must know
  /// What `ehsctl tune` searches without --gains: each gain over about two decades around
  /// its shipped value.
  static constexpr std::array<TuneRange, 3> kTuneRanges{{
      {"pid.k_p", 1.0, 5000.0},
      {"pid.k_i", 10.0, 1e5},
      {"pid.feedforward_s", 0.0, 2.0},
  }};
  /// x_I (a part of the spool command) and x_f (a filtered error), both positions: scaled as y.
  static constexpr std::array<StateInfo, 2> kStates{{{"x_I", "m", 0.01}, {"x_f", "m", 0.01}}};
  /// The terms of v = K_p e + x_I + D + K_ff ẏ_d, in ControlSignals::own.
  static constexpr std::array<LawSignal, 4> kSignals{{
      {"pid_p", "m", "PID proportional term K_p e"},
      {"pid_i", "m", "PID integral term x_I"},
      {"pid_d", "m", "PID derivative term D = K_d N (e - x_f)"},
      {"pid_ff", "m", "PID velocity feed-forward K_ff dy_d/dt"},
  }};
  template <class Setup>
  static Pid make(const Setup& setup) {
    return setup.template build<Pid>(setup.template config<PidConfig>(), setup.nominal().spool);
  }
  /// In sampled mode the filter is advanced by explicit Euler over each period T_s: it needs
  /// N·T_s ≤ 1.
  template <class Setup>
  static void check_sample_time(const Setup& setup, double sample_time_s, check::Problems& problems) {
    const PidConfig& c = setup.template config<PidConfig>();
    if (c.derivative_filter_rad_s * sample_time_s > 1.0) {
      problems.add("pid.derivative_filter_rad_s", c.derivative_filter_rad_s,
                   "must be <= 1/simulation.sample_time_s = " + check::format_value(1.0 / sample_time_s) +
                       " in sampled mode (the filter is advanced by explicit Euler)");
    }
  }

  /// Validates `config` (throws std::invalid_argument); `spool` are the valve's limits.
  Pid(const PidConfig& config, const SpoolLimits& spool);
  /// The same law from a configuration and plant validated where they were made: no check, no
  /// throw (controller.hpp: Prevalidated).
  Pid(const PidConfig& config, const SpoolLimits& spool, Prevalidated) noexcept;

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

template <class V>
constexpr void PidConfig::describe(V& v) {
  using C = PidConfig;
  v.section(kSection);
  v.number("k_p", "m/m", ">= 0", "Proportional gain K_p.", &C::k_p);
  v.number("k_i", "1/s", ">= 0", "Integral gain K_i.", &C::k_i);
  v.number("k_d", "s", ">= 0", "Derivative gain K_d.", &C::k_d);
  v.number("derivative_filter_rad_s", "rad/s", "> 0; <= 1/sample_time_s in sampled mode",
           "Bandwidth N of the derivative filter K_d s/(1 + s/N).", &C::derivative_filter_rad_s);
  v.number("feedforward_s", "s", ">= 0", "Velocity feed-forward K_ff: u += K_ff·ẏ_d.", &C::feedforward_s);
  v.choice("anti_windup",
           "\"back_calculation\": dx_I/dt += (sat v − v)/T_t; \"clamping\": no integration while it deepens "
           "saturation; \"none\".",
           {"back_calculation", "clamping", "none"}, &C::anti_windup, parse_anti_windup);
  v.number("tracking_time_s", "s", "> 0", "Back-calculation time constant T_t.", &C::tracking_time_s);
}

}  // namespace ehs
