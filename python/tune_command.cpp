// ehsctl.tune(): the gains of the scenario's controller by NLopt, as `ehsctl tune` searches
// them, returned as the tuned Scenario and the numbers of tune's summary.json.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "ehs/io/montecarlo.hpp"
#include "ehs/tune/gain_space.hpp"
#include "ehs/tune/tune_report.hpp"
#include "ehs/tune/tuner.hpp"
#include "scenario_handle.hpp"

namespace ehs::bindings {

py::dict tune(py::handle scenario_obj, py::handle overrides, py::handle gains, const std::string& objective,
              std::vector<std::string> constraints, const std::string& loop_at, std::size_t robust, const std::string& algorithm,
              std::size_t max_evals, std::size_t starts, unsigned threads, std::uint64_t seed, py::handle out_dir,
              py::object progress) {
  const ScenarioHandle h = to_scenario(scenario_obj, overrides);
  const Scenario base = h.scenario();
  tune::TuneOptions to;
  try {
    if (gains.is_none()) {
      to.gains = tune::default_gains(base.controller_type);
    } else {
      for (const auto& [key, range] : gains.cast<py::dict>()) {
        const py::sequence r = range.cast<py::sequence>();
        if (py::len(r) != 2) raise(PyExc_ValueError, "gains: each value is a (lower, upper) pair");
        const std::string k = py::str(key).cast<std::string>();
        to.gains.push_back(tune::make_gain_range(k, r[0].cast<double>(), r[1].cast<double>(), base, "gains['" + k + "']"));
      }
    }
    to.objective = objective;
    to.constraints = std::move(constraints);
    to.loop_at = loop_at;
    to.robust = robust;
    tune::parse_algorithm(algorithm, to);
    to.max_evals = max_evals;
    to.starts = starts;
    to.threads = threads;
    to.seed = seed;
    tune::check_options(base, to);  // an ArgumentError's what() is Python's spelling
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());
  }
  std::string dir;
  if (!out_dir.is_none()) {
    dir = path_text(out_dir);
    check_output_dir(dir, true);  // the report draws its figures (TuneReport::figures)
  }
  tune::TuneReport report;
  report.scenario_source = h.source();
  report.base = base;
  report.threads = threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : threads;
  std::atomic<std::size_t> done{0};
  Progress shown(progress, max_evals, "candidate");
  try {
    run_interruptibly(
        [&](const std::atomic<bool>& cancel) {
          tune::TuneOptions o = to;
          o.progress = [&](std::size_t n, std::size_t, double) {
            done = n;
            if (cancel) throw io::BatchCancelled();
          };
          report.result = tune::tune(base, o);
        },
        [&] { shown.show(done.load()); });
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());
  }
  shown.close();
  report.options = to;
  if (!dir.empty()) {
    try {
      tune::write_tune_report(report, dir);
    } catch (const std::runtime_error& e) {
      raise(PyExc_OSError, e.what());
    }
  }
  const auto& r = report.result;
  py::dict out;
  out["status"] = r.status;
  out["scenario"] = ScenarioHandle::text(tune::tuned_toml(report), "tuned from " + h.source(), {});
  py::dict before;
  py::dict after;
  for (std::size_t i = 0; i < to.gains.size(); ++i) {
    before[py::str(to.gains[i].key)] = r.before.gains[i];
    after[py::str(to.gains[i].key)] = r.best.gains[i];
  }
  out["gains_before"] = before;
  out["gains"] = after;
  out["objective_before"] = r.before.objective;
  out["objective"] = r.best.objective;
  out["feasible"] = r.best.feasible;
  out["evaluations"] = r.history.size() - 1;  // the candidates searched, as summary.json (the start apart)
  out["wall_time_s"] = r.wall_time_s;
  py::list objectives;
  for (const auto& e : r.history) objectives.append(e.ran ? py::cast(e.objective) : py::cast(std::nan("")));
  out["history_objective"] = objectives;
  return out;
}

}  // namespace ehs::bindings
