// ehs::tune::run_benchmark's pieces that the command-line test does not reach: a cell's JSON
// (the checkpoint's rows) read back field for field, NaN included; the request's refusals in
// both front-ends' spellings; and a one-cell benchmark whose held-out score is recomputed here
// from the tuned scenario and the held-out plants' definition (Monte Carlo runs robust + k).
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/uncertainty.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/tune/benchmark.hpp"

namespace ehs::tune {
namespace {

namespace fs = std::filesystem;

BenchmarkTask small_task(const std::string& name) {
  const std::vector<io::Override> sets = {
      io::Override("simulation.duration_s=0.5", "test"), io::Override("metrics.windows_s=[]", "test"),
      io::Override("initial_state.y_m=3.5e-3", "test"), io::Override("uncertainty.mass_kg=\"uniform 20%\"", "test")};
  return {name, io::builtin_scenario(sets), name + ".toml"};
}

TEST(Benchmark, ACellReadsBackFromItsJson) {
  BenchmarkCell c;
  c.task = "rig";
  c.law = "pid";
  c.tune_status = "improved";
  c.feasible = true;
  c.tuned_objective = 1.25e-4;
  c.gain_keys = {"pid.k_p", "pid.k_i"};
  c.gains = {12.5, 0.125};
  c.evaluations = 40;
  c.held_out.plants = 3;
  c.held_out.failed = 1;
  c.held_out.first_failure = "plant 2: diverged at t = 0.3 s";
  c.held_out.rms_mean_m = 2.5e-5;
  c.held_out.rms_p95_m = std::numeric_limits<double>::quiet_NaN();
  c.held_out.max_abs_error_m = 1e-4;
  c.held_out.chattering_mean = 0.01;
  c.held_out.chattering_max = 0.02;
  c.held_out.saturation_mean = 0.0;
  c.held_out.saturation_max = 0.5;
  c.status = "diverged";
  c.tuned_toml = "name = \"x\"\n[plant]\nmass_kg = 3.0\n";
  const BenchmarkCell d = cell_from_json(nlohmann::json::parse(to_json(c).dump()));
  EXPECT_EQ(d.task, c.task);
  EXPECT_EQ(d.law, c.law);
  EXPECT_EQ(d.tune_status, c.tune_status);
  EXPECT_EQ(d.feasible, c.feasible);
  EXPECT_EQ(d.tuned_objective, c.tuned_objective);
  EXPECT_EQ(d.gain_keys, c.gain_keys);
  EXPECT_EQ(d.gains, c.gains);
  EXPECT_EQ(d.evaluations, c.evaluations);
  EXPECT_EQ(d.held_out.plants, 3U);
  EXPECT_EQ(d.held_out.failed, 1U);
  EXPECT_EQ(d.held_out.first_failure, c.held_out.first_failure);
  EXPECT_EQ(d.held_out.rms_mean_m, c.held_out.rms_mean_m);
  EXPECT_TRUE(std::isnan(d.held_out.rms_p95_m));  // null in the JSON, NaN again
  EXPECT_EQ(d.held_out.max_abs_error_m, c.held_out.max_abs_error_m);
  EXPECT_EQ(d.held_out.chattering_max, c.held_out.chattering_max);
  EXPECT_EQ(d.held_out.saturation_max, c.held_out.saturation_max);
  EXPECT_EQ(d.status, c.status);
  EXPECT_EQ(d.tuned_toml, c.tuned_toml);
}

std::string refusal(const BenchmarkOptions& o, FrontEnd f) {
  try {
    check_benchmark(o);
  } catch (const ArgumentError& e) {
    return e.shown(f);
  }
  return "";
}

TEST(Benchmark, TheRequestIsRefusedInEachFrontEndsSpelling) {
  BenchmarkOptions o;
  o.tasks = {small_task("a")};
  o.laws = {parse_controller_type("pid")};
  o.max_evals = 8;
  EXPECT_EQ(refusal(o, FrontEnd::command_line), "");
  BenchmarkOptions twice = o;
  twice.tasks.push_back(small_task("a"));
  EXPECT_EQ(refusal(twice, FrontEnd::command_line).rfind("TASK a.toml: a second task named a", 0), 0U)
      << refusal(twice, FrontEnd::command_line);
  EXPECT_EQ(refusal(twice, FrontEnd::python).rfind("tasks=a.toml: a second task named a", 0), 0U);
  BenchmarkOptions slash = o;
  slash.tasks[0].name = "../a";
  EXPECT_NE(refusal(slash, FrontEnd::command_line).find("cannot name a folder of tuned/"), std::string::npos);
  BenchmarkOptions law_twice = o;
  law_twice.laws.push_back(parse_controller_type("pid"));
  EXPECT_EQ(refusal(law_twice, FrontEnd::command_line), "--laws pid: is named twice");
  BenchmarkOptions none = o;
  none.held_out = 0;
  EXPECT_EQ(refusal(none, FrontEnd::python).rfind("held_out=0: must be between 1 and 10000", 0), 0U);
  BenchmarkOptions still = o;
  still.tasks = {{"b", io::builtin_scenario({}), "b.toml"}};  // the paper's scenario spreads nothing
  EXPECT_NE(refusal(still, FrontEnd::command_line).find("spreads no parameter"), std::string::npos);
  BenchmarkOptions few = o;
  few.max_evals = 3;  // tune's own check: 2·(gains + 1) at least
  EXPECT_EQ(refusal(few, FrontEnd::command_line).rfind("--max-evals 3: ", 0), 0U) << refusal(few, FrontEnd::command_line);
}

// The held-out score of a cell, recomputed: plant k is draw_plant over the stream (seed, robust
// + k), run with run index robust + k, on the tuned scenario as tuned_toml writes it.
TEST(Benchmark, TheHeldOutScoreIsTheTunedScenarioOnTheHeldOutPlants) {
  const fs::path dir = fs::temp_directory_path() / "ehs_benchmark_test";
  fs::remove_all(dir);
  BenchmarkOptions o;
  o.tasks = {small_task("paper_short")};
  o.laws = {parse_controller_type("pid")};
  o.max_evals = 8;
  o.robust = 1;
  o.held_out = 3;
  o.seed = 7;
  o.threads = 1;
  o.figures = false;
  o.out_dir = dir;
  const BenchmarkResult r = run_benchmark(o);
  ASSERT_EQ(r.cells.size(), 1U);
  const BenchmarkCell& c = r.cells[0];
  EXPECT_EQ(c.evaluations, 9U);  // the start and the 8 candidates
  const Scenario tuned = io::parse_scenario(c.tuned_toml, "tuned");
  double sum = 0.0;
  double worst = 0.0;
  for (std::size_t k = 0; k < o.held_out; ++k) {
    Scenario s = tuned;
    RunStream stream(o.seed, o.robust + k);
    s.nominal_plant = tuned.nominal();
    s.plant = draw_plant(tuned.plant, tuned.uncertainty, stream);
    struct Discard {
      void operator()(const Sample&) const noexcept {}
    } sink;
    const auto out = run_scenario(s, sink, o.robust + k, o.seed);
    ASSERT_EQ(out.sim.status, SimStatus::ok);
    sum += out.metrics.rms_error_m;
    worst = std::max(worst, out.metrics.max_abs_error_m);
  }
  EXPECT_DOUBLE_EQ(c.held_out.rms_mean_m, sum / 3.0);
  EXPECT_DOUBLE_EQ(c.held_out.max_abs_error_m, worst);
  EXPECT_TRUE(fs::exists(dir / "table.md"));
  EXPECT_TRUE(fs::exists(dir / "tuned" / "paper_short" / "pid.toml"));
  EXPECT_FALSE(fs::exists(dir / ".ehsctl-partial"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ehs::tune
