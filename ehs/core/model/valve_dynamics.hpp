#pragma once
/// \file Servo-valve spool dynamics: what a real valve does between the commanded spool u and
/// the spool position x_v that meters the flow. Three plant components (plant_components.hpp),
/// one per law, each with its own states.
///
/// The paper's valve follows u at once (x_v = sat u). A servo-valve's pilot stage or linear
/// motor has a bandwidth of 50–350 Hz, which a relay-like robust term meets head on. The drive
/// limits the command first (its current limit), then the spool follows it:
///   none:          x_v = sat(u)                                   (DirectSpool, no state)
///   first_order:   τ ẋ_v = sat(u) − x_v                           (FirstOrderSpool: x_v)
///   second_order:  ẍ_v = ω_v² (sat(u) − x_v) − 2 ζ ω_v ẋ_v,  ω_v = 2π f_n
///                                                    (SecondOrderSpool: x_v, ẋ_v)
/// and the flow law reads x_v clamped to the spool's travel [u_l, u_u]. A first-order spool never
/// leaves it (it lags a command within it). A second-order one would overshoot a command at a
/// limit (by 4.6 % at ζ = 0.7), where the sleeve stops it: SecondOrderSpool's stop.
///
/// Each law is written once on a scalar T: double for the simulation, an automatic-
/// differentiation number for identification, as actuator_rates.hpp is for eqs. (1)-(2). A
/// component is built from the plant's parameters (ActuatorParams: its valve.* keys) or, in
/// T, from its constants. A component with parameters declares them (its Parameters struct:
/// the fields, describe() and any check between them), and the plant's parameters hold them
/// (plant_components.hpp).

#include <array>
#include <numbers>
#include <string_view>

#include "ehs/core/model/component_columns.hpp"
#include "ehs/core/model/valve.hpp"
#include "ehs/core/parameters.hpp"
#include "ehs/core/state_info.hpp"

namespace ehs {

/// x_v = sat(u): the paper's valve, no state.
template <class T = double>
class DirectSpool {
 public:
  static constexpr std::string_view kName = "none";
  static constexpr std::string_view kDescription = "x_v = sat(u) (the paper)";
  static constexpr std::array<StateInfo, 0> kStates{};
  static constexpr ComponentColumns kColumns = ComponentColumns::none;

  constexpr DirectSpool() noexcept = default;
  template <class Params>
  explicit constexpr DirectSpool(const Params& /*plant*/) noexcept {}

  /// The spool that meters the flow for the saturated command u_sat [m].
  [[nodiscard]] static constexpr T metering(const T& u_sat_m, const T* /*x*/, const SpoolLimits& /*lim*/) noexcept {
    return u_sat_m;
  }
  static constexpr void rates(const T& /*u_sat_m*/, const T* /*x*/, T* /*dxdt*/) noexcept {}
};

/// The first-order spool's valve.* key.
struct FirstOrderSpoolParameters {
  double valve_time_constant_s = 1.6e-3;  ///< τ of the first-order spool [s] (≈ 100 Hz at −3 dB)

  template <class P, class V>
  static constexpr void describe(V& v, std::string_view section) {
    if (section != "valve") return;
    v.number("time_constant_s", "s", "> 0", "Time constant τ of the first-order spool.",
             {.symbol = "τ_v", .estimable = true, .log_scale = true, .rig_only = true, .draw = 10,
              .spread_doc = "Spread of the true valve.time_constant_s (first_order)."},
             member_of<P>(&FirstOrderSpoolParameters::valve_time_constant_s));
  }
};

/// τ ẋ_v = sat(u) − x_v; state x_v [m].
template <class T = double>
class FirstOrderSpool {
 public:
  using Parameters = FirstOrderSpoolParameters;
  static constexpr std::string_view kName = "first_order";
  static constexpr std::string_view kDescription = "τ ẋ_v = sat(u) − x_v";
  /// 1 mm of spool: the error control's scale.
  static constexpr std::array<StateInfo, 1> kStates{{{"x_v", "m", 1e-3}}};
  static constexpr ComponentColumns kColumns = ComponentColumns::spool;

  constexpr FirstOrderSpool() noexcept = default;
  /// τ [s], > 0.
  explicit constexpr FirstOrderSpool(const T& time_constant_s) noexcept : inv_time_constant_1_s_(1.0 / time_constant_s) {}
  template <class Params>
    requires requires(const Params& p) { p.valve_time_constant_s; }
  explicit constexpr FirstOrderSpool(const Params& plant) noexcept : FirstOrderSpool(read_number<T>(plant, &Parameters::valve_time_constant_s)) {}

  /// The state x_v clamped to the spool's travel [m].
  [[nodiscard]] static constexpr T metering(const T& /*u_sat_m*/, const T* x, const SpoolLimits& lim) noexcept {
    return sat(x[0], lim);
  }
  /// ẋ_v [m/s] for the saturated command u_sat [m].
  constexpr void rates(const T& u_sat_m, const T* x, T* dxdt) const noexcept {
    dxdt[0] = inv_time_constant_1_s_ * (u_sat_m - x[0]);
  }

 private:
  T inv_time_constant_1_s_{};  // 1/τ [1/s]
};

/// The second-order spool's valve.* keys.
struct SecondOrderSpoolParameters {
  double valve_natural_frequency_hz = 100.0;  ///< f_n of the second-order spool [Hz]
  double valve_damping_ratio = 0.7;           ///< ζ of the second-order spool [–]

