// A Monte Carlo run (montecarlo.cpp) is one run_scenario with the true plant drawn from the
// run's own stream and the model-based controllers designed on the nominal plant. Checked
// with the model-based backstepping law (backstepping.hpp), whose every signal depends on the
// plant it is given, on a tiny study with wide spreads: each row of runs.csv must equal, to
// the bit, the run rebuilt by hand from draw_plant(RunStream(seed, i)) with nominal_plant
// kept at the scenario's plant; and it must differ from a run whose controller sees the drawn
// plant, so that the check tells the two apart.
#include "ehs/io/montecarlo.hpp"
#include "ehs/core/sim/integrator_registry.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/sim/run.hpp"
#include "temp_dir.hpp"

namespace ehs::io {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// runs.csv as rows of named fields.
std::vector<std::vector<std::string>> read_rows(const std::filesystem::path& csv, std::vector<std::string>& header) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  header = split(line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) rows.push_back(split(line));
  return rows;
}

double field(const std::vector<std::string>& header, const std::vector<std::string>& row, const std::string& name) {
  for (std::size_t k = 0; k < header.size(); ++k) {
    // The CSV writes the shortest text that reads back to the same double.
    if (header[k] == name) return std::strtod(row.at(k).c_str(), nullptr);
  }
  ADD_FAILURE() << "no column " << name;
  return 0.0;
}

Scenario tiny_study() {
  Scenario s = paper_scenario(true);
  s.name = "montecarlo_test";
  s.controller_type = ControllerType::of<Backstepping>();
  s.sim.duration_s = 0.5;
  s.sim.integrator = integrator_of<Ros34pw2Integrator>();
  s.windows.clear();
  s.uncertainty.at("mass_kg") = Spread{Spread::Kind::uniform, 0.5, true};
  s.uncertainty.at("discharge_coeff") = Spread{Spread::Kind::uniform, 0.3, true};
  s.uncertainty.at("bulk_modulus_pa") = Spread{Spread::Kind::uniform, 0.3, true};
  return s;
}

TEST(MonteCarlo, EachRunIsTheDrawnPlantUnderTheNominalDesign) {
  const Scenario scenario = tiny_study();
  testing::TempDir dir;
  MonteCarloOptions o;
  o.runs = 3;
  o.threads = 1;
  o.seed = 7;
  o.out_dir = dir.path();
  o.figures = false;
  const MonteCarloResult r = run_montecarlo(scenario, o);
  ASSERT_EQ(r.runs, 3u);
  EXPECT_EQ(r.failed, 0u);

  std::vector<std::string> header;
  const auto rows = read_rows(dir.path() / "runs.csv", header);
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE("run " + std::to_string(i));
    const auto& row = rows[i];
    RunStream stream(o.seed, i);
    Scenario s = scenario;
    s.plant = draw_plant(scenario.plant, scenario.uncertainty, stream);
    s.nominal_plant = scenario.plant;
    EXPECT_EQ(field(header, row, "mass_kg"), s.plant.mass_kg);
    EXPECT_EQ(field(header, row, "discharge_coeff"), s.plant.discharge_coeff);
    EXPECT_EQ(field(header, row, "bulk_modulus_pa"), s.plant.bulk_modulus_pa);
    EXPECT_NE(s.plant.mass_kg, scenario.plant.mass_kg);  // the spreads did move the plant
    NullSink sink;
    const RunOutcome want = run_scenario(s, sink, i);
    ASSERT_EQ(want.sim.status, SimStatus::ok);
    EXPECT_EQ(row.at(1 + kUncertainParameters.size()), "ok");  // run, the parameters, status
    EXPECT_EQ(field(header, row, "t_end_s"), want.sim.t_end_s);
    EXPECT_EQ(field(header, row, "max_abs_error_m"), want.metrics.max_abs_error_m);
    EXPECT_EQ(field(header, row, "rms_error_m"), want.metrics.rms_error_m);
    EXPECT_EQ(field(header, row, "iae_m_s"), want.metrics.iae_m_s);
    EXPECT_EQ(field(header, row, "saturation_time_fraction"), want.metrics.saturation_time_fraction);
    EXPECT_EQ(field(header, row, "saturation_entries"), static_cast<double>(want.metrics.saturation_entries));

    // The controller designed on the drawn plant instead tracks differently: the rows above
    // would not match it.
    Scenario informed = s;
    informed.nominal_plant = s.plant;
    const RunOutcome other = run_scenario(informed, sink, i);
    EXPECT_NE(other.metrics.iae_m_s, want.metrics.iae_m_s);
    EXPECT_NE(other.metrics.rms_error_m, want.metrics.rms_error_m);
  }
}

}  // namespace
}  // namespace ehs::io
