// What ehs::io reads from the closed sets' registries: the integrators
// (ehs/core/sim/integrator_registry.hpp) and the plant components' parameters
// (ehs/core/model/plant_components.hpp). Each test fails when a consumer does not see a
// registered entry.
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/parameters.hpp"
#include "ehs/core/sim/integrator.hpp"
#include "ehs/core/sim/integrator_choice.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/scenario_schema.hpp"

namespace ehs::io {
namespace {

// simulation.integrator offers "auto" and every registered method, and says what each is; each
// name is accepted by --set and reads back.
TEST(Registries, TheSchemaOffersEveryIntegrator) {
  const FieldSpec* f = find_field("simulation", "integrator");
  ASSERT_NE(f, nullptr);
  const auto names = integrator_names();
  ASSERT_EQ(f->choices.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(f->choices[i], names[i]);
  const std::string doc(f->doc);
  std::string auto_text = "\"auto\" (the default), ";
  auto_text.append(kAutoIntegratorDescription).append(": ").append(describe_auto_choice());
  EXPECT_NE(doc.find(auto_text), std::string::npos) << doc;
  for (const auto& m : integrator_infos()) {
    std::string entry = "\"";
    entry.append(m.name).append("\", ").append(m.description);
    EXPECT_NE(doc.find(entry), std::string::npos) << m.name;
    std::string assignment = "simulation.integrator=";
    assignment.append(m.name);
    const std::vector<Override> set = {Override(assignment, "test")};
    const Scenario s = builtin_scenario(set);
    EXPECT_EQ(to_string(s.sim.integrator), m.name);
  }
}

// rel_tol's text names exactly the adaptive methods.
TEST(Registries, RelTolIsSaidOfTheAdaptiveIntegrators) {
  const FieldSpec* f = find_field("simulation", "rel_tol");
  ASSERT_NE(f, nullptr);
  const std::string doc(f->doc);
  const std::string head = doc.substr(0, doc.find(':'));
  EXPECT_EQ(head, adaptive_integrator_names());
  for (const auto& m : integrator_infos()) {
    EXPECT_EQ(head.find(m.name) != std::string::npos, m.policy.adaptive) << m.name << " in '" << head << "'";
  }
}

// The keys a component's Parameters::describe declares, by section.
struct ComponentKeys : NullFieldVisitor<ActuatorParams> {
  std::string_view section;
  std::vector<std::string> keys;
  template <class... Path>
  void number(std::string_view key, std::string_view, std::string_view, std::string_view, Path...) {
    add(key);
  }
  template <class... Path>
  void number(std::string_view key, std::string_view, std::string_view, std::string_view, ParameterTags, Path...) {
    add(key);
  }
  void flag(std::string_view key, std::string_view, bool ActuatorParams::*, ParameterTags = {}) { add(key); }
  void add(std::string_view key) { keys.push_back(std::string(section).append(".").append(key)); }
};

// Every registered component's parameters are fields of the plant's (a base of ActuatorParams)
// and keys of the schema, read back at their defaults, and only the true plant reads them.
TEST(Registries, EveryComponentsParametersAreSchemaKeys) {
  const Scenario s = builtin_scenario({});
  std::size_t with_keys = 0;
  [&]<class... Ps>(TypeList<Ps...>) {
    const auto one = [&]<class Q>(Q* /*tag*/) {
      static_assert(std::is_base_of_v<Q, ActuatorParams>);
      ComponentKeys v;
      for (const std::string_view section : {"plant", "valve", "friction", "end_stops", "pressure_limits"}) {
        v.section = section;
        Q::template describe<ActuatorParams>(v, section);
      }
      // A component with fields declares them; an empty one (NoParameters) declares none.
      EXPECT_EQ(v.keys.empty(), std::is_empty_v<Q>) << typeid(Q).name();
      if (!v.keys.empty()) ++with_keys;
      for (const std::string& key : v.keys) {
        const std::size_t dot = key.find('.');
        const FieldSpec* f = find_field(key.substr(0, dot), key.substr(dot + 1));
        ASSERT_NE(f, nullptr) << key;
        EXPECT_TRUE(f->tags.rig_only) << key;
        ASSERT_TRUE(f->get) << key;
        (void)f->get(s);
      }
    };
    (one(static_cast<Ps*>(nullptr)), ...);
  }(ComponentParameterList{});
  // first_order, second_order, two_chamber, stribeck, the end stops, the pressure limits.
  EXPECT_EQ(with_keys, 6U);
}

// Each slot's choice key offers every registered component and says what each is.
template <class Registry>
void expect_choices_described(std::string_view section, std::string_view key) {
  const FieldSpec* f = find_field(section, key);
  ASSERT_NE(f, nullptr) << section << "." << key;
  const std::string doc(f->doc);
  ASSERT_EQ(f->choices.size(), Registry::size);
  for (std::size_t i = 0; i < Registry::size; ++i) {
    const auto& info = ComponentType<Registry>::kInfos[i];
    EXPECT_EQ(f->choices[i], info.name);
    std::string entry = "\"";
    entry.append(info.name).append("\" = ").append(info.description);
    EXPECT_NE(doc.find(entry), std::string::npos) << entry << " in " << doc;
  }
}

TEST(Registries, EverySlotsKeyDescribesEveryComponent) {
  expect_choices_described<SpoolRegistry>("valve", "dynamics");
  expect_choices_described<CylinderRegistry>("plant", "model");
  expect_choices_described<FrictionRegistry>("friction", "model");
}

}  // namespace
}  // namespace ehs::io