  template <class P, class V>
  static constexpr void describe(V& v, std::string_view section) {
    if (section != "valve") return;
    using S = SecondOrderSpoolParameters;
    v.number("natural_frequency_hz", "Hz", "> 0", "Natural frequency f_n of the second-order spool (ω_v = 2π f_n).",
             {.symbol = "f_n", .estimable = true, .log_scale = true, .rig_only = true, .draw = 8,
              .spread_doc = "Spread of the true valve.natural_frequency_hz (valve.dynamics = \"second_order\")."},
             member_of<P>(&S::valve_natural_frequency_hz));
    v.number("damping_ratio", "-", "> 0", "Damping ratio ζ of the second-order spool.",
             {.symbol = "ζ", .estimable = true, .log_scale = true, .rig_only = true, .draw = 9,
              .spread_doc = "Spread of the true valve.damping_ratio (second_order)."},
             member_of<P>(&S::valve_damping_ratio));
  }
};

/// ẍ_v = ω_v² (sat(u) − x_v) − 2 ζ ω_v ẋ_v; states x_v [m], ẋ_v [m/s].
///
/// The sleeve is a stop for both states: past a limit u_u (or u_l) the spool meets a stiff,
/// critically damped contact, ẍ_v += −ω_c² (x_v − u_u) − 2 ω_c ẋ_v with ω_c = 20 ω_v, so that it
/// does not integrate past its travel. A step of the command to u_u at ζ = 0.7 takes the spool
/// 0.18 % of u_u into the stop from x_v = 0, and 0.36 % from u_l (the whole travel), against 4.6 %
/// and 9.2 % without it (tests/model/rig_physics_test.cpp); it then rests at u_u, where the
/// contact's force is zero. Its spring grows from zero at the edge; its damping, which absorbs
/// the impact, engages there at once, as an inelastic stop does (a damping ramped in over a
/// thin layer would be stiffer than any step here can follow). 20 ω_v keeps the contact within
/// a step of every integrator here (ω_c dt = 0.13 at 100 Hz and dt = 1e-5 s).
template <class T = double>
class SecondOrderSpool {
 public:
  using Parameters = SecondOrderSpoolParameters;
  static constexpr std::string_view kName = "second_order";
  static constexpr std::string_view kDescription = "ẍ_v = ω_v²(sat(u) − x_v) − 2ζω_v ẋ_v";
  /// 1 mm of spool and 1 m/s of spool velocity (ω_v·x_v at 100 Hz and the full 7.9 mm stroke
  /// is 5 m/s): the error control's scales.
  static constexpr std::array<StateInfo, 2> kStates{{{"x_v", "m", 1e-3}, {"x_v_dot", "m/s", 1.0}}};
  static constexpr ComponentColumns kColumns = ComponentColumns::spool;

  /// ω_c/ω_v of the sleeve's contact.
  static constexpr double kStopFrequencyRatio = 20.0;

  constexpr SecondOrderSpool() noexcept = default;
  /// f_n [Hz] and ζ [–], both > 0, and the sleeve's limits.
  constexpr SecondOrderSpool(const T& natural_frequency_hz, const T& damping_ratio, const SpoolLimits& sleeve) noexcept
      : sleeve_(sleeve) {
    const T omega = 2.0 * std::numbers::pi * natural_frequency_hz;
    omega2_1_s2_ = omega * omega;
    two_zeta_omega_1_s_ = 2.0 * damping_ratio * omega;
    stop_stiffness_1_s2_ = kStopFrequencyRatio * kStopFrequencyRatio * omega2_1_s2_;
    stop_damping_1_s_ = 2.0 * kStopFrequencyRatio * omega;
  }
  template <class Params>
    requires requires(const Params& p) { p.valve_natural_frequency_hz; }
  explicit constexpr SecondOrderSpool(const Params& plant) noexcept
      : SecondOrderSpool(read_number<T>(plant, &Parameters::valve_natural_frequency_hz),
                         read_number<T>(plant, &Parameters::valve_damping_ratio), plant.spool) {}

  /// The state x_v clamped to the spool's travel [m].
  [[nodiscard]] static constexpr T metering(const T& /*u_sat_m*/, const T* x, const SpoolLimits& lim) noexcept {
    return sat(x[0], lim);
  }
  /// ẋ_v [m/s] and ẍ_v [m/s²] for the saturated command u_sat [m], with the sleeve's contact
  /// past a limit.
  constexpr void rates(const T& u_sat_m, const T* x, T* dxdt) const noexcept {
    dxdt[0] = x[1];
    dxdt[1] = omega2_1_s2_ * (u_sat_m - x[0]) - two_zeta_omega_1_s_ * x[1];
    if (x[0] > sleeve_.upper_m) {
      dxdt[1] = dxdt[1] - stop_stiffness_1_s2_ * (x[0] - sleeve_.upper_m) - stop_damping_1_s_ * x[1];
    } else if (x[0] < sleeve_.lower_m) {
      dxdt[1] = dxdt[1] - stop_stiffness_1_s2_ * (x[0] - sleeve_.lower_m) - stop_damping_1_s_ * x[1];
    }
  }

 private:
  T omega2_1_s2_{};         // ω_v²      [1/s²]
  T two_zeta_omega_1_s_{};  // 2 ζ ω_v   [1/s]
  T stop_stiffness_1_s2_{};  // ω_c²     [1/s²]
  T stop_damping_1_s_{};     // 2 ω_c    [1/s]
  SpoolLimits sleeve_{};
};

}  // namespace ehs
