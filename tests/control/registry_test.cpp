// The registries (ehs/core/control/registry.hpp, ehs/core/reference/registry.hpp): what the
// rest of ehsctl derives from them must match each entry's own declarations.
#include <set>
#include <string>
#include <variant>

#include <gtest/gtest.h>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/reference/reference.hpp"
#include "ehs/core/sim/augmented_system.hpp"

namespace ehs {
namespace {

TEST(ControllerRegistry, NamesAreUniqueAndParseBack) {
  std::set<std::string> names;
  for (const auto t : kAllControllers) {
    EXPECT_TRUE(names.insert(std::string(t.name())).second) << t.name();
    EXPECT_EQ(parse_controller_type(t.name()), t);
    EXPECT_FALSE(describe(t).empty()) << t.name();
  }
  EXPECT_EQ(names.size(), ControllerRegistry::size);
  EXPECT_THROW((void)parse_controller_type("lqr"), std::invalid_argument);
  // The default is the paper's law, the registry's first line.
  EXPECT_EQ(ControllerType{}, ControllerType::of<RobustNnBackstepping>());
  EXPECT_EQ(ControllerType{}.name(), "robust_nn_backstepping");
}

TEST(ControllerRegistry, InfoComesFromEachEntry) {
  const auto& aux = ControllerType::of<AuxBackstepping>().info();
  ASSERT_EQ(aux.sections.size(), 2u);
  EXPECT_EQ(aux.sections[0], "backstepping");
  EXPECT_EQ(aux.sections[1], "aux_backstepping");
  ASSERT_EQ(aux.states.size(), 1u);
  EXPECT_EQ(aux.states[0].name, "lambda");
  EXPECT_EQ(aux.states[0].unit, "Pa");
  EXPECT_TRUE(aux.uses_nominal_plant);
  const auto& pid = ControllerType::of<Pid>().info();
  EXPECT_EQ(pid.states.size(), 2u);
  EXPECT_FALSE(pid.uses_nominal_plant);
  EXPECT_TRUE(ControllerType::of<Backstepping>().info().states.empty());
  EXPECT_EQ(ControllerType::of<RobustBackstepping>().info().sections[0], "controller");
}

TEST(ControllerRegistry, MakeBuildsTheNamedLawWithTheScenariosConfiguration) {
  ControllerConfigs configs;
  configs.get<PidConfig>().k_p = 12.5;
  configs.get<RobustNnConfig>().k_e = 3.0;
  ActuatorParams nominal;
  nominal.supply_pressure_pa = 90e5;
  const AnyController pid = make_controller(ControllerType::of<Pid>(), configs, nominal);
  ASSERT_TRUE(std::holds_alternative<Pid>(pid));
  EXPECT_EQ(std::get<Pid>(pid).config().k_p, 12.5);
  // robust_backstepping is the paper's law with its NN term off, on the nominal plant's p_s.
  const AnyController rb = make_controller(ControllerType::of<RobustBackstepping>(), configs, nominal);
  ASSERT_TRUE(std::holds_alternative<RobustNnBackstepping>(rb));
  EXPECT_FALSE(std::get<RobustNnBackstepping>(rb).config().nn_enabled);
  EXPECT_EQ(std::get<RobustNnBackstepping>(rb).config().k_e, 3.0);
  EXPECT_EQ(std::get<RobustNnBackstepping>(rb).supply_pressure_pa(), 90e5);
  const AnyController rnn = make_controller(ControllerType{}, configs, nominal);
  EXPECT_TRUE(std::get<RobustNnBackstepping>(rnn).config().nn_enabled);
  const AnyController aux = make_controller(ControllerType::of<AuxBackstepping>(), configs, nominal);
  EXPECT_EQ(std::get<AuxBackstepping>(aux).model().nominal().supply_pressure_pa, 90e5);
  configs.get<PidConfig>().k_p = -1.0;
  EXPECT_THROW((void)make_controller(ControllerType::of<Pid>(), configs, nominal), std::invalid_argument);
}

TEST(ControllerRegistry, SampleTimeCheckIsTheChosenControllersOnly) {
  ControllerConfigs configs;
  configs.get<PidConfig>().derivative_filter_rad_s = 2e4;  // N·T_s = 2 at 1e-4 s
  const ActuatorParams nominal;
  check::Problems pid;
  validate_controller(ControllerType::of<Pid>(), configs, nominal, 1e-4, pid);
  ASSERT_EQ(pid.items().size(), 1u);
  EXPECT_EQ(pid.items()[0].field, "pid.derivative_filter_rad_s");
  check::Problems paper;
  validate_controller(ControllerType{}, configs, nominal, 1e-4, paper);
  EXPECT_TRUE(paper.empty());
  check::Problems continuous;
  validate_controller(ControllerType::of<Pid>(), configs, nominal, 0.0, continuous);
  EXPECT_TRUE(continuous.empty());
}

// The error scales of the augmented state are the plant's and the controller's own: λ in Pa
// is scaled as p_L (1e5), not as a unitless 1.
TEST(ControllerRegistry, StateScalesReachTheLoop) {
  using AuxSys = detail::AugmentedSystem<Actuator, AuxBackstepping, Reference>;
  constexpr auto aux = AuxSys::scales();
  EXPECT_EQ(aux.size(), 4u);
  EXPECT_EQ(aux[0], 0.01);
  EXPECT_EQ(aux[1], 0.01);
  EXPECT_EQ(aux[2], 1e5);
  EXPECT_EQ(aux[3], 1e5);
  constexpr auto paper = detail::AugmentedSystem<Actuator, RobustNnBackstepping, Reference>::scales();
  EXPECT_EQ(paper[3], 1.0);
  constexpr auto pid = detail::AugmentedSystem<Actuator, Pid, Reference>::scales();
  EXPECT_EQ(pid[3], 0.01);
  EXPECT_EQ(pid[4], 0.01);
}

TEST(ReferenceRegistry, NamesAreUniqueAndParseBack) {
  std::set<std::string> names;
  for (const auto t : ReferenceType::all()) {
    EXPECT_TRUE(names.insert(std::string(t.name())).second) << t.name();
    EXPECT_EQ(parse_reference_type(t.name()), t);
    EXPECT_FALSE(t.description().empty());
  }
  EXPECT_EQ(names.size(), ReferenceRegistry::size);
  EXPECT_EQ(ReferenceType{}, ReferenceType::of<Sinusoid>());
  EXPECT_EQ(ReferenceType::of<TableTrajectory>().name(), "csv");
}

TEST(ReferenceRegistry, EachKindIsBuiltFromItsOwnParameters) {
  ReferenceSpec spec;
  spec.type = ReferenceType::of<Chirp>();
  spec.params_of<Chirp>().end_frequency_hz = 4.0;
  spec.params_of<Sinusoid>().frequency_hz = 0.5;  // not the chirp's
  const Reference chirp(spec);
  EXPECT_EQ(chirp.type(), ReferenceType::of<Chirp>());
  EXPECT_NEAR(chirp.cycle_s(), 0.25, 1e-15);  // 1/f₁
  spec.type = ReferenceType::of<Sinusoid>();
  EXPECT_NEAR(Reference(spec).cycle_s(), 2.0, 1e-15);  // 1/0.5 Hz
  spec.type = ReferenceType::of<TableTrajectory>();
  EXPECT_THROW(Reference{spec}, std::invalid_argument);  // no samples
  spec.params_of<TableTrajectory>().t_s = {0.0, 1.0};
  spec.params_of<TableTrajectory>().y_m = {0.01, 0.02};
  const Reference table(spec);
  EXPECT_NEAR(table.sample(0.5).y_m, 0.015, 1e-15);  // pchip on two samples is the line
  EXPECT_EQ(table.cycle_s(), 0.0);
  check::Problems short_table;
  spec.validate_horizon(short_table, 3.0);
  EXPECT_EQ(short_table.items().size(), 1u);  // it covers [0, 1] s, not [0, 3] s
}

}  // namespace
}  // namespace ehs
