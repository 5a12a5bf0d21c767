#include "ehs/io/study.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include "ehs/core/sim/run.hpp"
#include "ehs/io/paper_study.hpp"

namespace ehs::io {

CaseRun run_case(const CaseSpec& spec) {
  CaseRun out;
  CaseSummary& c = out.summary;
  c.name = spec.name;
  c.controller = std::string(RobustNnBackstepping::kName);
  c.scenario = spec.scenario;
  c.timeseries = spec.timeseries_in_summary;
  const auto t0 = std::chrono::steady_clock::now();
  if (spec.timeseries) {
    out.csv = std::make_unique<TimeseriesCsvWriter>(*spec.timeseries);
    c.outcome = run_scenario(spec.scenario, *out.csv);
  } else {
    NullSink sink;
    c.outcome = run_scenario(spec.scenario, sink);
  }
  c.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::vector<CaseRun> run_cases(const std::vector<CaseSpec>& specs, unsigned threads) {
  std::vector<CaseRun> runs(specs.size());
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(specs.size(), 1)));
  std::atomic<std::size_t> next{0};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (std::size_t i = next++; i < specs.size(); i = next++) {
      try {
        runs[i] = run_case(specs[i]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
      }
    }
  };
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (unsigned k = 0; k < threads; ++k) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (first_error) std::rethrow_exception(first_error);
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
  with.controller.nn_enabled = true;
  Scenario without = base;
  without.name = "without_nn";
  without.controller.nn_enabled = false;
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
