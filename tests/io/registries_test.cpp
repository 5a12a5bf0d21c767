// What ehs::io reads from the closed sets' registries: the integrators
// (ehs/core/sim/integrator_registry.hpp). Each test fails when a consumer does not see a
// registered entry.
#include <string>
#include <vector>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ehs::io
