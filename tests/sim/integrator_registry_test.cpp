// The integrator registry (ehs/core/sim/integrator_registry.hpp) and what core derives from it:
// every registered method parses by its name and back, is offered among the names, is named by
// the parser's refusal, runs the paper scenario through run_scenario's dispatch as its own loop
// runs it, and is what "auto" picks for exactly the plants it claims. A consumer that keeps a
// list of its own fails here once a method is registered that the list lacks.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/control/registry.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/reference/sinusoid.hpp"
#include "ehs/core/sim/integrator_choice.hpp"
#include "ehs/core/sim/integrator_registry.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs {
namespace {

TEST(IntegratorRegistry, EveryMethodParsesByItsNameAndBack) {
  ASSERT_EQ(integrator_infos().size(), IntegratorRegistry::size);
  const auto names = integrator_names();
  ASSERT_EQ(names.size(), IntegratorRegistry::size + 1);
  EXPECT_EQ(names[0], "auto");
  for (std::size_t i = 0; i < IntegratorRegistry::size; ++i) {
    const Integrator m = Integrator::method_at(i);
    const IntegratorInfo& in = integrator_infos()[i];
    EXPECT_FALSE(in.name.empty());
    EXPECT_FALSE(in.description.empty()) << in.name;
    EXPECT_EQ(to_string(m), in.name);
    EXPECT_EQ(parse_integrator(in.name), m) << in.name;
    EXPECT_EQ(names[i + 1], in.name);
    EXPECT_EQ(&info(m), &in);
  }
  EXPECT_EQ(to_string(Integrator::automatic()), "auto");
  EXPECT_EQ(parse_integrator("auto"), Integrator::automatic());
}

TEST(IntegratorRegistry, TheRefusalNamesEveryChoice) {
  try {
    (void)parse_integrator("rk5");
    FAIL() << "rk5 parsed";
  } catch (const std::invalid_argument& e) {
    for (const auto name : integrator_names()) {
      EXPECT_NE(std::string(e.what()).find("\"" + std::string(name) + "\""), std::string::npos) << name << ": " << e.what();
    }
  }
}

TEST(IntegratorRegistry, TheTypedNamesAreTheRegistrysPlaces) {
  EXPECT_EQ(integrator_of<Rk4Integrator>(), parse_integrator("rk4"));
  EXPECT_EQ(integrator_of<Dopri5Integrator>(), parse_integrator("dopri5"));
  EXPECT_EQ(integrator_of<Bs3Integrator>(), parse_integrator("bs3"));
  EXPECT_EQ(integrator_of<Ros34pw2Integrator>(), parse_integrator("ros34pw2"));
  EXPECT_FALSE(info(integrator_of<Rk4Integrator>()).policy.adaptive);
  EXPECT_TRUE(info(integrator_of<Ros34pw2Integrator>()).policy.dense_output);
  EXPECT_FALSE(info(integrator_of<Dopri5Integrator>()).policy.dense_output);
}

TEST(IntegratorRegistry, AutoPicksTheMethodThatClaimsThePlant) {
  ActuatorParams paper{};
  ActuatorParams rig = paper;
  rig.valve_dynamics = ValveDynamics::of<SecondOrderSpool<>>();
  EXPECT_EQ(plant_kind(paper), PlantKind::paper);
  EXPECT_EQ(plant_kind(rig), PlantKind::rig);
  const std::string choice = describe_auto_choice();
  for (const ActuatorParams* plant : {&paper, &rig}) {
    const Integrator picked = resolve_integrator(Integrator::automatic(), *plant, ControllerType{});
    ASSERT_FALSE(picked.is_automatic());
    std::size_t claims = 0;
    for (std::size_t i = 0; i < integrator_infos().size(); ++i) {
      for (const PlantKind k : integrator_infos()[i].auto_for) {
        if (k != plant_kind(*plant)) continue;
        ++claims;
        EXPECT_EQ(picked, Integrator::method_at(i));
      }
    }
    EXPECT_EQ(claims, 1u);
    EXPECT_NE(choice.find(std::string(to_string(picked)) + " for " + std::string(describe(plant_kind(*plant)))),
              std::string::npos)
        << choice;
  }
}

TEST(IntegratorRegistry, TheAdaptiveOnesAreTheOnesRelTolIsFor) {
  const std::string text = adaptive_integrator_names();
  for (const auto& m : integrator_infos()) {
    EXPECT_EQ(text.find(m.name) != std::string::npos, m.policy.adaptive) << m.name << " in '" << text << "'";
  }
}

// y at the output times (what run_scenario hands its sink).
struct Trace {
  std::vector<double> y;
  void operator()(const Sample& s) {
    if (s.at_output) y.push_back(s.x.y_m);
  }
};

// Every registered method runs the paper scenario (0.05 s) through run_scenario, as its own
// simulate() runs it: the dispatch reaches each entry, bit for bit.
TEST(IntegratorRegistry, EveryMethodRunsThePaperScenarioThroughTheDispatch) {
  for_each_type(IntegratorRegistry{}, [](auto method) {
    using M = typename decltype(method)::type;
    Scenario s = paper_scenario(true);
    s.sim.duration_s = 0.05;
    s.windows.clear();
    s.sim.integrator = parse_integrator(M::kName);
    Trace dispatched;
    const RunOutcome out = run_scenario(s, dispatched);
    EXPECT_EQ(out.sim.status, SimStatus::ok) << M::kName;
    EXPECT_EQ(ran_integrator(s), integrator_of<M>());
    const Actuator plant(s.plant, s.load);
    const RobustNnBackstepping ctrl(s.config<RobustNnConfig>(), s.nominal());
    const Sinusoid ref(s.reference.params_of<Sinusoid>());
    Trace direct;
    const SimResult res = M::simulate(plant, ctrl, ref, s.sim, direct);
    EXPECT_EQ(res.steps, out.sim.steps) << M::kName;
    EXPECT_EQ(dispatched.y, direct.y) << M::kName;
    if (!M::kPolicy.adaptive) {
      EXPECT_EQ(res.steps, s.sim.num_steps()) << M::kName;
    }
  });
}

}  // namespace
}  // namespace ehs
