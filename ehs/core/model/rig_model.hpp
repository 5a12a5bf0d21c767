#pragma once
/// \file The rig's equations, eq. (1') and its components' rates, written once on a scalar T:
/// RigActuator simulates them in double, identification differentiates them in a dual number
/// (plant_response.hpp), as actuator_rates.hpp is the one law of eqs. (1)-(2).
///
///   m ÿ = −b ẏ − k y + F_p − F_L − F_f(ẏ) + F_stop(y, ẏ)                       (1')
///
/// The state keeps a fixed place for each slot (rig_actuator.hpp): x = [y, ẏ, the cylinder's
/// states…, the spool's states…]; a place the components leave empty has rate 0.

#include <array>
#include <cstddef>
#include <type_traits>
#include <variant>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/model/actuator_rates.hpp"
#include "ehs/core/model/end_stops.hpp"
#include "ehs/core/model/plant_components.hpp"

namespace ehs {

/// The places of the rig's state.
struct RigPlaces {
  static constexpr std::size_t kCylinderAt = 2;  ///< the cylinder's first state
  static constexpr std::size_t kSpoolAt = kCylinderAt + MostStates<CylinderRegistry>::value;
  static constexpr std::size_t kNumStates = kSpoolAt + MostStates<SpoolRegistry>::value;
};

/// The rig's components and eq. (1')'s constants in T.
template <class T>
struct RigModel : RigPlaces {
  using Spool = ComponentIn<SpoolRegistry, T>;
  using Cylinder = ComponentIn<CylinderRegistry, T>;
  using Friction = ComponentIn<FrictionRegistry, T>;

  PlantCoefficients<T> c{};  ///< eq. (1)'s groups (1/m, b, k; the paper's cylinder reads the rest)
  Spool spool{};
  Cylinder cylinder{};
  Friction friction{};
  SpoolLimits limits{};      ///< the drive's limits of sat(u) and the sleeve's travel
  EndStops stops{};
  bool stops_on = false;

  /// From a plant's parameters (ActuatorParams, or a source whose numbers are T: read_number).
  template <class Params>
  explicit RigModel(const Params& p)
      : c(plant_coefficients_in<T>(p)), spool(make_component<SpoolRegistry, T>(p.valve_dynamics, p)),
        cylinder(make_component<CylinderRegistry, T>(p.cylinder, p)),
        friction(make_component<FrictionRegistry, T>(p.friction, p)), limits(p.spool),
        stops{p.stroke_m, p.contact_stiffness_n_m, p.contact_damping_n_s_m}, stops_on(p.end_stops) {}
  RigModel() = default;

  /// p_L of a state [Pa]: the cylinder's.
  [[nodiscard]] T load_pressure(const T* x) const noexcept {
    return visit_component(cylinder, [x](const auto& cy) { return cy.load_pressure(x + kCylinderAt); });
  }
  /// The spool that meters the flow, clamped to its travel, for the saturated command [m].
  template <class U>
  [[nodiscard]] T metering(const U& u_sat_m, const T* x) const noexcept {
    return visit_component(spool, [&](const auto& s) { return T(s.metering(T(u_sat_m), x + kSpoolAt, limits)); });
  }
  /// F_f(ẏ) [N].
  [[nodiscard]] T friction_force_n(const T& v_m_s) const noexcept {
    return visit_component(friction, [&v_m_s](const auto& f) { return T(f.force_n(v_m_s)); });
  }

  /// dx/dt for the saturated command u_sat [m] and the external load [N].
  template <class U>
  void rates(const T* x, const U& u_sat_m, const T& load_force_n, T* dxdt) const noexcept {
    const T& y = x[0];
    const T& v = x[1];
    visit_component(spool, [&](const auto& s) {
      visit_component(cylinder, [&](const auto& cy) {
        using S = std::decay_t<decltype(s)>;
        using C = std::decay_t<decltype(cy)>;
        // The spool (valve_dynamics.hpp): the drive limits u, the spool follows, the flow reads
        // the spool clamped to its travel.
        const T u = T(u_sat_m);
        s.rates(u, x + kSpoolAt, dxdt + kSpoolAt);
        for (std::size_t i = S::kStates.size(); i < kNumStates - kSpoolAt; ++i) dxdt[kSpoolAt + i] = T(0.0);
        const T x_v = s.metering(u, x + kSpoolAt, limits);
        // The cylinder: its pressures' rates, and the force they put on the piston.
        const T piston_force_n = cy.rates(y, v, x_v, x + kCylinderAt, dxdt + kCylinderAt);
        for (std::size_t i = C::kStates.size(); i < kSpoolAt - kCylinderAt; ++i) dxdt[kCylinderAt + i] = T(0.0);
        // Eq. (1')
        dxdt[0] = v;
        dxdt[1] = c.inv_mass_1_kg * (-c.damping_n_s_m * v - c.stiffness_n_m * y + piston_force_n - load_force_n -
                                     friction_force_n(v) + (stops_on ? stops.force_n(y, v) : T(0.0)));
      });
    });
  }

};

}  // namespace ehs
