#include "ehs/core/sim/integrator_choice.hpp"

#include <cstddef>

#include "ehs/core/sim/integrator_registry.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

namespace {

// The method "auto" runs on a plant of `kind`: the one whose kAutoFor holds it.
constexpr std::size_t auto_method(PlantKind kind) noexcept {
  for (std::size_t i = 0; i < kIntegratorInfos.size(); ++i) {
    for (const PlantKind k : kIntegratorInfos[i].auto_for) {
      if (k == kind) return i;
    }
  }
  return kIntegratorInfos.size();
}

constexpr bool every_kind_claimed_once() noexcept {
  for (const PlantKind kind : kPlantKinds) {
    std::size_t claims = 0;
    for (const auto& m : kIntegratorInfos) {
      for (const PlantKind k : m.auto_for) claims += k == kind ? 1 : 0;
    }
    if (claims != 1) return false;
  }
  return true;
}
static_assert(every_kind_claimed_once(), "\"auto\" needs exactly one registered integrator per plant kind (kAutoFor)");

}  // namespace

PlantKind plant_kind(const ActuatorParams& plant) noexcept {
  return plant.is_paper_plant() ? PlantKind::paper : PlantKind::rig;
}

std::string_view describe(PlantKind kind) noexcept {
  return kind == PlantKind::paper ? "the paper's plant, whatever the law" : "the rig's";
}

std::string describe_auto_choice() {
  std::string text;
  for (const PlantKind kind : kPlantKinds) {
    text.append(text.empty() ? "" : ", ")
        .append(kIntegratorInfos[auto_method(kind)].name)
        .append(" for ")
        .append(describe(kind));
  }
  return text;
}

Integrator resolve_integrator(Integrator requested, const ActuatorParams& plant, ControllerType controller) noexcept {
  if (!requested.is_automatic()) return requested;
  (void)controller;  // the same choice for every law (integrator_choice.hpp)
  return Integrator::method_at(auto_method(plant_kind(plant)));
}

Integrator ran_integrator(const Scenario& scenario) noexcept {
  if (scenario.sim.mode == SimMode::sampled) return integrator_of<Rk4Integrator>();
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
  if (sim.integrator.is_automatic()) text += " (auto)";
  if (!info(ran).policy.adaptive) return text + " at dt = " + check::format_value(sim.dt_s) + " s";
  return text + ", rel_tol = " + check::format_value(sim.rel_tol);
}

}  // namespace ehs
