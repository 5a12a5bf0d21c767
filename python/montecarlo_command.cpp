// ehsctl.montecarlo(): runs with true plants drawn from the scenario's [uncertainty] section,
// as `ehsctl montecarlo` writes them, returned as summary.json's document and runs.csv's
// columns.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "ehs/io/checkpoint.hpp"
#include "ehs/io/montecarlo.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/table.hpp"
#include "python_values.hpp"

namespace ehs::bindings {

py::dict montecarlo(py::handle scenario_obj, py::handle overrides, std::size_t runs, unsigned threads,
                    std::uint64_t seed, const std::string& out_dir, bool figures, py::object progress) {
  if (out_dir.empty()) raise(PyExc_ValueError, "out_dir must name a directory, got an empty string");
  const Scenario s = to_scenario(scenario_obj, overrides).scenario();
  try {
    io::check_montecarlo_scenario(s);
  } catch (const SpelledError& e) {
    // A scenario problem like any other: ScenarioError, naming the section.
    raise_scenario_error(io::ScenarioError({{"overrides", "uncertainty", e.what()}}));
    throw py::error_already_set();
  }
  check_output_dir(out_dir, figures);
  io::MonteCarloOptions o;
  o.runs = runs;
  o.threads = threads;
  o.seed = seed;
  o.out_dir = out_dir;
  o.figures = figures;
  Progress shown(progress, runs, "run");
  io::MonteCarloResult r;
  std::vector<io::TableRow> rows;
  o.row = [&rows](const io::TableRow& row) { rows.push_back(row); };
  // Ctrl-C stops the batch within a run or so, leaving its checkpoint as a killed batch does
  // (the CLI's --resume continues it); progress(done, total) is called on the main thread.
  std::atomic<std::size_t> done_runs{0};
  try {
    run_interruptibly([&](const std::atomic<bool>& cancel) {
      o.progress = [&](std::size_t done, std::size_t) { done_runs = done; };
      o.cancel = &cancel;
      r = io::run_montecarlo(s, o);
    }, [&] { shown.show(done_runs.load()); });
    shown.close();
  } catch (const io::DirectoryLocked& e) {
    raise(PyExc_BlockingIOError, e.what());  // another batch is writing out_dir
  } catch (const io::OutputDirUnusable& e) {
    raise(PyExc_OSError, e.what());  // as every other command's out_dir that cannot be written
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());
  } catch (const std::runtime_error& e) {
    raise(PyExc_OSError, e.what());
  }

  if (r.replaced_runs > 0) {
    // The command line's note: the finished runs of an unfinished batch are gone, never silently.
    const std::string note = "ehsctl.montecarlo: " + out_dir + " held an unfinished batch (" +
                             std::to_string(r.replaced_runs) + " runs done), replaced by this one; `ehsctl montecarlo "
                             "--resume " + out_dir + "` would have continued it";
    warn(PyExc_UserWarning, note);
  }
  // summary.json's document, name for name, with what the file does not hold: the rows as
  // {column: array} (runs.csv's, as data), the files and the replaced runs.
  py::dict out = to_python(r.summary);
  out["replaced_runs"] = r.replaced_runs;
  out["runs_csv"] = (std::filesystem::path(out_dir) / "runs.csv").string();
  out["table"] = table_dict(io::montecarlo_columns(), rows);
  py::list figs;
  for (const auto& f : r.figures) figs.append((std::filesystem::path(out_dir) / f).string());
  out["figures"] = figs;
  out["figure_error"] = r.figure_error;
  if (!r.figure_error.empty()) {
    raise(PyExc_RuntimeError, "ehsctl.montecarlo: nothing is written (out_dir keeps what it had): the histograms "
                              "failed: " + r.figure_error);
  }
  return out;
}

}  // namespace ehs::bindings
