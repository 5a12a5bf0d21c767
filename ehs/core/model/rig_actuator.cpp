#include "ehs/core/model/rig_actuator.hpp"

namespace ehs {

RigActuator::RigActuator(const ActuatorParams& params, const LoadProfile& load)
    : p_(params), load_(load) {
  p_.validate();
  load_.validate();
  c_ = plant_coefficients(p_);
  spool_ = make_component(p_.valve_dynamics, p_);
  cylinder_ = make_component(p_.cylinder, p_);
  friction_ = make_component(p_.friction, p_);
  stops_on_ = p_.end_stops;
  stops_ = {p_.stroke_m, p_.contact_stiffness_n_m, p_.contact_damping_n_s_m};
}

UsedStates RigActuator::used_states() const noexcept {
  UsedStates idx;
  idx.push_back(0);
  idx.push_back(1);
  std::visit(
      [&idx](const auto& s, const auto& c) {
        for (std::size_t i = 0; i < c.kStates.size(); ++i) idx.push_back(kCylinderAt + i);
        for (std::size_t i = 0; i < s.kStates.size(); ++i) idx.push_back(kSpoolAt + i);
      },
      spool_, cylinder_);
  return idx;
}

StateInfo RigActuator::state(std::size_t i) const noexcept {
  return std::visit(
      [i](const auto& s, const auto& c) {
        if (i >= kCylinderAt && i - kCylinderAt < c.kStates.size()) return c.kStates[i - kCylinderAt];
        if (i >= kSpoolAt && i - kSpoolAt < s.kStates.size()) return s.kStates[i - kSpoolAt];
        return i < kNumStates ? kStates[i] : StateInfo{};
      },
      spool_, cylinder_);
}

RigActuator::StateVector RigActuator::initial(const State& x0) const noexcept {
  StateVector x{};
  x[0] = x0.y_m;
  x[1] = x0.v_m_s;
  std::visit([&](const auto& c) { c.initial(x0.p_L_pa, &x[kCylinderAt]); }, cylinder_);
  return x;
}

PlantExtras RigActuator::extras(const StateVector& x, double u_m) const noexcept {
  PlantExtras e;
  e.x_v_m = visit_component(spool_, [&](const auto& s) { return s.metering(sat(u_m), &x[kSpoolAt], p_.spool); });
  if (records(ComponentColumns::chambers)) {
    e.p_A_pa = x[kCylinderAt];
    e.p_B_pa = x[kCylinderAt + 1];
  }
  return e;
}

void RigActuator::derivatives_with_load(const StateVector& x, double u_m, double load_force_n,
                                        StateVector& dxdt) const noexcept {
  const double y = x[0];
  const double v = x[1];
  const double u_sat = sat(u_m);
  visit_component(spool_, [&](const auto& spool) {
    visit_component(cylinder_, [&](const auto& cylinder) {
      using S = std::decay_t<decltype(spool)>;
      using C = std::decay_t<decltype(cylinder)>;
      // The spool (valve_dynamics.hpp): the drive limits u, the spool follows, the flow reads
      // the spool clamped to its travel. A place a component leaves empty has rate 0.
      spool.rates(u_sat, &x[kSpoolAt], &dxdt[kSpoolAt]);
      for (std::size_t i = S::kStates.size(); i < kNumStates - kSpoolAt; ++i) dxdt[kSpoolAt + i] = 0.0;
      const double x_v = spool.metering(u_sat, &x[kSpoolAt], p_.spool);
      // The cylinder: its pressures' rates, and the force they put on the piston.
      const double piston_force_n = cylinder.rates(y, v, x_v, &x[kCylinderAt], &dxdt[kCylinderAt]);
      for (std::size_t i = C::kStates.size(); i < kSpoolAt - kCylinderAt; ++i) dxdt[kCylinderAt + i] = 0.0;
      // Eq. (1'): m ÿ = −b ẏ − k y + F_p − F_L − F_f(ẏ) + F_stop(y, ẏ)
      dxdt[0] = v;
      dxdt[1] = c_.inv_mass_1_kg * (-c_.damping_n_s_m * v - c_.stiffness_n_m * y + piston_force_n - load_force_n -
                                    friction_force_n(v) + stop_force_n(y, v));
    });
  });
}

}  // namespace ehs
