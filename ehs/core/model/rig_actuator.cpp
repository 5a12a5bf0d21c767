#include "ehs/core/model/rig_actuator.hpp"

namespace ehs {

RigActuator::RigActuator(const ActuatorParams& params, const LoadProfile& load)
    : p_(params), load_(load) {
  p_.validate();
  load_.validate();
  model_ = RigModel<double>(p_);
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
      model_.spool, model_.cylinder);
  return idx;
}

StateInfo RigActuator::state(std::size_t i) const noexcept {
  return std::visit(
      [i](const auto& s, const auto& c) {
        if (i >= kCylinderAt && i - kCylinderAt < c.kStates.size()) return c.kStates[i - kCylinderAt];
        if (i >= kSpoolAt && i - kSpoolAt < s.kStates.size()) return s.kStates[i - kSpoolAt];
        return i < kNumStates ? kStates[i] : StateInfo{};
      },
      model_.spool, model_.cylinder);
}

RigActuator::StateVector RigActuator::initial(const State& x0) const noexcept {
  StateVector x{};
  x[0] = x0.y_m;
  x[1] = x0.v_m_s;
  std::visit([&](const auto& c) { c.initial(x0.p_L_pa, &x[kCylinderAt]); }, model_.cylinder);
  return x;
}

PlantExtras RigActuator::extras(const StateVector& x, double u_m) const noexcept {
  PlantExtras e;
  e.x_v_m = visit_component(model_.spool, [&](const auto& s) { return s.metering(sat(u_m), &x[kSpoolAt], p_.spool); });
  if (records(ComponentColumns::chambers)) {
    e.p_A_pa = x[kCylinderAt];
    e.p_B_pa = x[kCylinderAt + 1];
  }
  return e;
}

void RigActuator::derivatives_with_load(const StateVector& x, double u_m, double load_force_n,
                                        StateVector& dxdt) const noexcept {
  // Eq. (1') and the components' rates, in the one law identification differentiates.
  model_.rates(x.data(), sat(u_m), load_force_n, dxdt.data());
}

}  // namespace ehs
