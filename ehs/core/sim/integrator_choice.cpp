#include "ehs/core/sim/integrator_choice.hpp"

#include "ehs/core/validation.hpp"

namespace ehs {

Integrator resolve_integrator(Integrator requested, const ActuatorParams& plant, ControllerType controller) noexcept {
  if (requested != Integrator::automatic) return requested;
  (void)controller;  // the same choice for every law (integrator_choice.hpp)
  return plant.is_paper_plant() ? Integrator::ros34pw2 : Integrator::dopri5;
}

Integrator ran_integrator(const Scenario& scenario) noexcept {
  if (scenario.sim.mode == SimMode::sampled) return Integrator::rk4;
  return resolve_integrator(scenario.sim.integrator, scenario.plant, scenario.controller_type);
}

std::string describe_integration(const Scenario& scenario) {
  const SimConfig& sim = scenario.sim;
  if (sim.mode == SimMode::sampled) {
    return "sampled mode, T_s = " + check::format_value(sim.sample_time_s) + " s, rk4 sub-steps of dt = " +
           check::format_value(sim.dt_s) + " s";
  }
  const Integrator ran = ran_integrator(scenario);
  std::string text = "continuous mode, " + std::string(to_string(ran));
  if (sim.integrator == Integrator::automatic) text += " (auto)";
  if (ran == Integrator::rk4) return text + " at dt = " + check::format_value(sim.dt_s) + " s";
  return text + ", rel_tol = " + check::format_value(sim.rel_tol);
}

}  // namespace ehs
