#pragma once
/// \file What the files of the Python module share. The errors raised to Python, output
/// directories, the progress and Ctrl-C of the long calls, a scenario from its Python forms and
/// back, and results as numpy arrays and dicts (common.cpp); then one function per command that
/// PYBIND11_MODULE (ehsctl_module.cpp) binds, each defined in a file of its own: ehsctl.run() in
/// run_command.cpp, ehsctl.sweep() in sweep_command.cpp, and so on.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>  // in every file: pybind11 needs the same casters in all of a module's files

#include "ehs/core/analysis/metrics.hpp"
#include "ehs/core/sim/timeseries_columns.hpp"
#include "ehs/io/output_dir.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/scenario_schema.hpp"
#include "ehs/io/table.hpp"
#include "scenario_handle.hpp"

namespace ehs::bindings {

namespace py = pybind11;
using namespace pybind11::literals;

// ------------------------------------------------------------------------------ errors

/// ehsctl.ScenarioError, a ValueError. Created once and kept for the life of the process (a
/// static py::object would be released after the interpreter is gone).
extern PyObject* g_scenario_error;

void raise_scenario_error(const io::ScenarioError& e);

[[noreturn]] void raise(PyObject* type, const std::string& message);
/// Issues a Python warning of `category` (PyExc_UserWarning, PyExc_RuntimeWarning) with the
/// message: what the command line prints on stderr as a note or a warning. Throws
/// py::error_already_set when a warnings filter turns it into an error.
void warn(PyObject* category, const std::string& message);

/// pandas, imported when asked for: it is optional (Debian: python3-pandas).
py::module_ import_pandas(const char* what);

/// A path argument (str or os.PathLike) as text.
std::string path_text(py::handle path);

/// Writes a command's files into `out_dir` as one set (io::OutputDir: staged, then moved in):
/// write(stage) fills the stage. OSError when the directory or a file cannot be written.
template <class Write>
void write_staged(const std::string& out_dir, Write&& write) {
  try {
    io::OutputDir out{std::filesystem::path(out_dir)};
    write(out.stage());
    out.commit();
  } catch (const std::runtime_error& e) {
    raise(PyExc_OSError, e.what());
  }
}

/// As the program's commands do before any work (check_output_dir): the directory can be made
/// and written (nothing is created), and gnuplot is there when figures are asked for; otherwise
/// OSError or RuntimeError, and nothing has run.
void check_output_dir(const std::string& out_dir, bool figures);

/// progress= of the long calls: None, a callable progress(done, total), or True for a tqdm bar
/// (Debian: python3-tqdm). Shown from the main thread, with the GIL, while the work runs.
class Progress {
 public:
  Progress(py::object how, std::size_t total, const char* unit) : total_(total) {
    if (how.is_none() || (py::isinstance<py::bool_>(how) && !how.cast<bool>())) return;
    if (py::isinstance<py::bool_>(how)) {
      try {
        bar_ = py::module_::import("tqdm").attr("tqdm")("total"_a = total, "unit"_a = unit);
      } catch (py::error_already_set& e) {
        if (!e.matches(PyExc_ImportError)) throw;
        PyErr_Clear();
        raise(PyExc_ImportError, "progress=True draws a tqdm bar, and this python3 cannot import tqdm (Debian: "
                                 "python3-tqdm); give a callable progress(done, total) instead");
      }
    } else if (PyCallable_Check(how.ptr())) {
      callback_ = std::move(how);
    } else {
      raise(PyExc_TypeError, "progress must be None, True (a tqdm bar) or a callable progress(done, total), got " +
                                 py::repr(how).cast<std::string>());
    }
  }
  /// With the GIL: report `done` if it moved.
  void show(std::size_t done) {
    if (done == shown_ && called_) return;
    if (bar_) bar_.attr("update")(done - shown_);
    if (callback_) callback_(done, total_);
    shown_ = done;
    called_ = true;
  }
  void close() {
    if (bar_) bar_.attr("close")();
  }

