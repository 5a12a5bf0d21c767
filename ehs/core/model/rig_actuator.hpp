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
/// The plant is composed of one component per slot (plant_components.hpp): a spool and a
/// cylinder, each with its own states, and a friction law without states; the end stops are a
/// force law switched by end_stops.enabled. Its state x = [y, ẏ, cylinder's states…, spool's states…] keeps a fixed place for
/// each slot, as wide as the slot's widest component: x[2..3] the cylinder's (p_L, or p_A and
/// p_B), x[4..5] the spool's (x_v, ẋ_v). A place a component does not fill stays at 0 with
/// rate 0, so it costs the error control nothing (the max norm); used_states(), state(i) and
/// load_pressure() say which are used, what they are, and the p_L the controllers read.

#include <array>
#include <cstddef>
#include <string_view>

#include <variant>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/model/end_stops.hpp"
#include "ehs/core/model/plant_components.hpp"
#include "ehs/core/model/rig_model.hpp"

namespace ehs {

/// What a rig plant reports beyond y, ẏ, p_L (timeseries.csv's x_v, p_A and p_B columns).
struct PlantExtras {
  double x_v_m = 0.0;   ///< Metering spool position (clamped to the spool's travel) [m]
  double p_A_pa = 0.0;  ///< Chamber A pressure [Pa] (two_chamber)
  double p_B_pa = 0.0;  ///< Chamber B pressure [Pa] (two_chamber)
};

class RigActuator {
 public:
  using Spool = RigModel<double>::Spool;
  using Cylinder = RigModel<double>::Cylinder;
  using Friction = RigModel<double>::Friction;
  static constexpr std::size_t kCylinderAt = RigPlaces::kCylinderAt;  ///< the cylinder's first state
  static constexpr std::size_t kSpoolAt = RigPlaces::kSpoolAt;
  static constexpr std::size_t kNumStates = RigPlaces::kNumStates;
  static_assert(kNumStates <= UsedStates::kCapacity);
  static_assert(MostStates<FrictionRegistry>::value == 0, "friction is a force law without states");
  using StateVector = std::array<double, kNumStates>;
  /// Each place's name, unit and error scale, whichever component fills it: 1 cm, 1 cm/s,
  /// 1 bar, 1 bar, 1 mm of spool, 1 m/s of spool. state(i) names what the plant holds there.
  static constexpr std::array<StateInfo, kNumStates> kStates = [] {
    std::array<StateInfo, kNumStates> out{{{"y", "m", 0.01}, {"y_dot", "m/s", 0.01}}};
    // The last registered component to fill a place names it (p_A over p_L).
    const auto fill = [&out]<class... Cs>(std::size_t at, TypeList<Cs...>) {
      const auto one = [&](const auto& states) {
        for (std::size_t i = 0; i < states.size(); ++i) out[at + i] = states[i];
      };
      (one(Cs::kStates), ...);
    };
    fill(kCylinderAt, CylinderRegistry{});
    fill(kSpoolAt, SpoolRegistry{});
    return out;
  }();

  /// Validates `params` and `load` (throws std::invalid_argument) and precomputes.
  explicit RigActuator(const ActuatorParams& params, const LoadProfile& load = {});

  [[nodiscard]] const ActuatorParams& params() const noexcept { return p_; }
  [[nodiscard]] const LoadProfile& load() const noexcept { return load_; }
  [[nodiscard]] const Spool& spool() const noexcept { return model_.spool; }
  [[nodiscard]] const Cylinder& cylinder() const noexcept { return model_.cylinder; }
  /// Its equations (rig_model.hpp), the ones identification differentiates.
  [[nodiscard]] const RigModel<double>& model() const noexcept { return model_; }

  /// The places of x the components fill, in order (y and ẏ first).
  [[nodiscard]] UsedStates used_states() const noexcept;
  /// What the plant holds at x[i]: its component's state (p_L, not p_A, with the paper's
  /// cylinder); an unused place keeps kStates' name.
  [[nodiscard]] StateInfo state(std::size_t i) const noexcept;
  /// The timeseries columns the components add.
  [[nodiscard]] bool records(ComponentColumns c) const noexcept { return plant_records(p_, c); }

  /// The state that starts from y, ẏ, p_L = x0: the cylinder's states at rest for that p_L
  /// (chamber_pressures_at_rest with two chambers); the spool at 0, at rest.
  [[nodiscard]] StateVector initial(const State& x0) const noexcept;
  /// y, ẏ, p_L.
  [[nodiscard]] State outputs(const StateVector& x) const noexcept { return {x[0], x[1], load_pressure(x)}; }
  [[nodiscard]] Measurement measure(const StateVector& x) const noexcept { return {x[0], x[1], load_pressure(x)}; }
  /// x_v (for a commanded u: without valve dynamics x_v = sat u), p_A, p_B.
  [[nodiscard]] PlantExtras extras(const StateVector& x, double u_m) const noexcept;
  /// p_L of a state [Pa]: the cylinder's.
  [[nodiscard]] double load_pressure(const StateVector& x) const noexcept { return model_.load_pressure(x.data()); }

  /// dx/dt at time t for a commanded spool u [m], with the load profile's F_L(t).
  void derivatives(double t_s, const StateVector& x, double u_m, StateVector& dxdt) const noexcept {
    derivatives_with_load(x, u_m, load_.force_n(t_s, p_.load_force_n), dxdt);
  }
  /// The same with the external load given [N].
  void derivatives_with_load(const StateVector& x, double u_m, double load_force_n, StateVector& dxdt) const noexcept;

  [[nodiscard]] double sat(double u_m) const noexcept { return ehs::sat(u_m, p_.spool); }

  /// The friction force F_f(ẏ) opposing ẏ [N] (0 without friction).
  [[nodiscard]] double friction_force_n(double v_m_s) const noexcept { return model_.friction_force_n(v_m_s); }
  /// The end stops' force at y, ẏ [N] (0 without end stops).
  [[nodiscard]] double stop_force_n(double y_m, double v_m_s) const noexcept {
    return model_.stops_on ? model_.stops.force_n(y_m, v_m_s) : 0.0;
  }

 private:
  ActuatorParams p_;
  LoadProfile load_;
  RigModel<double> model_;
};

}  // namespace ehs
