// `simulation.integrator = "auto"` (ehs/core/sim/integrator_choice.hpp): what it resolves to
// for each plant and controller, that a run under it is the run of the integrator it names,
// and how the choice is reported.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/control/registry.hpp"
#include "ehs/core/sim/integrator_registry.hpp"
#include "ehs/core/sim/integrator_choice.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs {
namespace {

TEST(IntegratorChoice, AutoIsTheDefaultAndParses) {
  EXPECT_EQ(SimConfig{}.integrator, Integrator::automatic());
  EXPECT_EQ(paper_scenario(true).sim.integrator, Integrator::automatic());
  EXPECT_EQ(parse_integrator("auto"), Integrator::automatic());
  EXPECT_EQ(to_string(Integrator::automatic()), "auto");
  EXPECT_THROW((void)parse_integrator("automatic"), std::invalid_argument);
}

TEST(IntegratorChoice, ANamedIntegratorIsKept) {
  const ActuatorParams paper{};
  for (const Integrator named : {integrator_of<Rk4Integrator>(), integrator_of<Dopri5Integrator>(), integrator_of<Bs3Integrator>(), integrator_of<Ros34pw2Integrator>()}) {
    for (const ControllerType c : kAllControllers) {
      EXPECT_EQ(resolve_integrator(named, paper, c), named) << to_string(named) << ", " << c.name();
    }
  }
}

TEST(IntegratorChoice, AutoPerPlantAndController) {
  // The measured choice (docs/performance.md, "The default integrator").
  const ActuatorParams paper{};
  for (const ControllerType c : kAllControllers) {
    EXPECT_EQ(resolve_integrator(Integrator::automatic(), paper, c), integrator_of<Ros34pw2Integrator>()) << c.name();
  }
  ActuatorParams rig = paper;
  rig.valve_dynamics = ValveDynamics::of<SecondOrderSpool<>>();
  for (const ControllerType c : kAllControllers) {
    EXPECT_EQ(resolve_integrator(Integrator::automatic(), rig, c), integrator_of<Dopri5Integrator>()) << c.name();
  }
}

struct Trace {
  std::vector<double> y;
  void operator()(const Sample& s) { y.push_back(s.x.y_m); }
};

Trace run_short(Integrator integ, ControllerType controller) {
  Scenario s = paper_scenario(true);
  s.sim.duration_s = 0.5;
  s.windows.clear();
  s.sim.integrator = integ;
  s.controller_type = controller;
  Trace t;
  EXPECT_EQ(run_scenario(s, t).sim.status, SimStatus::ok);
  return t;
}

TEST(IntegratorChoice, AnAutoRunIsTheRunOfTheIntegratorItNames) {
  for (const ControllerType c : {ControllerType::of<RobustNnBackstepping>(), ControllerType::of<Pid>()}) {
    const Integrator named = resolve_integrator(Integrator::automatic(), ActuatorParams{}, c);
    const Trace a = run_short(Integrator::automatic(), c);
    const Trace b = run_short(named, c);
    EXPECT_EQ(a.y, b.y) << c.name();  // bit for bit
    // and not rk4's (the two agree only to the integrators' accuracy)
    const Trace r = run_short(integrator_of<Rk4Integrator>(), c);
    ASSERT_EQ(a.y.size(), r.y.size());
    EXPECT_NE(a.y, r.y) << c.name();
  }
}

TEST(IntegratorChoice, TheReportNamesWhatRan) {
  Scenario s = paper_scenario(true);
  EXPECT_EQ(ran_integrator(s), integrator_of<Ros34pw2Integrator>());
  EXPECT_EQ(describe_integration(s), "continuous mode, ros34pw2 (auto), rel_tol = 1e-06");
  s.sim.integrator = integrator_of<Rk4Integrator>();
  EXPECT_EQ(describe_integration(s), "continuous mode, rk4 at dt = 1e-05 s");
  s.sim.integrator = integrator_of<Bs3Integrator>();
  EXPECT_EQ(describe_integration(s), "continuous mode, bs3, rel_tol = 1e-06");
  s.sim.mode = SimMode::sampled;  // the plant's fixed RK4 sub-steps, whatever is asked
  EXPECT_EQ(ran_integrator(s), integrator_of<Rk4Integrator>());
  EXPECT_EQ(describe_integration(s), "sampled mode, T_s = 1e-04 s, rk4 sub-steps of dt = 1e-05 s");
}

}  // namespace
}  // namespace ehs