 private:
  std::size_t total_;
  std::size_t shown_ = 0;
  bool called_ = false;
  py::object bar_;
  py::object callback_;
};

/// Runs `work` on a thread of its own while this (the main) thread, without the GIL, looks
/// for Ctrl-C every 20 ms: Python runs signal handlers on the main thread only, so a batch
/// whose runs are on worker threads would otherwise not see KeyboardInterrupt until it
/// finished. On Ctrl-C `cancel` is set; `work` must stop soon after, and the
/// KeyboardInterrupt is raised once it has. Exceptions of `work` are rethrown here.
void run_interruptibly(const std::function<void(const std::atomic<bool>& cancel)>& work,
                       const std::function<void()>& tick = {});

// ------------------------------------------------------------------------------ scenarios

const io::FieldSpec& field_by_full_key(const std::string& key);

py::dict scenario_dict(const Scenario& s);

bool same_scenario(const Scenario& a, const Scenario& b);

std::string controller_name(const Scenario& s);

std::string scenario_repr(const ScenarioHandle& h);

/// A Scenario, a path (str or os.PathLike), a dict of keys, or None (the paper's), with
/// `overrides` applied.
ScenarioHandle to_scenario(py::handle obj, py::handle overrides);

// ------------------------------------------------------------------------------ results

/// A numpy array owning `v`'s buffer: moved, not copied.
py::array_t<double> to_numpy(std::vector<double>&& v);

/// summary.json's "metrics" (ehs/io/summary.cpp), parsed: the same keys by construction.
py::dict metrics_dict(const Metrics& m);

/// A result table's cells (io/table.hpp) as {column: numpy float64 array} (empty: NaN), or a
/// list of str for a column of texts; a column of texts that all read as numbers (a key's
/// values on a sweep's axis: "2", "1e-8") becomes numbers, as in pandas.read_csv.
py::dict table_dict(const std::vector<std::string>& names, const std::vector<io::TableRow>& rows);

struct RunResult {
  ScenarioHandle scenario;
  std::string controller;
  py::dict columns;  // name → numpy array, in timeseries.csv's order (kTimeseriesColumns)
  py::dict metrics;
  std::string status;
  double t_end_s = 0.0;
  std::size_t steps = 0;
  double wall_time_s = 0.0;
};

struct ReproductionResult {
  std::string out_dir;
  py::dict cases;  // name → {controller, status, t_end_s, steps, wall_time_s, metrics}
  std::string status;
  std::string table_markdown;
  py::list figures;  // paths of the figure files written
  std::string figure_error;
};

// ------------------------------------------------------------------------------ the commands

// Bound by PYBIND11_MODULE, whose docstrings say what each does. run() is in run_command.cpp,
// compare() and sweep() in sweep_command.cpp, reproduce() in study_command.cpp, controllers() to
// metrics_doc() in catalogue.cpp, and each other in NAME_command.cpp.

RunResult run(py::handle scenario_obj, py::handle overrides, py::handle controller, py::handle reference,
              py::handle load, py::handle out_dir);

/// `ehsctl compare`: the scenario with each controller, as full Results.
py::dict compare(py::handle scenario_obj, py::handle overrides, py::handle controllers);

/// `ehsctl sweep`: a grid over keys, one row of sweep.csv per case, as {column: array}.
py::dict sweep(py::handle scenario_obj, py::handle overrides, py::dict vary, const std::string& cases_text,
               unsigned threads, py::object progress);

/// `ehsctl benchmark`: every law tuned alike on every task, scored on held-out plants
/// (docs/benchmark.md); returns summary.json's document.
py::dict benchmark(py::handle tasks_obj, py::handle overrides, py::handle laws, std::size_t max_evals,
                   std::size_t robust, std::size_t held_out, unsigned threads, std::uint64_t seed,
                   const std::string& out_dir, bool resume, bool figures, py::object progress);
/// `ehsctl tune`: the controller's gains by NLopt (docs/tuning.md), returned as the tuned
/// Scenario and the numbers of tune's summary.json; out_dir writes tune's files.
py::dict tune(py::handle scenario_obj, py::handle overrides, py::handle gains, const std::string& objective,
              std::vector<std::string> constraints, const std::string& loop_at, std::size_t robust, const std::string& algorithm,
              std::size_t max_evals, std::size_t starts, unsigned threads, std::uint64_t seed, py::handle out_dir,
              py::object progress);

/// `ehsctl linearize`: the plant's and the closed loop's models at a point, their poles and Bode.
py::dict linearize(py::handle scenario_obj, py::handle overrides, const std::string& at_text, double f_min_hz,
                   double f_max_hz, std::size_t per_decade, py::handle out_dir, bool figures);

py::dict bounds(py::handle scenario_obj, py::handle overrides, double w_bar, double eps_bar, double k_n,
                py::handle kappa_z, bool printed_w_tilde, bool run);

py::dict identify(py::handle log_obj, py::handle scenario_obj, py::handle overrides, const std::string& estimate,
                  const std::string& columns_text, const std::string& input_hold, const std::string& derivatives,
                  double segment_s, double max_substep_s, int max_iterations, int threads, py::handle out_dir,
                  bool figures, py::object progress, py::handle validate);

py::dict fmu(py::handle scenario_obj, py::handle overrides, py::handle out_dir, const std::string& model,
             py::handle binaries_obj);

/// `ehsctl frf`: both responses estimated from a chirp or multisine run.
py::dict frf(py::handle scenario_obj, py::handle overrides, std::size_t segments, const std::string& window,
             double at_frequency_hz, double skip_s, double min_coherence, py::handle out_dir, bool figures);

ReproductionResult reproduce(const std::string& out_dir, py::handle scenario_obj, py::handle overrides, bool figures,
                             unsigned threads);

py::dict montecarlo(py::handle scenario_obj, py::handle overrides, std::size_t runs, unsigned threads,
                    std::uint64_t seed, const std::string& out_dir, bool figures, py::object progress);

/// One line per controller, from the registry (ehs/core/control/registry.hpp).
py::dict controllers();

py::list scenario_keys();

/// A column's docstring, from kTimeseriesColumns: what it is and its unit.
std::string column_doc(const TimeseriesColumn& c);

/// Result.metrics' docstring, from kRunMetrics: every whole-run metric, then the structured ones.
std::string metrics_doc();

}  // namespace ehs::bindings
