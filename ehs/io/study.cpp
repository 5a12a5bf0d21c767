#include "ehs/io/study.hpp"

#include <algorithm>
#include <chrono>

#include "ehs/core/control/single_precision.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/io/paper_study.hpp"
#include "ehs/io/parallel.hpp"

namespace ehs::io {

CaseRun run_case(const CaseSpec& spec) {
  CaseRun out;
  CaseSummary& c = out.summary;
  c.name = spec.name;
  c.controller = std::string(to_string(spec.scenario.controller_type));
  c.scenario = spec.scenario;
  c.timeseries = spec.timeseries_in_summary;
  const auto t0 = std::chrono::steady_clock::now();
  if (spec.timeseries) {
    out.csv = std::make_unique<TimeseriesCsvWriter>(*spec.timeseries, RigColumns::of(spec.scenario.plant, spec.scenario.controller_type), spec.columns,
                                                    spec.encoding);
  }
  const double horizon = spec.scenario.sim.duration_s;
  auto last_report = t0;
  std::size_t since_check = 0;
  // Every output sample goes to the CSV (if any); the progress callback sees the time now and
  // then, the clock being read once every 64 samples.
  auto sink = [&](const Sample& s) {
    if (out.csv) (*out.csv)(s);
    if (spec.progress && ++since_check >= 64) {
      since_check = 0;
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report >= std::chrono::milliseconds(100)) {
        last_report = now;
        spec.progress(s.t_s, horizon);
      }
    }
  };
  if (spec.single_precision) {
    // The law in float as the loop's own controller, with the same plant, sensor and metrics.
    ScenarioRunner runner(spec.scenario);
    with_single_precision_law(spec.scenario.controller_type, spec.scenario.controllers, spec.scenario.nominal(),
                              [&](auto& law) {
                                LawAsExternalController external(law, spec.scenario.sim.sample_time_s);
                                c.outcome.sim = runner.run_with(external, sink);
                              });
    c.outcome.metrics = runner.metrics();
  } else {
    c.outcome = run_scenario(spec.scenario, sink);
  }
  if (spec.progress) spec.progress(c.outcome.sim.t_end_s, horizon);
  c.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::vector<CaseRun> run_cases(const std::vector<CaseSpec>& specs, unsigned threads) {
  std::vector<CaseRun> runs(specs.size());
  parallel_for(specs.size(), threads, [&](std::size_t i) { runs[i] = run_case(specs[i]); });
  return runs;
}

void commit_cases(std::vector<CaseRun>& runs, const std::filesystem::path& summary_path,
                  const std::string& extra_json) {
  std::vector<CaseSummary> cases;
  cases.reserve(runs.size());
  for (const auto& r : runs) cases.push_back(r.summary);
  AtomicFile summary(summary_path);
  summary.write(summary_json(cases, extra_json));
  for (auto& r : runs) {
    if (r.csv) r.csv->commit();
  }
  summary.commit();
}

std::vector<Scenario> paper_cases(const Scenario& base) {
  Scenario with = base;
  with.name = "proposed";
  with.controller_type = ControllerType::of<RobustNnBackstepping>();
  with.config<RobustNnConfig>().nn_enabled = true;
  Scenario without = base;
  without.name = "without_nn";
  without.controller_type = ControllerType::of<RobustNnBackstepping>();
  without.config<RobustNnConfig>().nn_enabled = false;
  return {with, without};
}

std::optional<double> paper_window_error(const CaseSummary& c) {
  for (const auto& w : c.outcome.metrics.windows) {
    if (w.t0_s == kPaperWindow.t0_s && w.t1_s == kPaperWindow.t1_s && w.samples > 0) return w.max_abs_error_m;
  }
  return std::nullopt;
}

double improvement(double with_nn_m, double without_nn_m) noexcept {
  return (without_nn_m - with_nn_m) / without_nn_m;
}

}  // namespace ehs::io
