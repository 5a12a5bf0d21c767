#pragma once
/// \file The rig's actuator: eqs. (1)-(2) with what a real rig adds, each an option of
/// ActuatorParams (all off: the paper's plant, which Actuator simulates).
///
///   m ÿ = −b ẏ − k y + F_p − F_L − F_f(ẏ) + F_stop(y, ẏ)                       (1')
///     F_p = A_p p_L (model "paper"), or A_A p_A − A_B p_B (model "two_chamber")
///     F_f: friction.hpp;  F_stop: end_stops.hpp
///   the pressures: eq. (2) with Q(x_v, p_L), or the two chambers of two_chamber.hpp
///   the spool x_v: valve_dynamics.hpp
///
/// State x = [y, ẏ, p_1, p_2, x_v, ẋ_v]: p_1 is p_L (paper) or p_A (two_chamber), p_2 is p_B
/// (two_chamber only); x_v and ẋ_v are the spool's (only with valve dynamics). A state an
/// option does not use stays at 0 with rate 0, so it costs the error control nothing (the
/// max norm). The controllers read y, ẏ and p_L (p_L = p_A − (A_B/A_A) p_B with two chambers).

#include <array>
#include <cstddef>
#include <string_view>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/model/end_stops.hpp"
#include "ehs/core/model/friction.hpp"
#include "ehs/core/model/two_chamber.hpp"
#include "ehs/core/model/valve_dynamics.hpp"

namespace ehs {

/// What a rig plant reports beyond y, ẏ, p_L (timeseries.csv's x_v, p_A and p_B columns).
struct PlantExtras {
  double x_v_m = 0.0;   ///< Metering spool position (clamped to the spool's travel) [m]
  double p_A_pa = 0.0;  ///< Chamber A pressure [Pa] (two_chamber)
  double p_B_pa = 0.0;  ///< Chamber B pressure [Pa] (two_chamber)
};

class RigActuator {
 public:
  static constexpr std::size_t kNumStates = 6;
  using StateVector = std::array<double, kNumStates>;
  /// The scales of the error control: 1 cm, 1 cm/s, 1 bar, 1 bar, 1 mm of spool, 1 m/s of
  /// spool (ω_v·x_v at 100 Hz and the full 7.9 mm stroke is 5 m/s).
  static constexpr std::array<StateInfo, kNumStates> kStates{{{"y", "m", 0.01},
                                                              {"y_dot", "m/s", 0.01},
                                                              {"p_A", "Pa", 1e5},
                                                              {"p_B", "Pa", 1e5},
                                                              {"x_v", "m", 1e-3},
                                                              {"x_v_dot", "m/s", 1.0}}};

  /// Validates `params` and `load` (throws std::invalid_argument) and precomputes.
  explicit RigActuator(const ActuatorParams& params, const LoadProfile& load = {});

  [[nodiscard]] const ActuatorParams& params() const noexcept { return p_; }
  [[nodiscard]] const LoadProfile& load() const noexcept { return load_; }
  [[nodiscard]] const ValveModel& valve() const noexcept { return valve_; }
  [[nodiscard]] bool two_chamber() const noexcept { return two_chamber_; }

  /// The state that starts from y, ẏ, p_L = x0: with two chambers, p_A and p_B at rest for
  /// that p_L (chamber_pressures_at_rest); the spool at 0, at rest.
  [[nodiscard]] StateVector initial(const State& x0) const noexcept;
  /// y, ẏ, p_L.
  [[nodiscard]] State outputs(const StateVector& x) const noexcept { return {x[0], x[1], load_pressure(x)}; }
  [[nodiscard]] Measurement measure(const StateVector& x) const noexcept { return {x[0], x[1], load_pressure(x)}; }
  /// x_v (for a commanded u: without valve dynamics x_v = sat u), p_A, p_B.
  [[nodiscard]] PlantExtras extras(const StateVector& x, double u_m) const noexcept;
  /// p_L of a state [Pa].
  [[nodiscard]] double load_pressure(const StateVector& x) const noexcept {
    return two_chamber_ ? x[2] - area_ratio_ * x[3] : x[2];
  }

  /// dx/dt at time t for a commanded spool u [m], with the load profile's F_L(t).
  void derivatives(double t_s, const StateVector& x, double u_m, StateVector& dxdt) const noexcept {
    derivatives_with_load(x, u_m, load_.force_n(t_s, p_.load_force_n), dxdt);
  }
  /// The same with the external load given [N].
  void derivatives_with_load(const StateVector& x, double u_m, double load_force_n, StateVector& dxdt) const noexcept;

  [[nodiscard]] double sat(double u_m) const noexcept { return ehs::sat(u_m, p_.spool); }

  /// The friction force F_f(ẏ) opposing ẏ [N] (0 without friction).
  [[nodiscard]] double friction_force_n(double v_m_s) const noexcept {
    return friction_on_ ? friction_.force_n(v_m_s) : 0.0;
  }
  /// The end stops' force at y, ẏ [N] (0 without end stops).
  [[nodiscard]] double stop_force_n(double y_m, double v_m_s) const noexcept {
    return stops_on_ ? stops_.force_n(y_m, v_m_s) : 0.0;
  }

 private:
  ActuatorParams p_;
  LoadProfile load_;
  ValveModel valve_;
  PlantCoefficients<double> c_;  // eq. (2)'s groups (model "paper")
  SpoolFilter spool_;
  StribeckFriction friction_;
  EndStops stops_;
  PressureLimits limits_;
  bool two_chamber_ = false;
  bool friction_on_ = false;
  bool stops_on_ = false;
  double area_ratio_ = 1.0;        // α = A_B/A_A
  double edge_gain_ = 0.0;         // C_d ω √(2/ρ)   [m²/√(kg/m³)] per metre of spool
};

}  // namespace ehs
