// The Python module `ehsctl`: scenarios, runs and the paper's study, over ehs::core and
// ehs::io (docs/python.md). It adds no model or control code of its own: a run is
// ehs::run_scenario with a sink that keeps the columns of timeseries.csv, and the study is
// ehs::io::reproduce.
#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <pybind11/complex.h>
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "column_sink.hpp"
#include "ehs/core/analysis/metric_registry.hpp"
#include "ehs/core/sim/theorem_run.hpp"
#include "ehs/core/control/external_controller.hpp"
#include "ehs/core/control/registry.hpp"
#include "ehs/core/reference/table.hpp"
#include "ehs/core/sim/operating_point.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/fit/identify.hpp"
#include "ehs/fit/identify_report.hpp"
#include "ehs/fit/measured_log.hpp"
#include "ehs/fmi/fmu_model.hpp"
#include "ehs/fmi/fmu_package.hpp"
#include "ehs/freq/report.hpp"
#include "ehs/freq/state_space.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/checkpoint.hpp"
#include "ehs/io/compare.hpp"
#include "ehs/io/csv_writer.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/montecarlo.hpp"
#include "ehs/io/output_dir.hpp"
#include "ehs/io/parallel.hpp"
#include "ehs/io/reproduce.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/scenario_schema.hpp"
#include "ehs/io/study.hpp"
#include "ehs/io/summary.hpp"
#include "ehs/io/sweep.hpp"
#include "ehs/tune/gain_space.hpp"
#include "ehs/tune/tune_report.hpp"
#include "ehs/tune/tuner.hpp"
#include "python_values.hpp"
#include "scenario_handle.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace ehs::bindings {

namespace {

// ------------------------------------------------------------------------------ errors

// ehsctl.ScenarioError, a ValueError. Created once and kept for the life of the process (a
// static py::object would be released after the interpreter is gone).
PyObject* g_scenario_error = nullptr;

// The message `ehsctl run` prints, without its "ehsctl run: " prefix.
std::string scenario_error_message(const io::ScenarioError& e) {
  const auto& d = e.diagnostics();
  if (d.size() == 1) return "invalid scenario: " + d.front().message();
  std::string out = "invalid scenario (" + std::to_string(d.size()) + " problems):";
  for (const auto& item : d) out += "\n  " + item.message();
  return out;
}

void raise_scenario_error(const io::ScenarioError& e) {
  py::list diagnostics;
  for (const auto& d : e.diagnostics()) {
    py::dict item;
    item["location"] = d.location;
    item["key"] = d.key;
    item["text"] = d.text;
    diagnostics.append(item);
  }
  py::object err = py::reinterpret_borrow<py::object>(g_scenario_error)(scenario_error_message(e));
  err.attr("diagnostics") = diagnostics;
  PyErr_SetObject(g_scenario_error, err.ptr());
}

[[noreturn]] void raise(PyObject* type, const std::string& message) {
  PyErr_SetString(type, message.c_str());
  throw py::error_already_set();
}

// pandas, imported when asked for: it is optional (Debian: python3-pandas).
py::module_ import_pandas(const char* what) {
  try {
    return py::module_::import("pandas");
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
    PyErr_Clear();
    PyErr_SetString(PyExc_ImportError, (std::string(what) + " needs pandas, which this python3 cannot import "
                                        "(Debian: python3-pandas; or pip install pandas in a virtual environment)")
                                           .c_str());
    throw py::error_already_set();
  }
}

// A path argument (str or os.PathLike) as text.
std::string path_text(py::handle path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

// Writes a command's files into `out_dir` as one set (io::OutputDir: staged, then moved in):
// write(stage) fills the stage. OSError when the directory or a file cannot be written.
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

// As the program's commands do before any work (check_output_dir): the directory can be made
// and written (nothing is created), and gnuplot is there when figures are asked for; otherwise
// OSError or RuntimeError, and nothing has run.
void check_output_dir(const std::string& out_dir, bool figures) {
  if (const std::string why = io::why_unwritable_directory(out_dir); !why.empty()) {
    raise(PyExc_OSError, "out_dir " + out_dir + ": " + why);
  }
  if (figures && !io::gnuplot_available()) {
    raise(PyExc_RuntimeError, "the figures need gnuplot, which is not on PATH (Debian: gnuplot-nox; "
                              "scripts/install-deps.sh installs it): install it or pass figures=False");
  }
}

// Runs `work` on a thread of its own while this (the main) thread, without the GIL, looks
// for Ctrl-C every 20 ms: Python runs signal handlers on the main thread only, so a batch
// whose runs are on worker threads would otherwise not see KeyboardInterrupt until it
// finished. On Ctrl-C `cancel` is set; `work` must stop soon after, and the
// KeyboardInterrupt is raised once it has. Exceptions of `work` are rethrown here.
// progress= of the long calls: None, a callable progress(done, total), or True for a tqdm bar
// (Debian: python3-tqdm). Shown from the main thread, with the GIL, while the work runs.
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

void run_interruptibly(const std::function<void(const std::atomic<bool>& cancel)>& work,
                       const std::function<void()>& tick = {}) {
  std::atomic<bool> cancel{false};
  std::atomic<bool> done{false};
  std::exception_ptr error;
  bool interrupted = false;
  {
    const py::gil_scoped_release no_gil;
    std::thread worker([&] {
      try {
        work(cancel);
      } catch (...) {
        error = std::current_exception();
      }
      done = true;
    });
    int ticks = 0;
    while (!done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (interrupted) continue;
      const py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;  // the KeyboardInterrupt stays set on this thread
        cancel = true;
        continue;
      }
      if (tick && ++ticks % 5 == 0) tick();  // every 0.1 s
    }
    worker.join();
  }
  if (!interrupted && !error && tick) tick();
  if (interrupted) throw py::error_already_set();
  if (error) std::rethrow_exception(error);
}

// ------------------------------------------------------------------------------ scenarios

const io::FieldSpec& field_by_full_key(const std::string& key) {
  const auto dot = key.find('.');
  const io::FieldSpec* f = dot == std::string::npos ? io::find_field("", key)
                                                    : io::find_field(key.substr(0, dot), key.substr(dot + 1));
  if (f == nullptr) {
    std::vector<std::string> names;
    for (const auto& spec : io::scenario_fields()) names.push_back(spec.full_key());
    const std::vector<std::string_view> views(names.begin(), names.end());
    const std::string guess = io::closest_match(key, views);
    throw py::key_error(key + ": no such scenario key" +
                        (guess.empty() ? std::string("; see ehsctl.scenario_keys()") : " (did you mean " + guess + "?)"));
  }
  return *f;
}

py::dict scenario_dict(const Scenario& s) {
  py::dict out;
  for (const auto& f : io::scenario_fields()) {
    py::object value = to_python(f.get(s));
    if (f.section.empty()) {
      out[py::str(std::string(f.key))] = value;
      continue;
    }
    const py::str section(std::string(f.section));
    if (!out.contains(section)) out[section] = py::dict();
    out[section].cast<py::dict>()[py::str(std::string(f.key))] = value;
  }
  return out;
}

bool same_scenario(const Scenario& a, const Scenario& b) {
  for (const auto& f : io::scenario_fields()) {
    if (f.get(a) != f.get(b)) return false;
  }
  return true;
}

std::string controller_name(const Scenario& s) {
  return std::get<std::string>(io::find_field("controller", "type")->get(s));
}

std::string scenario_repr(const ScenarioHandle& h) {
  const Scenario& s = h.scenario();
  std::string out = "<ehsctl.Scenario '" + s.name + "': " + controller_name(s) + ", " +
                    std::string(to_string(s.sim.mode)) + " mode, " + io::toml_text(io::FieldValue(s.sim.duration_s)) +
                    " s, from " + h.source();
  if (!h.overrides().empty()) out += " with " + std::to_string(h.overrides().size()) + " override(s)";
  return out + ">";
}

// A Scenario, a path (str or os.PathLike), a dict of keys, or None (the paper's), with
// `overrides` applied.
ScenarioHandle to_scenario(py::handle obj, py::handle overrides) {
  const auto ov = overrides_from(overrides, "overrides");
  if (obj.is_none()) return ScenarioHandle::builtin(ov);
  if (py::isinstance<ScenarioHandle>(obj)) {
    const auto& h = obj.cast<const ScenarioHandle&>();
    return ov.empty() ? h : h.with_overrides(ov);
  }
  if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) {
    const py::object path = py::module_::import("os").attr("fspath")(obj);
    if (!py::isinstance<py::str>(path)) raise(PyExc_TypeError, "a scenario path must be a str path");
    return ScenarioHandle::file(path.cast<std::string>(), ov);
  }
  if (py::isinstance<py::dict>(obj)) {
    auto all = overrides_from(obj, "dict");
    all.insert(all.end(), ov.begin(), ov.end());
    return ScenarioHandle::builtin(std::move(all));
  }
  raise(PyExc_TypeError, "a scenario is an ehsctl.Scenario, a path to a TOML file, a dict of keys or None "
                         "(the paper's), got " + py::repr(obj).cast<std::string>());
}

// ------------------------------------------------------------------------------ runs

// A numpy array owning `v`'s buffer: moved, not copied.
py::array_t<double> to_numpy(std::vector<double>&& v) {
  auto owned = std::make_unique<std::vector<double>>(std::move(v));
  const py::capsule base(owned.get(), [](void* p) { delete static_cast<std::vector<double>*>(p); });
  std::vector<double>* data = owned.release();  // the capsule owns it now
  return py::array_t<double>({static_cast<py::ssize_t>(data->size())}, {static_cast<py::ssize_t>(sizeof(double))},
                             data->data(), base);
}

// summary.json's "metrics" (ehs/io/summary.cpp), parsed: the same keys by construction.
py::dict metrics_dict(const Metrics& m) {
  return py::module_::import("json").attr("loads")(io::metrics_json(m)).cast<py::dict>();
}

// Forwards to a ColumnSink, and every kCheckRows rows takes the GIL for a moment to let
// Ctrl-C (KeyboardInterrupt) stop the run.
class InterruptibleSink {
 public:
  static constexpr std::size_t kCheckRows = 2048;
  InterruptibleSink(std::size_t expected_rows, io::RigColumns rig) : columns_(expected_rows, rig) {}
  void operator()(const Sample& s) {
    columns_(s);
    if (++rows_ % kCheckRows == 0) {
      const py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }
  ColumnSink& columns() noexcept { return columns_; }

 private:
  ColumnSink columns_;
  std::size_t rows_ = 0;
};

std::size_t expected_rows(const SimConfig& sim) {
  const double rows = std::floor(sim.duration_s / sim.output_interval_s) + 1.0;
  constexpr double kMaxReserve = 1 << 24;  // beyond this, let the vectors grow
  return static_cast<std::size_t>(std::min(rows, kMaxReserve));
}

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

// A controller written in Python: u = f(t, y, y_dot, p_L, ref) at every sample, with ref =
// (y_d, dy_d, ddy_d, dddy_d). Called with the GIL held (the run keeps it), so a
// KeyboardInterrupt or any exception of f stops the run and is raised from run().
class PythonController final : public ExternalController {
 public:
  explicit PythonController(py::object f)
      : f_(std::move(f)), real_(py::module_::import("numbers").attr("Real")) {}
  double control(double t_s, const Measurement& m, const ReferenceSample& ref) override {
    const py::object u = f_(t_s, m.y_m, m.v_m_s, m.p_L_pa, py::make_tuple(ref.y_m, ref.dy_m_s, ref.ddy_m_s2, ref.dddy_m_s3));
    if (PyFloat_CheckExact(u.ptr())) return PyFloat_AS_DOUBLE(u.ptr());
    return spool_command(u);
  }

 private:
  // u as a double: a real number (int, float, a NumPy real scalar or 0-d array), nothing else.
  // float() alone would take " 1e-3 " and b"0.001" (text), complex arrays (with a warning) and
  // True; an int beyond a double's range is an overflow, said as such.
  double spool_command(const py::object& u) const {
    const auto refuse = [&](const std::string& why) {
      raise(PyExc_TypeError, "controller(t, y, y_dot, p_L, ref) must return a real number, the spool command u [m]; "
                             "got " + py::repr(u).cast<std::string>().substr(0, 80) + why);
    };
    py::object value = u;
    if (py::isinstance<py::array>(u)) {
      const auto a = py::reinterpret_borrow<py::array>(u);
      const char kind = a.dtype().kind();
      if (a.ndim() != 0 || (kind != 'f' && kind != 'i' && kind != 'u')) refuse(" (an array; return one real number)");
      value = u.attr("item")();
    }
    if (py::isinstance<py::bool_>(value) || PyObject_IsInstance(value.ptr(), real_.ptr()) != 1) {
      PyErr_Clear();
      refuse("");
    }
    const double d = PyFloat_AsDouble(value.ptr());
    if (d == -1.0 && PyErr_Occurred() != nullptr) {
      PyErr_Clear();
      refuse(" (beyond the range of a double)");
    }
    return d;
  }

  py::object f_;
  py::object real_;  // numbers.Real
};

// A pair (t, values) of 1-D arrays (numpy, lists) of the same length, for `what`: "reference"
// (t, y_d) or "load" (t, F_L).
TableParams table_arrays(py::handle pair_obj, const char* what, const char* value, const char* unit) {
  const std::string usage = std::string(what) + " must be a pair (t, " + value + ") of arrays, t [s] and " + value + " [" +
                            unit + "]";
  if (!py::isinstance<py::tuple>(pair_obj) && !py::isinstance<py::list>(pair_obj)) raise(PyExc_TypeError, usage);
  const py::sequence pair = py::reinterpret_borrow<py::sequence>(pair_obj);
  if (py::len(pair) != 2) raise(PyExc_TypeError, usage);
  const py::module_ np = py::module_::import("numpy");
  const auto as_vector = [&](py::handle a, const char* name) {
    const py::array_t<double, py::array::c_style | py::array::forcecast> arr =
        np.attr("asarray")(a, "dtype"_a = "float64");
    if (arr.ndim() != 1) raise(PyExc_ValueError, std::string(what) + ": " + name + " must be one-dimensional");
    return std::vector<double>(arr.data(), arr.data() + arr.size());
  };
  TableParams table;
  table.t_s = as_vector(pair[0], "t");
  table.y_m = as_vector(pair[1], value);
  return table;
}

// Raises ScenarioError with the scenario's problems, each located at `where`.
void raise_if_invalid(const Scenario& s, const char* where) {
  check::Problems problems;
  s.validate(problems);
  if (problems.items().empty()) return;
  std::vector<io::Diagnostic> d;
  for (const auto& p : problems.items()) d.push_back({where, p.field, p.message()});
  raise_scenario_error(io::ScenarioError(std::move(d)));
  throw py::error_already_set();
}

// reference=(t, y_d): the samples of a "csv" reference, with the scenario's
// reference.interpolation between them; checked as the CSV file's samples are (increasing
// times, finite values, covering the horizon).
Scenario with_reference_arrays(Scenario s, py::handle reference) {
  TableParams samples = table_arrays(reference, "reference", "y_d", "m");
  auto& table = s.reference.params_of<TableTrajectory>();
  samples.interpolation = table.interpolation;
  table = std::move(samples);
  s.reference.type = ReferenceType::of<TableTrajectory>();
  raise_if_invalid(s, "reference=(t, y_d)");
  return s;
}

// load=(t, F_L): the samples ΔF(t) of a "csv" load, added to plant.load_force_n, with the
// scenario's load.interpolation between them; checked as reference=(t, y_d) is.
Scenario with_load_arrays(Scenario s, py::handle load) {
  TableParams samples = table_arrays(load, "load", "F_L", "N");
  check::Problems problems;
  validate_samples(problems, kLoadTableRole, "", samples.t_s, samples.y_m, {});
  if (!problems.items().empty()) {  // their order and finiteness, before the interpolant is built
    std::vector<io::Diagnostic> d;
    for (const auto& p : problems.items()) d.push_back({"load=(t, F_L)", p.field, p.message()});
    raise_scenario_error(io::ScenarioError(std::move(d)));
    throw py::error_already_set();
  }
  s.load.file.clear();
  s.load.set_table(std::move(samples.t_s), std::move(samples.y_m));
  raise_if_invalid(s, "load=(t, F_L)");  // the horizon
  return s;
}

// The columns in memory and, with run(out_dir=...), timeseries.csv as `ehsctl run` writes it.
struct RunSink {
  InterruptibleSink& columns;
  io::TimeseriesCsvWriter* csv;
  void operator()(const Sample& smp) {
    columns(smp);
    if (csv != nullptr) (*csv)(smp);
  }
};

RunResult run(py::handle scenario_obj, py::handle overrides, py::handle controller, py::handle reference,
              py::handle load, py::handle out_dir) {
  ScenarioHandle h = to_scenario(scenario_obj, overrides);
  Scenario s = reference.is_none() ? h.scenario() : with_reference_arrays(h.scenario(), reference);
  if (!load.is_none()) s = with_load_arrays(std::move(s), load);
  InterruptibleSink columns(expected_rows(s.sim), io::RigColumns::of(s.plant, s.controller_type));
  // out_dir: the files of `ehsctl run --out`, staged and moved in together once complete.
  std::optional<io::OutputDir> out;
  std::unique_ptr<io::TimeseriesCsvWriter> writer;
  if (!out_dir.is_none()) {
    const std::string dir = path_text(out_dir);
    if (dir.empty()) raise(PyExc_ValueError, "out_dir must name a directory, got an empty string");
    try {
      out.emplace(std::filesystem::path(dir));
    } catch (const std::runtime_error& e) {
      raise(PyExc_OSError, e.what());
    }
    writer = std::make_unique<io::TimeseriesCsvWriter>(out->stage() / "timeseries.csv", io::RigColumns::of(s.plant, s.controller_type));
  }
  RunSink sink{columns, writer.get()};
  RunOutcome outcome;
  double wall = 0.0;
  std::string controller_label = controller_name(s);
  if (!controller.is_none()) {
    if (!PyCallable_Check(controller.ptr())) {
      raise(PyExc_TypeError, "controller must be a callable u = f(t, y, y_dot, p_L, ref), got " +
                                 py::repr(controller).cast<std::string>());
    }
    if (s.sim.mode != SimMode::sampled) {
      raise_scenario_error(io::ScenarioError(
          {{h.source(), "simulation.mode",
            "\"continuous\": a controller written in Python runs in sampled mode, called every "
            "simulation.sample_time_s; give overrides={'simulation.mode': 'sampled'}"}}));
      throw py::error_already_set();
    }
    PythonController pc{py::reinterpret_borrow<py::object>(controller)};
    ScenarioRunner runner(s);
    const auto t0 = std::chrono::steady_clock::now();
    outcome.sim = runner.run_with(pc, sink);  // with the GIL: it calls Python at every sample
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    outcome.metrics = runner.metrics();
    const py::object name = py::hasattr(controller, "__name__") ? controller.attr("__name__")
                                                                : controller.get_type().attr("__name__");
    controller_label = "python:" + py::str(name).cast<std::string>();
  } else {
    const py::gil_scoped_release no_gil;
    const auto t0 = std::chrono::steady_clock::now();
    outcome = run_scenario(s, sink);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  if (out) {
    std::vector<io::CaseRun> runs(1);
    io::CaseSummary& c = runs.front().summary;
    c.name = s.name;
    c.controller = controller_label;
    c.scenario = s;
    c.outcome = outcome;
    c.timeseries = "timeseries.csv";
    c.wall_time_s = wall;
    runs.front().csv = std::move(writer);
    io::commit_cases(runs, out->stage() / "summary.json");
    out->commit();
  }
  if (const std::string w = io::describe_floor(outcome.sim, s.sim); !w.empty()) {
    // As the program warns: the run finished, but resolved only to its floor dt.
    if (PyErr_WarnEx(PyExc_RuntimeWarning, ("ehsctl.run: " + w).c_str(), 1) != 0) throw py::error_already_set();
  }
  RunResult r{std::move(h), controller_label, {}, metrics_dict(outcome.metrics),
              std::string(io::to_string(outcome.sim.status)), outcome.sim.t_end_s, outcome.sim.steps, wall};
  for (auto& [name, col] : columns.columns().columns()) r.columns[py::str(std::string(name))] = to_numpy(std::move(*col));
  return r;
}

// ------------------------------------------------------------------------------ compare, sweep

// A CSV table (runs.csv) as {column: numpy float64 array} (a column of text, such as
// status: a list of str; an empty cell: NaN): pandas.DataFrame(table) is the file. Cells hold
// no commas here (the keys' values that would are quoted: read as text, quotes kept).
py::dict read_csv_table(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) raise(PyExc_OSError, "an empty table");
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    for (std::string n; std::getline(ss, n, ',');) names.push_back(n);
  }
  std::vector<std::vector<double>> numbers(names.size());
  std::vector<std::vector<std::string>> texts(names.size());
  std::vector<bool> numeric(names.size(), true);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (!std::getline(ss, cell, ',')) cell.clear();
      texts[i].push_back(cell);
      double v = std::nan("");
      if (!cell.empty()) {
        const char* end = cell.data() + cell.size();
        const auto [p, ec] = std::from_chars(cell.data(), end, v);
        if (ec != std::errc() || p != end) numeric[i] = false;
      }
      numbers[i].push_back(v);
    }
  }
  py::dict table;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (numeric[i]) {
      table[py::str(names[i])] = to_numpy(std::move(numbers[i]));
    } else {
      table[py::str(names[i])] = py::cast(texts[i]);
    }
  }
  return table;
}

// A result table's cells (io/table.hpp) as {column: numpy float64 array} (empty: NaN), or a
// list of str for a column of texts; a column of texts that all read as numbers (a key's
// values on a sweep's axis: "2", "1e-8") becomes numbers, as in pandas.read_csv.
py::dict table_dict(const std::vector<std::string>& names, const std::vector<io::TableRow>& rows) {
  py::dict table;
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::vector<double> numbers;
    std::vector<std::string> texts;
    bool numeric = true;
    for (const io::TableRow& row : rows) {
      const io::TableCell& c = row[i];
      double v = std::nan("");
      std::string text;
      if (const auto* d = std::get_if<double>(&c)) {
        v = *d;
      } else if (const auto* n = std::get_if<std::uint64_t>(&c)) {
        v = static_cast<double>(*n);
      } else if (const auto* s = std::get_if<std::string>(&c)) {
        text = *s;
        const char* end = s->data() + s->size();
        const auto [p, ec] = std::from_chars(s->data(), end, v);
        if (s->empty()) {
          v = std::nan("");
        } else if (ec != std::errc() || p != end) {
          numeric = false;
        }
      }
      numbers.push_back(v);
      texts.push_back(std::move(text));
    }
    if (numeric) {
      table[py::str(names[i])] = to_numpy(std::move(numbers));
    } else {
      table[py::str(names[i])] = py::cast(texts);
    }
  }
  return table;
}

// `ehsctl compare`: the scenario with each controller, as full Results.
py::dict compare(py::handle scenario_obj, py::handle overrides, py::handle controllers) {
  const ScenarioHandle base = to_scenario(scenario_obj, overrides);
  std::vector<std::string> names;
  if (controllers.is_none()) {
    for (const auto& info : kControllerInfos) names.emplace_back(info.name);
  } else {
    std::string list;
    for (const auto item : controllers) list += (list.empty() ? "" : ",") + py::str(item).cast<std::string>();
    try {
      for (const auto t : io::parse_controller_list(list)) names.emplace_back(to_string(t));
    } catch (const std::invalid_argument& e) {
      raise(PyExc_ValueError, std::string("controllers: ") + e.what());
    }
  }
  py::dict out;
  for (const auto& name : names) {
    const ScenarioHandle h = base.with_overrides({io::Override("controller.type=\"" + name + "\"",
                                                               "controllers['" + name + "']")});
    out[py::str(name)] = run(py::cast(h), py::none(), py::none(), py::none(), py::none(), py::none());
  }
  return out;
}

// `ehsctl sweep`: a grid over keys, one row of sweep.csv per case, as {column: array}.
py::dict sweep(py::handle scenario_obj, py::handle overrides, py::dict vary, const std::string& cases_text,
               unsigned threads, py::object progress) {
  if (vary.empty()) raise(PyExc_ValueError, "vary must name at least one key: {'controller.k_e': [1, 5, 20]}");
  const ScenarioHandle base = to_scenario(scenario_obj, overrides);
  std::vector<io::SweepAxis> axes;
  io::SweepCases cases{};
  try {
    cases = io::parse_sweep_cases(cases_text);
    for (const auto& [key, values] : vary) {
      const std::string k = py::str(key).cast<std::string>();
      std::string text;
      if (py::isinstance<py::str>(values)) {  // "logspace(1e-8,1e-4,9)", "1,2,3"
        text = values.cast<std::string>();
      } else {
        // (Built up in steps: GCC 12 warns falsely of -Wrestrict on "lit" + k + "lit".)
        std::string origin = "vary['";
        origin += k;
        origin += "']";
        for (const auto v : values) {
          if (!text.empty()) text += ",";
          text += toml_value(v, origin);
        }
      }
      axes.push_back(io::parse_sweep_axis(k + "=" + text));
    }
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());
  }
  io::SweepPlan plan;
  try {
    plan = io::plan_sweep(
        axes, cases, [&](const std::vector<io::Override>& set) { return base.with_overrides(set).scenario(); }, "vary");
  } catch (const io::ScenarioError&) {
    throw;  // ScenarioError, naming the value
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());
  }
  const auto& specs = plan.scenarios;
  std::vector<io::TableRow> rows(specs.size());
  std::atomic<std::size_t> done{0};
  Progress shown(progress, specs.size(), "case");
  run_interruptibly(
      [&](const std::atomic<bool>& cancel) {
        io::parallel_for(specs.size(), threads, [&](std::size_t i) {
          if (cancel) throw io::BatchCancelled();
          NullSink sink;
          rows[i] = plan.cells(i, run_scenario(specs[i], sink));
          ++done;
        });
      },
      [&] { shown.show(done.load()); });
  shown.close();
  return table_dict(plan.columns.names(), rows);
}

// ------------------------------------------------------------------------------ tune

// `ehsctl tune`: the controller's gains by NLopt (docs/tuning.md), returned as the tuned
// Scenario and the numbers of tune's summary.json; out_dir writes tune's files.
py::dict tune(py::handle scenario_obj, py::handle overrides, py::handle gains, const std::string& objective,
              std::vector<std::string> constraints, std::size_t robust, const std::string& algorithm,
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
    to.robust = robust;
    const auto plus = algorithm.find('+');
    to.global = tune::parse_global_algorithm(algorithm.substr(0, plus));
    if (plus != std::string::npos) to.local = tune::parse_local_algorithm(algorithm.substr(plus + 1));
    to.max_evals = max_evals;
    to.starts = starts;
    to.threads = threads;
    to.seed = seed;
    tune::check_options(to);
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

// ------------------------------------------------------------------------------ linearize

// A row-major vector as an rows × cols numpy array (a copy).
py::array_t<double> matrix(const std::vector<double>& v, std::size_t rows, std::size_t cols) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

py::dict model_dict(const LinearModel& m) {
  const auto names = [](const std::vector<SignalInfo>& v) {
    py::list n;
    for (const auto& x : v) n.append(x.name);
    return n;
  };
  py::list units;
  for (const auto& x : m.states) units.append(x.unit);
  py::dict d;
  d["A"] = matrix(m.a, m.n(), m.n());
  d["B"] = matrix(m.b, m.n(), m.m());
  d["C"] = matrix(m.c, m.p(), m.n());
  d["D"] = matrix(m.d, m.p(), m.m());
  d["states"] = names(m.states);
  d["state_units"] = units;
  d["inputs"] = names(m.inputs);
  d["outputs"] = names(m.outputs);
  return d;
}

py::dict poles_dict(const std::vector<freq::Pole>& poles) {
  std::vector<std::complex<double>> values;
  std::vector<double> wn, zeta;
  for (const auto& p : poles) {
    values.push_back(p.value);
    wn.push_back(p.natural_frequency_rad_s);
    zeta.push_back(p.damping_ratio);
  }
  py::dict d;
  d["eigenvalues"] = py::array_t<std::complex<double>>(static_cast<py::ssize_t>(values.size()), values.data());
  d["natural_frequency_rad_s"] = to_numpy(std::move(wn));
  d["damping_ratio"] = to_numpy(std::move(zeta));
  return d;
}

// `ehsctl linearize`: the plant's and the closed loop's models at a point, their poles and Bode.
py::dict linearize(py::handle scenario_obj, py::handle overrides, const std::string& at_text, double f_min_hz,
                   double f_max_hz, std::size_t per_decade, py::handle out_dir, bool figures) {
  const Scenario s = to_scenario(scenario_obj, overrides).scenario();
  if (!out_dir.is_none()) check_output_dir(path_text(out_dir), figures);
  freq::LinearizationReport report;
  try {
    const LinearizeAt at = parse_linearize_at(at_text);
    if (at.kind == LinearizeAt::Kind::position && !(at.value >= 0.0 && at.value <= s.plant.stroke_m)) {
      raise(PyExc_ValueError, "at y=" + io::toml_text(io::FieldValue(at.value)) + ": Y must be in [0, plant.stroke_m]");
    }
    const py::gil_scoped_release no_gil;
    report = freq::analyse(linearize_scenario(s, at), at_text, freq::log_grid(f_min_hz, f_max_hz, per_decade));
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());
  }
  if (!out_dir.is_none()) {
    write_staged(path_text(out_dir), [&](const std::filesystem::path& stage) {
      freq::write_linearization_outputs(stage, s, report, figures);
    });
  }
  py::dict out;
  out["plant"] = model_dict(report.lin.plant);
  out["closed_loop"] = model_dict(report.lin.closed_loop);
  out["closed_loop_yd"] = model_dict(report.lin.closed_loop_yd);
  out["plant_poles"] = poles_dict(report.plant_poles);
  out["closed_loop_poles"] = poles_dict(report.closed_loop_poles);
  out["f_hz"] = to_numpy(std::vector<double>(report.f_hz));
  out["plant_bode"] = py::array_t<std::complex<double>>(static_cast<py::ssize_t>(report.plant_bode.size()),
                                                        report.plant_bode.data());
  out["closed_loop_bode"] = py::array_t<std::complex<double>>(
      static_cast<py::ssize_t>(report.closed_loop_bode.size()), report.closed_loop_bode.data());
  out["closed_loop_bandwidth_hz"] = report.closed_loop_bandwidth_hz;
  out["notes"] = report.lin.notes;
  py::dict point;
  point["t_s"] = report.lin.point.t_s;
  point["x"] = to_numpy(std::vector<double>(report.lin.point.x));
  point["u_m"] = report.lin.point.u_m;
  point["equilibrium"] = report.lin.point.equilibrium;
  point["held"] = report.lin.point.held;
  out["operating_point"] = point;
  return out;
}

// ------------------------------------------------------------------------------ bounds

py::dict bounds(py::handle scenario_obj, py::handle overrides, double w_bar, double eps_bar, double k_n,
                py::handle kappa_z, bool printed_w_tilde, bool run) {
  const Scenario s = to_scenario(scenario_obj, overrides).scenario();
  TheoremBounds b;
  b.w_bar = w_bar;
  b.eps_bar = eps_bar;
  b.k_n = k_n;
  b.w_tilde_rule = printed_w_tilde ? WeightErrorBound::as_printed : WeightErrorBound::triangle;
  bool kappa_max = false;
  if (py::isinstance<py::str>(kappa_z)) {
    if (kappa_z.cast<std::string>() != "max") {
      raise(PyExc_ValueError, "kappa_z must be a number > 0 or 'max', got " + py::repr(kappa_z).cast<std::string>());
    }
    kappa_max = true;
  } else {
    try {
      b.kappa_z = kappa_z.cast<double>();
    } catch (const py::cast_error&) {
      raise(PyExc_TypeError, "kappa_z must be a number > 0 or 'max', got " + py::repr(kappa_z).cast<std::string>());
    }
  }
  TheoremNumbers n;
  std::optional<TheoremRun> measured;
  try {
    n = theorem1_numbers_for(s, b, kappa_max);
    if (run) {  // Ctrl-C stops it (KeyboardInterrupt)
      run_interruptibly([&](const std::atomic<bool>& cancel) { measured = run_against_theorem1(s, n, b, &cancel); });
    }
  } catch (const std::invalid_argument& e) {
    std::string text(e.what());  // theorem.w_bar ... are this function's arguments
    for (const char* key : {"theorem.w_bar", "theorem.eps_bar", "theorem.k_n", "theorem.kappa_z"}) {
      for (std::size_t pos; (pos = text.find(key)) != std::string::npos;) text.erase(pos, 8);
    }
    raise(PyExc_ValueError, text);
  }
  py::dict out;
  py::dict assumed;
  assumed["w_bar"] = b.w_bar;
  assumed["eps_bar"] = b.eps_bar;
  assumed["k_n"] = b.k_n;
  assumed["kappa_z"] = b.kappa_z;
  assumed["w_tilde_rule"] = printed_w_tilde ? "as_printed" : "triangle";
  out["assumed"] = assumed;
  out["k_z"] = s.config<RobustNnConfig>().k_z;
  out["k_z_required"] = n.k_z_required;
  out["k_z_margin"] = n.k_z_margin;
  out["condition_29_met"] = n.condition_29_met;
  out["kappa_z_max"] = n.kappa_z_max;
  out["projection_on"] = n.projection_on;
  out["w_hat_bar"] = n.w_hat_bar;
  out["w_tilde_bar"] = n.w_tilde_bar;
  out["theorem_applies"] = n.theorem_applies;
  out["mass_over_area_kg_m2"] = n.mass_over_area_kg_m2;
  out["theta_z1"] = n.theta_z1;
  out["b1"] = n.b1;
  out["b2"] = n.b2;
  out["b3"] = n.b3;
  out["eps_n"] = n.eps_n;
  out["kappa_q"] = n.kappa_q;
  out["b4_per_s"] = n.b4_per_s;
  out["b5"] = n.b5;
  out["time_constant_s"] = n.time_constant_s;
  out["v_ultimate"] = n.v_ultimate;
  out["e_ultimate_bound_m"] = n.e_ultimate_bound_m;
  out["e_ultimate_bound_tight_m"] = n.e_ultimate_bound_tight_m;
  if (measured) {
    const TheoremRun& r = *measured;
    const auto& c = s.config<RobustNnConfig>();
    py::dict d;
    d["status"] = std::string(io::to_string(r.sim.status));
    d["t_end_s"] = r.sim.t_end_s;
    d["steps"] = r.steps;
    d["sup_abs_error_m"] = r.sup_abs_error_m;
    d["sup_abs_error_tail_m"] = r.sup_abs_error_tail_m;
    d["v0"] = r.v0;
    d["v_at_end"] = r.v_at_end;
    d["e_bound_at_end_m"] = r.e_bound_at_end_m;
    d["respects_ultimate_bound"] = r.finished() ? py::cast(r.respects_ultimate(n)) : py::none();
    d["respects_bound_at_end"] = r.finished() ? py::cast(r.respects_bound_at_end()) : py::none();
    d["sup_f_r_pa"] = r.sup_f_r_pa;
    d["t_sup_f_r_s"] = r.t_sup_f_r_s;
    d["rho_r"] = c.rho_r;
    d["f_r_over_rho_fraction"] = r.f_r_over_rho_fraction;
    d["sup_f_z"] = r.sup_f_z;
    d["t_sup_f_z_s"] = r.t_sup_f_z_s;
    d["rho_z"] = c.rho_z;
    d["f_z_over_rho_fraction"] = r.f_z_over_rho_fraction;
    d["sup_f_z_as_printed"] = r.sup_f_z_as_printed;
    out["run"] = d;
  } else {
    out["run"] = py::none();
  }
  return out;
}

// ------------------------------------------------------------------------------ identify

// A log given as a mapping of arrays (a dict, a DataFrame) as the CSV text identify reads: the
// signals' columns that are present, under their names, each value in its shortest
// round-trip form, so that parse_log checks the arrays exactly as it checks a file.
std::string log_text(py::handle mapping, const fit::LogColumns& columns) {
  const py::module_ np = py::module_::import("numpy");
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
  for (const std::string& name : {columns.t, columns.u_sat, columns.y, columns.p_L, columns.y_dot}) {
    if (!py::bool_(mapping.attr("__contains__")(name))) continue;
    const py::array_t<double, py::array::c_style | py::array::forcecast> arr =
        np.attr("asarray")(mapping.attr("__getitem__")(name), "dtype"_a = "float64");
    if (arr.ndim() != 1) raise(PyExc_ValueError, "log['" + name + "'] must be one-dimensional");
    if (!values.empty() && static_cast<std::size_t>(arr.size()) != values.front().size()) {
      raise(PyExc_ValueError, "log['" + name + "'] has " + std::to_string(arr.size()) + " values, log['" +
                                  names.front() + "'] " + std::to_string(values.front().size()) +
                                  ": every signal needs one value per row");
    }
    names.push_back(name);
    values.emplace_back(arr.data(), arr.data() + arr.size());
  }
  std::string text;
  for (std::size_t j = 0; j < names.size(); ++j) text.append(j > 0 ? "," : "").append(names[j]);
  text += '\n';
  const std::size_t rows = values.empty() ? 0 : values.front().size();
  char buf[32];
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < names.size(); ++j) {
      if (j > 0) text += ',';
      const double v = values[j][i];
      if (std::isfinite(v)) {
        const auto r = std::to_chars(buf, buf + sizeof buf, v);
        text.append(buf, r.ptr);
      } else {
        text.append(std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf");  // refused by parse_log, with the row
      }
    }
    text += '\n';
  }
  return text;
}

py::dict identify(py::handle log_obj, py::handle scenario_obj, py::handle overrides, const std::string& estimate,
                  const std::string& columns_text, const std::string& input_hold, const std::string& derivatives,
                  double segment_s, double max_substep_s, int max_iterations, int threads, py::handle out_dir,
                  bool figures, py::object progress) {
  const ScenarioHandle h = to_scenario(scenario_obj, overrides);
  const Scenario& prior = h.scenario();
  if (input_hold != "zoh" && input_hold != "linear") {
    raise(PyExc_ValueError, "input_hold must be 'zoh' or 'linear', got '" + input_hold + "'");
  }
  if (derivatives != "automatic" && derivatives != "numeric") {
    raise(PyExc_ValueError, "derivatives must be 'automatic' or 'numeric', got '" + derivatives + "'");
  }
  if (!(segment_s > 0.0) || !std::isfinite(segment_s)) raise(PyExc_ValueError, "segment_s must be > 0");
  if (!(max_substep_s >= 0.0 && max_substep_s <= 1e-2)) {
    raise(PyExc_ValueError, "max_substep_s must be in [0, 0.01] s (0: automatic)");
  }
  if (max_iterations < 1 || threads < 1) raise(PyExc_ValueError, "max_iterations and threads must be at least 1");
  if (!out_dir.is_none()) check_output_dir(path_text(out_dir), figures);
  std::vector<fit::FitParameter> params;
  fit::LogColumns columns;
  fit::MeasuredLog log;
  fit::IdentifyRun run;
  try {
    fit::require_paper_plant(prior);
    params = fit::parse_estimate_keys(estimate, prior);
    if (!columns_text.empty()) columns.apply(columns_text);
    if (py::isinstance<py::str>(log_obj) || py::hasattr(log_obj, "__fspath__")) {
      run.log_file = path_text(log_obj);
      log = fit::read_log(run.log_file, columns, prior.plant.spool);
    } else if (py::hasattr(log_obj, "__getitem__") && py::hasattr(log_obj, "__contains__")) {
      run.log_file = "log (arrays)";
      log = fit::parse_log(log_text(log_obj, columns), run.log_file, columns, prior.plant.spool);
    } else {
      raise(PyExc_TypeError, "log must be the path of a CSV log or a mapping of arrays {t, u_sat, y[, p_L, y_dot]}, "
                             "got " + py::repr(log_obj).cast<std::string>());
    }
    fit::check_log_against_plant(log, prior.plant.stroke_m, prior.plant.supply_pressure_pa);
  } catch (const std::invalid_argument& e) {  // fit::LogError names the file, line and column
    raise(PyExc_ValueError, e.what());
  }
  run.prior_file = h.source() == "built-in" ? std::string() : h.source();
  run.options.hold = input_hold == "linear" ? fit::InputHold::linear : fit::InputHold::zero_order;
  run.options.derivatives = derivatives == "numeric" ? fit::Derivatives::numeric : fit::Derivatives::automatic;
  run.options.segment_s = segment_s;
  run.options.max_substep_s = max_substep_s;
  run.options.max_iterations = max_iterations;
  run.options.threads = threads;
  // Iterations counted across the fit's passes (each pass counts from 0 again), so that the
  // progress never goes back; shown up to max_iterations.
  std::atomic<std::size_t> iterations{0};
  run.options.progress = [&iterations](const fit::IterationReport&) { ++iterations; };
  const auto total = static_cast<std::size_t>(max_iterations);
  Progress shown(std::move(progress), total, "iteration");
  fit::IdentifyResult result;
  const auto start = std::chrono::steady_clock::now();
  try {
    run_interruptibly(
        [&](const std::atomic<bool>& cancel) {
          run.options.cancel = &cancel;
          result = fit::identify(log, prior, params, run.options);
        },
        [&] { shown.show(std::min(iterations.load(), total)); });
  } catch (const std::invalid_argument& e) {
    shown.close();
    raise(PyExc_ValueError, e.what());
  }
  shown.close();
  run.options.cancel = nullptr;
  run.options.progress = nullptr;
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!out_dir.is_none()) {
    write_staged(path_text(out_dir), [&](const std::filesystem::path& stage) {
      fit::write_identify_outputs(stage, log, result, run, figures);
    });
  }
  if (result.status != fit::FitStatus::converged) {
    // As the program exits 3: the result is returned (it holds what the fit reached), and said.
    const std::string text = result.status == fit::FitStatus::unexplained
                                 ? "ehsctl.identify: the model does not explain the log (status 'unexplained'): " +
                                       result.message + "; the estimates are not to be used"
                                 : "ehsctl.identify: the fit did not converge (status 'not_converged'): " + result.message;
    if (PyErr_WarnEx(PyExc_RuntimeWarning, text.c_str(), 1) != 0) throw py::error_already_set();
  }
  // summary.json's document, name for name (identify_report.hpp), with what a file cannot
  // hold: the identified plant's response as arrays and the identified scenario.
  py::dict out = to_python(fit::summary_document(result, run));
  py::dict simulated;
  simulated["t"] = to_numpy(std::vector<double>(log.t_s));
  simulated["y"] = to_numpy(std::vector<double>(result.simulated.y_m));
  simulated["y_dot"] = to_numpy(std::vector<double>(result.simulated.y_dot_m_s));
  simulated["p_L"] = to_numpy(std::vector<double>(result.simulated.p_L_pa));
  out["simulated"] = simulated;
  out["scenario"] = ScenarioHandle::text(fit::identified_toml(result, run), "identified from " + run.log_file, {});
  return out;
}

// ------------------------------------------------------------------------------ fmu

// Where the FMU binaries are: beside the module (a wheel: ehsctl_fmu/) or in the build tree it
// was built in (build/<preset>/lib/ehsctl/fmu, the module being build/<preset>/python/).
std::filesystem::path default_fmu_binaries() {
  namespace fs = std::filesystem;
  const fs::path here = fs::path(py::module_::import("ehsctl").attr("__file__").cast<std::string>()).parent_path();
  for (const fs::path& dir : {here / "ehsctl_fmu", here.parent_path() / "lib" / "ehsctl" / "fmu"}) {
    std::error_code ec;
    if (fs::is_regular_file(dir / "ehs_controller.so", ec)) return dir;
  }
  raise(PyExc_FileNotFoundError, "the FMU binaries (ehs_controller.so, ehs_plant.so, ehs_reference.so) are neither in " +
                                     (here / "ehsctl_fmu").string() + " nor in " +
                                     (here.parent_path() / "lib/ehsctl/fmu").string() +
                                     "; name their folder with binaries=DIR");
  return {};
}

py::dict fmu(py::handle scenario_obj, py::handle overrides, py::handle out_dir, const std::string& model,
             py::handle binaries_obj) {
  namespace fs = std::filesystem;
  const Scenario s = to_scenario(scenario_obj, overrides).scenario();
  std::vector<fmi::FmuKind> kinds;
  for (const auto kind : fmi::kAllFmuKinds) {
    if (model == "all" || "ehs_" + model == fmi::model_identifier(kind)) kinds.push_back(kind);
  }
  if (kinds.empty()) {
    raise(PyExc_ValueError, "model must be 'controller', 'plant', 'reference' or 'all', got '" + model + "'");
  }
  const auto variables = [&](fmi::FmuKind kind) {
    const fmi::ModelInfo mi = fmi::model_info(kind, s);
    py::list vars;
    for (const auto& v : mi.variables) {
      py::dict d;
      d["name"] = v.name;
      d["value_reference"] = v.vr;
      d["causality"] = v.causality == fmi::Causality::parameter ? "parameter"
                       : v.causality == fmi::Causality::input   ? "input"
                                                                : "output";
      d["type"] = v.type == fmi::VarType::real ? "Real" : v.type == fmi::VarType::integer ? "Integer" : "Boolean";
      d["unit"] = v.unit;
      d["start"] = v.start;
      d["description"] = v.description;
      vars.append(d);
    }
    return std::pair(mi.guid, vars);
  };
  py::dict out;
  if (out_dir.is_none()) {  // the interfaces only, as `ehsctl fmu --variables`
    for (const auto kind : kinds) {
      auto [guid, vars] = variables(kind);
      py::dict d;
      d["path"] = py::none();
      d["guid"] = guid;
      d["variables"] = vars;
      out[py::str(std::string(fmi::model_identifier(kind)))] = d;
    }
    return out;
  }
  const fs::path binaries = binaries_obj.is_none() ? default_fmu_binaries() : fs::path(path_text(binaries_obj));
  for (const auto kind : kinds) {
    const fs::path bin = binaries / (std::string(fmi::model_identifier(kind)) + ".so");
    std::error_code ec;
    if (!fs::is_regular_file(bin, ec)) {
      raise(PyExc_FileNotFoundError, "binaries=" + binaries.string() + ": no " + bin.filename().string() + " there");
    }
  }
  const std::string dir = path_text(out_dir);
  write_staged(dir, [&](const fs::path& stage) {
    for (const auto kind : kinds) {
      const std::string id(fmi::model_identifier(kind));
      fmi::write_fmu(kind, s, binaries / (id + ".so"), stage / (id + ".fmu"));
    }
  });
  for (const auto kind : kinds) {
    const std::string id(fmi::model_identifier(kind));
    auto [guid, vars] = variables(kind);
    py::dict d;
    d["path"] = (fs::path(dir) / (id + ".fmu")).string();
    d["guid"] = guid;
    d["variables"] = vars;
    out[py::str(id)] = d;
  }
  return out;
}

// ------------------------------------------------------------------------------ frf

py::dict estimate_dict(const freq::FrfEstimate& e) {
  py::dict d;
  d["f_hz"] = to_numpy(std::vector<double>(e.frf.f_hz));
  d["h"] = py::array_t<std::complex<double>>(static_cast<py::ssize_t>(e.frf.h.size()), e.frf.h.data());
  d["coherence"] = to_numpy(std::vector<double>(e.frf.coherence));
  d["valid"] = py::array_t<bool>(py::cast(std::vector<bool>(e.valid)));
  return d;
}

// `ehsctl frf`: both responses estimated from a chirp or multisine run.
py::dict frf(py::handle scenario_obj, py::handle overrides, std::size_t segments, const std::string& window,
             double at_frequency_hz, double skip_s, double min_coherence, py::handle out_dir, bool figures) {
  const ScenarioHandle h = to_scenario(scenario_obj, overrides);
  const Scenario s = h.scenario();
  if (!out_dir.is_none()) check_output_dir(path_text(out_dir), figures);
  freq::FrfReport report;
  try {
    const py::gil_scoped_release no_gil;
    report = freq::run_frf(s, {segments, window, at_frequency_hz, skip_s, min_coherence}, h.source());
  } catch (const freq::FrfRunStopped& e) {
    raise(PyExc_RuntimeError, e.what());
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());
  }
  if (!out_dir.is_none()) {
    write_staged(path_text(out_dir), [&](const std::filesystem::path& stage) {
      freq::write_frf_outputs(stage, s, report, figures);
    });
  }
  py::dict out;
  out["closed_loop"] = estimate_dict(report.result.closed_loop);
  out["plant"] = estimate_dict(report.result.plant);
  out["bandwidth_hz"] = report.result.bandwidth_hz;
  out["lowest_valid_hz"] = report.result.lowest_valid_hz;
  out["highest_valid_hz"] = report.result.highest_valid_hz;
  out["at_frequency_hz"] = report.at_frequency_hz;
  out["closed_loop_at"] = report.closed_loop_at;
  out["plant_at"] = report.plant_at;
  out["samples"] = report.samples;
  out["fs_hz"] = report.fs_hz;
  return out;
}

// ------------------------------------------------------------------------------ the study

struct ReproductionResult {
  std::string out_dir;
  py::dict cases;  // name → {controller, status, t_end_s, steps, wall_time_s, metrics}
  std::string status;
  std::string table_markdown;
  py::list figures;  // paths of the figure files written
  std::string figure_error;
};

ReproductionResult reproduce(const std::string& out_dir, py::handle scenario_obj, py::handle overrides, bool figures,
                             unsigned threads) {
  namespace fs = std::filesystem;
  if (out_dir.empty()) raise(PyExc_ValueError, "out_dir must name a directory, got an empty string");
  if (threads < 1 || threads > 2) raise(PyExc_ValueError, "threads must be 1 or 2, got " + std::to_string(threads));
  const Scenario base = to_scenario(scenario_obj, overrides).scenario();
  const fs::path dir(out_dir);
  // As `ehsctl reproduce` does: refuse before running anything.
  check_output_dir(dir.string(), figures);
  io::Reproduction rep;
  {
    const py::gil_scoped_release no_gil;
    rep = io::reproduce(base, {dir, figures, threads});
  }
  ReproductionResult out;
  out.out_dir = dir.string();
  bool all_ok = true;
  for (const auto& c : rep.cases) {
    py::dict d;
    d["controller"] = c.controller;
    d["status"] = std::string(io::to_string(c.outcome.sim.status));
    d["t_end_s"] = c.outcome.sim.t_end_s;
    d["steps"] = c.outcome.sim.steps;
    d["wall_time_s"] = c.wall_time_s;
    d["metrics"] = metrics_dict(c.outcome.metrics);
    out.cases[py::str(c.name)] = d;
    all_ok = all_ok && c.outcome.sim.status == SimStatus::ok;
  }
  out.status = all_ok ? "ok" : "diverged";
  for (const auto& c : rep.cases) {
    if (c.outcome.sim.status == SimStatus::fault) out.status = "fault";
  }
  out.table_markdown = rep.table_markdown;
  for (const auto& f : rep.figures) out.figures.append((dir / f).string());
  out.figure_error = rep.figure_error;
  if (!out.figure_error.empty()) {
    raise(PyExc_RuntimeError, "ehsctl.reproduce: nothing is written (out_dir keeps what it had): the figures "
                              "failed: " + out.figure_error);
  }
  return out;
}

// ------------------------------------------------------------------------------ Monte Carlo

py::dict montecarlo(py::handle scenario_obj, py::handle overrides, std::size_t runs, unsigned threads,
                    std::uint64_t seed, const std::string& out_dir, bool figures, py::object progress) {
  if (out_dir.empty()) raise(PyExc_ValueError, "out_dir must name a directory, got an empty string");
  const Scenario s = to_scenario(scenario_obj, overrides).scenario();
  if (!s.uncertainty.any()) {
    // A scenario problem like any other: ScenarioError, naming the section.
    raise_scenario_error(io::ScenarioError({{"overrides", "uncertainty",
                                             "the [uncertainty] section spreads no parameter; give e.g. "
                                             "overrides={'uncertainty.mass_kg': 'uniform 20%'} (docs/scenarios.md)"}}));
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
    if (PyErr_WarnEx(PyExc_UserWarning, note.c_str(), 1) != 0) throw py::error_already_set();
  }
  py::dict out;
  out["runs"] = r.runs;
  out["failed_runs"] = r.failed;
  out["replaced_runs"] = r.replaced_runs;
  out["wall_time_s"] = r.wall_time_s;
  py::dict stats;
  for (const auto& st : r.stats) {
    if (st.count == 0) {  // no run finished: no statistic, as summary.json's null
      stats[py::str(st.name)] = py::none();
      continue;
    }
    py::dict d;
    d["runs"] = st.count;
    d["mean"] = st.mean;
    d["std"] = st.std;
    d["p5"] = st.p5;
    d["p50"] = st.p50;
    d["p95"] = st.p95;
    d["max"] = st.max;
    stats[py::str(st.name)] = d;
  }
  out["metrics"] = stats;
  out["runs_csv"] = (std::filesystem::path(out_dir) / "runs.csv").string();
  {
    std::ifstream in(std::filesystem::path(out_dir) / "runs.csv");
    std::stringstream text;
    text << in.rdbuf();
    out["table"] = read_csv_table(text.str());
  }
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

// ------------------------------------------------------------------------------ catalogue

// One line per controller, from the registry (ehs/core/control/registry.hpp).
py::dict controllers() {
  py::dict out;
  for (const auto& info : kControllerInfos) out[py::str(std::string(info.name))] = std::string(info.description);
  return out;
}

std::string_view kind_name(io::ValueKind k) {
  switch (k) {
    case io::ValueKind::number: return "number";
    case io::ValueKind::boolean: return "boolean";
    case io::ValueKind::choice: return "choice";
    case io::ValueKind::text: return "text";
    case io::ValueKind::windows: return "windows";
    case io::ValueKind::spread: return "spread";
    case io::ValueKind::numbers: return "numbers";
    case io::ValueKind::integer: return "integer";
  }
  return "?";
}

py::list scenario_keys() {
  const Scenario defaults = io::builtin_scenario();
  py::list out;
  for (const auto& f : io::scenario_fields()) {
    py::dict d;
    d["key"] = f.full_key();
    d["kind"] = std::string(kind_name(f.kind));
    d["unit"] = std::string(f.unit);
    d["allowed"] = std::string(f.allowed);
    py::list choices;
    for (const auto c : f.choices) choices.append(std::string(c));
    d["choices"] = choices;
    d["default"] = to_python(f.get(defaults));
    d["doc"] = std::string(f.doc);
    out.append(d);
  }
  return out;
}

// A column's docstring, from kTimeseriesColumns: what it is and its unit.
std::string column_doc(const TimeseriesColumn& c) {
  std::string doc(c.description);
  if (!c.unit.empty()) doc.append(" [").append(c.unit).append("]");
  if (c.group == ColumnGroup::law) {
    doc.append(" (").append(kControllerInfos[c.law].name).append("'s own signal; only its runs have it)");
  } else if (c.group != ColumnGroup::every_plant) {
    doc.append(" (a rig plant's; absent for the paper's)");
  }
  return doc + " (numpy float64, one value per output interval)";
}

// Result.metrics' docstring, from kRunMetrics: every whole-run metric, then the structured ones.
std::string metrics_doc() {
  std::string names;
  for (std::size_t i = 0; i < kRunMetrics.size(); ++i) {
    names.append(i == 0 ? "" : i % 6 == 0 ? ",\n" : ", ").append(kRunMetrics[i].name);
  }
  return "summary.json's metrics: " + names +
         ", final_cycle and\nwindows = [{t0, t1, max_abs_error_m, rms_error_m, samples}] and moves,\n"
         "accumulated at every integration step (not only at the recorded samples).";
}

}  // namespace

}  // namespace ehs::bindings

PYBIND11_MODULE(ehsctl, m) {
  using namespace ehs::bindings;
  namespace io = ehs::io;
  m.doc() =
      "Position control of electro-hydraulic actuators: the robust backstepping controller with an NN\n"
      "saturation compensator, and the numerical study of its paper. The same library as the ehsctl\n"
      "program: ehsctl.run() gives what `ehsctl run` writes, as numpy arrays. See docs/python.md.";
  m.attr("__version__") = EHS_VERSION;

  // numpy is needed for the results; say so at import rather than at the first run.
  try {
    py::module_::import("numpy");
  } catch (py::error_already_set&) {
    PyErr_Clear();
    const std::string exe = py::module_::import("sys").attr("executable").cast<std::string>();
    PyErr_SetString(PyExc_ImportError,
                    ("ehsctl needs numpy, which " + exe +
                     " cannot import (Debian: python3-numpy, for /usr/bin/python3; scripts/build.sh builds "
                     "the module for the python3 that has it)").c_str());
    throw py::error_already_set();
  }

  g_scenario_error = PyErr_NewExceptionWithDoc(
      "ehsctl.ScenarioError",
      "An invalid scenario: every problem, one per line, as `ehsctl check` prints them. A ValueError;\n"
      "`diagnostics` lists them as dicts {location, key, text}.",
      PyExc_ValueError, nullptr);
  if (g_scenario_error == nullptr) throw py::error_already_set();
  m.add_object("ScenarioError", py::handle(g_scenario_error));  // takes its own reference; ours is never released
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::ScenarioError& e) {
      raise_scenario_error(e);
    }
  });

  {
  // Methods carry their signatures in CPython's form, as the module functions do below.
  py::options class_options;
  class_options.disable_function_signatures();
  py::class_<ScenarioHandle>(m, "Scenario",
                             "A validated scenario (docs/scenarios.md): plant, valve, controller, reference, "
                             "initial state,\nsimulation and metric windows, SI units. Made by from_file(), "
                             "from_dict(), from_toml() or paper();\nimmutable: with_overrides() makes a new one.")
      .def_static(
          "from_file",
          [](py::object path, py::object overrides) {
            if (!py::isinstance<py::str>(path) && !py::hasattr(path, "__fspath__")) {
              raise(PyExc_TypeError, "from_file takes a path (str or os.PathLike), got " + py::repr(path).cast<std::string>());
            }
            return to_scenario(path, overrides);
          },
          py::arg("path"), py::arg("overrides") = py::none(),
          "from_file(path, overrides=None)\n--\n\n"
          "Reads a TOML scenario file; keys left out take the paper's values. `overrides` like "
          "`ehsctl run FILE --set`:\n{'plant.mass_kg': 3.5}, {'plant': {'mass_kg': 3.5}} or "
          "['plant.mass_kg=3.5']. Raises ScenarioError (a ValueError)\nlisting every problem "
          "with its file:line:column or override.")
      .def_static(
          "from_dict",
          [](py::dict d, py::object overrides) { return to_scenario(d, overrides); }, py::arg("values"),
          py::arg("overrides") = py::none(),
          "from_dict(values, overrides=None)\n--\n\n"
          "The paper's scenario with these keys set: {'plant': {'mass_kg': 3.5}, 'simulation.mode': 'sampled', "
          "...}\n(nested by section, or dotted keys). to_dict() gives such a dict back.")
      .def_static(
          "from_toml",
          [](const std::string& text, const std::string& source, py::object overrides) {
            return ScenarioHandle::text(text, source, overrides_from(overrides, "overrides"));
          },
          py::arg("text"), py::arg("source") = "<string>", py::arg("overrides") = py::none(),
          "from_toml(text, source='<string>', overrides=None)\n--\n\n"
          "Parses TOML text as a scenario file; `source` names it in messages.")
      .def_static(
          "paper", [](py::object overrides) { return to_scenario(py::none(), overrides); },
          py::arg("overrides") = py::none(),
          "paper(overrides=None)\n--\n\n"
          "The paper's Section V scenario (what `ehsctl run` runs without a file).")
      .def(
          "with_overrides",
          [](const ScenarioHandle& h, py::object overrides) {
            return h.with_overrides(overrides_from(overrides, "overrides"));
          },
          py::arg("overrides"),
          "with_overrides($self, overrides)\n--\n\n"
          "A new scenario: this one's source and overrides, then these, resolved together (as more --set "
          "flags;\na file is read again).")
      .def("to_toml", [](const ScenarioHandle& h) { return io::to_toml(h.scenario()); },
           "to_toml($self)\n--\n\n"
           "The whole resolved scenario as a TOML file (what `ehsctl check` prints).")
      .def("to_dict", [](const ScenarioHandle& h) { return scenario_dict(h.scenario()); },
           "to_dict($self)\n--\n\n"
           "Every key's value, nested by section: {'name': ..., 'plant': {'mass_kg': 3.0, ...}, ...}.")
      .def(
          "__getitem__",
          [](const ScenarioHandle& h, const std::string& key) { return to_python(field_by_full_key(key).get(h.scenario())); },
          py::arg("key"), "__getitem__($self, key, /)\n--\n\nThe value of 'section.key' (or 'name'), e.g. s['plant.mass_kg'] → 3.0.")
      .def("__contains__",
           [](const ScenarioHandle&, const std::string& key) {
             const auto dot = key.find('.');
             return (dot == std::string::npos ? io::find_field("", key)
                                              : io::find_field(key.substr(0, dot), key.substr(dot + 1))) != nullptr;
           },
           "__contains__($self, key, /)\n--\n\nWhether 'section.key' is a scenario key.")
      .def("keys",
           [](const ScenarioHandle&) {
             py::list keys;
             for (const auto& f : io::scenario_fields()) keys.append(f.full_key());
             return keys;
           },
           "keys($self)\n--\n\nEvery key, in file order.")
      .def_property_readonly("name", [](const ScenarioHandle& h) { return h.scenario().name; })
      .def_property_readonly("source", &ScenarioHandle::source,
                             "'built-in', the file's path, or the source name given to from_toml().")
      .def("__eq__",
           [](const ScenarioHandle& a, py::object b) {
             return py::isinstance<ScenarioHandle>(b) && same_scenario(a.scenario(), b.cast<const ScenarioHandle&>().scenario());
           },
           "__eq__($self, other, /)\n--\n\nThe same value for every key.")
      .def("__repr__", &scenario_repr, "__repr__($self, /)\n--\n\n")
      // Pickled as its resolved TOML (every key's value), so that it unpickles in another
      // process without the file it came from; the copy equals the original (==).
      .def(py::pickle(
          [](const ScenarioHandle& h) { return py::make_tuple(io::to_toml(h.scenario()), h.source()); },
          [](const py::tuple& t) {
            if (t.size() != 2) raise(PyExc_ValueError, "not a pickled ehsctl.Scenario");
            return ScenarioHandle::text(t[0].cast<std::string>(), t[1].cast<std::string>(), {});
          }));

  auto result = py::class_<RunResult>(m, "Result",
                                      "One run: its time series (numpy float64 arrays, the columns of "
                                      "timeseries.csv, SI units),\nits metrics (summary.json's) and its status "
                                      "('ok' or 'diverged').");
  result.def_readonly("scenario", &RunResult::scenario, "The scenario that ran.")
      .def_readonly("controller", &RunResult::controller)
      .def_readonly("metrics", &RunResult::metrics, ehs::bindings::metrics_doc().c_str())
      .def_readonly("status", &RunResult::status, "'ok', 'diverged' or 'fault' (a non-finite reference or controller signal); the series stop at "
                    "t_end_s.")
      .def_readonly("t_end_s", &RunResult::t_end_s, "Time of the last sample [s].")
      .def_readonly("steps", &RunResult::steps, "Integration steps taken.")
      .def_readonly("wall_time_s", &RunResult::wall_time_s, "Wall time of the simulation [s].")
      .def_property_readonly(
          "columns", [](const RunResult& r) { return py::tuple(r.columns.attr("keys")()); },
          "The column names, as in timeseries.csv's header.")
      .def(
          "__getitem__", [](const RunResult& r, const std::string& name) -> py::object {
            const py::str key(name);
            if (!r.columns.contains(key)) {
              const std::string have = py::str(",").attr("join")(r.columns.attr("keys")()).cast<std::string>();
              throw py::key_error(name + ": no such column; the columns are " + have);
            }
            return r.columns[key];
          },
          py::arg("column"), "__getitem__($self, column, /)\n--\n\nThe column's numpy array, e.g. r['y'].")
      .def("__len__", [](const RunResult& r) { return py::len(r.columns[py::str("t")]); },
           "__len__($self, /)\n--\n\nThe number of samples (rows of timeseries.csv).")
      .def("keys", [](const RunResult& r) { return r.columns.attr("keys")(); }, "keys($self)\n--\n\nThe column names, as columns.")
      .def("__contains__", [](const RunResult& r, const std::string& name) { return r.columns.contains(py::str(name)); },
           "__contains__($self, column, /)\n--\n\nWhether the run has this column.")
      .def("__iter__", [](const RunResult& r) { return py::iter(r.columns); }, "__iter__($self, /)\n--\n\nIterates over the column names.")
      .def(
          "to_dict", [](const RunResult& r) { return py::dict(r.columns); },
          "to_dict($self)\n--\n\n{column: numpy array}, a new dict of the same arrays (pandas.DataFrame(r.to_dict()) is "
          "timeseries.csv).")
      .def(
          "to_pandas",
          [](const RunResult& r) {
            const py::module_ pd = import_pandas("Result.to_pandas()");
            return pd.attr("DataFrame")(r.columns);
          },
          "to_pandas($self)\n--\n\nThe time series as a pandas.DataFrame, one column per column of timeseries.csv (the arrays are\n"
          "not copied where pandas can avoid it). Raises ImportError naming the package without pandas.")
      .def(py::pickle(
          [](const RunResult& r) {
            return py::make_tuple(py::cast(r.scenario), r.controller, r.columns, r.metrics, r.status, r.t_end_s, r.steps,
                                  r.wall_time_s);
          },
          [](const py::tuple& t) {
            if (t.size() != 8) raise(PyExc_ValueError, "not a pickled ehsctl.Result");
            return RunResult{t[0].cast<ScenarioHandle>(), t[1].cast<std::string>(), t[2].cast<py::dict>(),
                             t[3].cast<py::dict>(),      t[4].cast<std::string>(), t[5].cast<double>(),
                             t[6].cast<std::size_t>(),  t[7].cast<double>()};
          }))
      .def("__repr__", [](const RunResult& r) -> std::string {
        const auto n = py::len(r.columns[py::str("t")]);
        return "<ehsctl.Result '" + r.scenario.scenario().name + "': " + r.status + ", " + std::to_string(n) +
               " samples to t = " + io::toml_text(io::FieldValue(r.t_end_s)) + " s>";
      }, "__repr__($self, /)\n--\n\n");
  for (const auto& c : ehs::kTimeseriesColumns) {
    if (c.group != ehs::ColumnGroup::every_plant) continue;  // a rig's or a law's column by r["x_v"]
    const std::string n(c.name);
    result.def_property_readonly(
        n.c_str(), [n](const RunResult& r) -> py::object { return r.columns[py::str(n)]; }, ehs::bindings::column_doc(c).c_str());
  }

  py::class_<ReproductionResult>(m, "Reproduction",
                                 "The paper's study as ehsctl.reproduce() wrote it: both cases' metrics, the error "
                                 "table, the figures.")
      .def_readonly("out_dir", &ReproductionResult::out_dir)
      .def_readonly("cases", &ReproductionResult::cases,
                    "{'proposed': {...}, 'without_nn': {...}}, each {controller, status, t_end_s, steps, "
                    "wall_time_s, metrics}.")
      .def_readonly("status", &ReproductionResult::status, "'ok' when both cases reached the horizon.")
      .def_readonly("table_markdown", &ReproductionResult::table_markdown, "The error table (also table.md).")
      .def_readonly("figures", &ReproductionResult::figures, "Paths of the figure files written.")
      .def_readonly("figure_error", &ReproductionResult::figure_error,
                    "Why the figures are missing although asked for (gnuplot failed); '' otherwise.")
      .def("__repr__", [](const ReproductionResult& r) {
        return "<ehsctl.Reproduction in " + r.out_dir + ": " + r.status + ", " + std::to_string(py::len(r.figures)) +
               " figure files>";
      }, "__repr__($self, /)\n--\n\n");

  {
  // Module functions carry their signatures in CPython's form (a first line, then "--"), so
  // that help() and inspect.signature() show Python defaults, not C++ types.
  py::options options;
  options.disable_function_signatures();
  }

  m.def("run", &run, py::arg("scenario") = py::none(), py::arg("overrides") = py::none(),
        py::arg("controller") = py::none(), py::arg("reference") = py::none(), py::arg("load") = py::none(),
        py::arg("out_dir") = py::none(),
        "run(scenario=None, overrides=None, controller=None, reference=None, load=None, out_dir=None)\n--\n\n"
        "Runs one scenario, as `ehsctl run` does, and returns its Result. `scenario`: a Scenario, a path to\n"
        "a TOML file, a dict of keys, or None for the paper's; `overrides` as in Scenario.from_file().\n"
        "The GIL is released while it runs, so runs in threads run in parallel.\n\n"
        "controller: your own law instead of the scenario's, a callable u = f(t, y, y_dot, p_L, ref)\n"
        "returning the spool command u [m], called every simulation.sample_time_s at t = k*T_s with the\n"
        "measurement [m, m/s, Pa] and ref = (y_d, dy_d, ddy_d, dddy_d); its state is yours to keep (a\n"
        "closure or an object with __call__). Sampled mode only (overrides={'simulation.mode': 'sampled'});\n"
        "u is held over each period and saturated by the valve as any law's. The slow path, for\n"
        "prototyping: each call costs a Python call (docs/python.md); the GIL is held throughout.\n\n"
        "reference: y_d(t) as a pair (t, y_d) of arrays [s, m], in place of the scenario's reference: the\n"
        "samples of a \"csv\" reference, with its reference.interpolation (pchip unless set) between them;\n"
        "they must cover [0, simulation.duration_s] (ScenarioError otherwise). The Result's scenario keeps\n"
        "its own reference; its y_d column is the one that ran.\n\n"
        "load: the load as a pair (t, F_L) of arrays [s, N], in place of the scenario's load profile: the\n"
        "samples of a \"csv\" load, added to plant.load_force_n, with its load.interpolation (pchip unless\n"
        "set) between them; they must cover the run as a reference's must. The Result's scenario keeps its\n"
        "own load.\n\n"
        "out_dir: also write timeseries.csv and summary.json there, the files `ehsctl run --out` writes\n"
        "(moved in together once complete; OSError when the directory cannot be written).");
  m.def("reproduce", &reproduce, py::arg("out_dir") = "results/paper", py::arg("scenario") = py::none(),
        py::arg("overrides") = py::none(), py::arg("figures") = true, py::arg("threads") = 2u,
        "reproduce(out_dir='results/paper', scenario=None, overrides=None, figures=True, threads=2)\n--\n\n"
        "The paper's study, as `ehsctl reproduce --out OUT_DIR` does: runs 'proposed' and 'without_nn',\n"
        "writes both timeseries.csv, summary.json, table.md and (figures=True, with gnuplot) Figures 1-7.\n"
        "Raises OSError when out_dir cannot be written.");
  m.def("montecarlo", &montecarlo, py::arg("scenario") = py::none(), py::arg("overrides") = py::none(),
        py::arg("runs") = 100, py::arg("threads") = 0u, py::arg("seed") = 1, py::arg("out_dir") = "results/montecarlo",
        py::arg("figures") = true, py::arg("progress") = py::none(),
        "montecarlo(scenario=None, overrides=None, runs=100, threads=0, seed=1, out_dir='results/montecarlo', figures=True, progress=None)\n--\n\n"
        "As `ehsctl montecarlo`: `runs` runs with true plants drawn from the scenario's [uncertainty]\n"
        "section, on `threads` threads (0: one per core); writes runs.csv, summary.json and histograms\n"
        "to out_dir and returns the statistics and `table`, runs.csv as {column: numpy array}\n"
        "(pandas.DataFrame(r['table']) is the file). The same seed gives the same runs.csv whatever\n"
        "the threads. Ctrl-C stops it within a run or so (KeyboardInterrupt), its finished runs kept\n"
        "for `ehsctl montecarlo --resume`. progress: a callable progress(done, total), called every 0.1 s\n"
        "while it runs and at the end, or True for a tqdm bar. BlockingIOError when another batch is\n"
        "writing out_dir; replacing an unfinished batch there warns (UserWarning, replaced_runs).");
  m.def("compare", &compare, py::arg("scenario") = py::none(), py::arg("overrides") = py::none(),
        py::arg("controllers") = py::none(),
        "compare(scenario=None, overrides=None, controllers=None)\n--\n\n"
        "As `ehsctl compare`: the scenario with each controller (all five when None, else a list of\n"
        "controller.type names), as {name: Result} in that order. Each Result is what run() gives;\n"
        "pandas.DataFrame({n: r.metrics for n, r in c.items()}) is compare's table.");
  m.def("sweep", &sweep, py::arg("scenario") = py::none(), py::arg("overrides") = py::none(),
        py::arg("vary") = py::dict(), py::arg("cases") = "scenario", py::arg("threads") = 0u,
        py::arg("progress") = py::none(),
        "sweep(scenario=None, overrides=None, vary={}, cases='scenario', threads=0, progress=None)\n--\n\n"
        "As `ehsctl sweep`: a grid over scenario keys, vary = {key: values}, each values a list\n"
        "([3, 4, 5], ['signed', 'unsigned']) or a text as --vary takes it ('logspace(1e-8,1e-4,9)',\n"
        "'linspace(2,8,4)'); the points are every combination, the first key outermost. cases:\n"
        "'scenario' (one case per point) or 'paper' (with and without the NN term). Returns sweep.csv\n"
        "as {column: array} (pandas.DataFrame of it is the file): the keys' values as text, then case,\n"
        "controller, status and the metrics. On `threads` threads (0: one per core), the GIL released;\n"
        "Ctrl-C stops it (KeyboardInterrupt). progress: a callable progress(done, total), called every\n"
        "0.1 s while it runs and at the end, or True for a tqdm bar.");
  m.def("tune", &tune, py::arg("scenario") = py::none(), py::arg("overrides") = py::none(),
        py::arg("gains") = py::none(), py::arg("objective") = "rms_error_m",
        py::arg("constraints") = std::vector<std::string>{}, py::arg("robust") = 0, py::arg("algorithm") = "crs2+bobyqa",
        py::arg("max_evals") = 400, py::arg("starts") = 2, py::arg("threads") = 0u, py::arg("seed") = 1,
        py::arg("out_dir") = py::none(), py::arg("progress") = py::none(),
        "tune(scenario=None, overrides=None, gains=None, objective='rms_error_m', constraints=[], robust=0, algorithm='crs2+bobyqa', max_evals=400, starts=2, threads=0, seed=1, out_dir=None, progress=None)\n--\n\n"
        "As `ehsctl tune` (docs/tuning.md): the gains of the scenario's controller that minimise `objective`\n"
        "subject to `constraints` (expressions over the metrics, e.g. 'chattering <= 0.05'), searched by\n"
        "NLopt over `gains` = {key: (lower, upper)} (None: the law's default intervals); robust=N scores each\n"
        "candidate over N plants drawn from [uncertainty]. Returns {status, scenario (the tuned Scenario),\n"
        "gains, gains_before, objective, objective_before, feasible, evaluations (the start apart), wall_time_s,\n"
        "history_objective (the start first)}; out_dir also writes tune's files (tuned.toml, summary.json, history.csv,\n"
        "figures). The same seed gives the same result on any number of threads; Ctrl-C stops it.\n"
        "progress: a callable progress(done, max_evals) every 0.1 s, or True for a tqdm bar.");
  m.def("linearize", &linearize, py::arg("scenario") = py::none(), py::arg("overrides") = py::none(),
        py::arg("at") = "y=0.028,v=0", py::arg("f_min_hz") = 0.01, py::arg("f_max_hz") = 1e6, py::arg("per_decade") = 20,
        py::arg("out_dir") = py::none(), py::arg("figures") = true,
        "linearize(scenario=None, overrides=None, at='y=0.028,v=0', f_min_hz=0.01, f_max_hz=1000000.0, per_decade=20, out_dir=None, figures=True)\n--\n\n"
        "As `ehsctl linearize --at AT` (docs/analysis.md): the plant's (u -> y) and the closed loop's (y_d and\n"
        "its derivatives -> y; closed_loop_yd: y_d alone) state-space models at 't=T' (the state the run\n"
        "reaches at T) or 'y=Y,v=0' (an equilibrium), each {A, B, C, D, states, state_units, inputs,\n"
        "outputs} as numpy arrays (scipy.signal.StateSpace(A, B, C, D) takes them); their poles\n"
        "{eigenvalues, natural_frequency_rad_s, damping_ratio}; the Bode on f_hz (complex); the closed\n"
        "loop's -3 dB bandwidth; how non-smooth terms were treated (notes). out_dir also writes\n"
        "linearization.json, linearization.mat and the Bode figure.");
  m.def("frf", &frf, py::arg("scenario") = py::none(), py::arg("overrides") = py::none(), py::arg("segments") = 8,
        py::arg("window") = "hann", py::arg("at_frequency_hz") = 0.0, py::arg("skip_s") = 0.0,
        py::arg("min_coherence") = 0.99, py::arg("out_dir") = py::none(), py::arg("figures") = true,
        "frf(scenario=None, overrides=None, segments=8, window='hann', at_frequency_hz=0.0, skip_s=0.0, min_coherence=0.99, out_dir=None, figures=True)\n--\n\n"
        "As `ehsctl frf` (docs/analysis.md): runs a scenario whose reference is a chirp or a multisine and\n"
        "estimates the closed loop's (y_d -> y) and the plant's (u_sat -> y) frequency responses by\n"
        "Welch's method (H1 and coherence): each {f_hz, h (complex), coherence, valid}, with the -3 dB\n"
        "bandwidth, the valid band and both responses at at_frequency_hz (0: the band's centre).\n"
        "ValueError for another reference or a request out of range; out_dir writes frf.csv,\n"
        "summary.json and the Bode figure.");
  m.def("bounds", &bounds, py::arg("scenario") = py::none(), py::arg("overrides") = py::none(), py::arg("w_bar") = 10.0,
        py::arg("eps_bar") = 1.0, py::arg("k_n") = 1e-5, py::arg("kappa_z") = 5e-5, py::arg("printed_w_tilde") = false,
        py::arg("run") = true,
        "bounds(scenario=None, overrides=None, w_bar=10.0, eps_bar=1.0, k_n=1e-05, kappa_z=5e-05, printed_w_tilde=False, run=True)\n--\n\n"
        "As `ehsctl bounds` (docs/design.md): Theorem 1 in numbers for the scenario's [controller] gains and\n"
        "the assumed NN bounds w_bar >= |w|, eps_bar >= |eps|, Young's k_n and kappa_z of (29) ('max': the\n"
        "largest the configured k_z allows): condition (29), b1 ... b5, eps_n, kappa_q, the time constant\n"
        "and the ultimate bound on |e| (48), as a dict. run=True also simulates the scenario with the\n"
        "proposed law and adds 'run': sup |e| (whole run, second half) beside the bounds, and the measured\n"
        "sup |f_r|, sup |f_z| beside rho_r, rho_z (eqs. 15, 22) at every integration step; Ctrl-C stops\n"
        "it. ValueError for bounds out of range.");
  m.def("identify", &identify, py::arg("log"), py::arg("scenario") = py::none(), py::arg("overrides") = py::none(),
        py::arg("estimate") = std::string(ehs::fit::kDefaultEstimateKeys), py::arg("columns") = "",
        py::arg("input_hold") = "zoh", py::arg("derivatives") = "automatic", py::arg("segment_s") = 1.0,
        py::arg("max_substep_s") = 0.0, py::arg("max_iterations") = 100, py::arg("threads") = 2,
        py::arg("out_dir") = py::none(), py::arg("figures") = true, py::arg("progress") = py::none(),
        ("identify(log, scenario=None, overrides=None, estimate='" + std::string(ehs::fit::kDefaultEstimateKeys) +
         "', columns='', input_hold='zoh', derivatives='automatic', segment_s=1.0, max_substep_s=0.0, "
         "max_iterations=100, threads=2, out_dir=None, figures=True, progress=None)\n--\n\n"
         "As `ehsctl identify LOG` (docs/identification.md): estimates the `estimate` keys of the prior\n"
         "`scenario`'s plant from a log measured on the rig, by multiple shooting (Ceres). log: the path of\n"
         "a CSV log, or a mapping of arrays (a dict, a pandas DataFrame) with t [s], u_sat [m], y [m] and\n"
         "optionally p_L [Pa], y_dot [m/s] (other names: columns='t=time,y=pos_m'), checked as the file is.\n"
         "Returns summary.json's document, name for name: {status ('converged', 'not_converged' or\n"
         "'unexplained'), estimates [{key, symbol, unit, prior, estimate, std_error, ci95 [lower, upper], ...}],\n"
         "correlation {keys, matrix}, channels [{signal, residual_rms, measured_noise, ...}], warnings, solver\n"
         "{iterations, final_cost, ...}, ...}, and simulated (the identified plant's response to the log's\n"
         "input, as arrays) and scenario (the identified Scenario). out_dir also\n"
         "writes identify's files. ValueError for a bad log (file, line and column named) or bad keys;\n"
         "Ctrl-C stops it. progress: a callable progress(iteration, max_iterations), or True for tqdm.")
            .c_str());
  m.def("fmu", &fmu, py::arg("scenario") = py::none(), py::arg("overrides") = py::none(),
        py::arg("out_dir") = py::none(), py::arg("model") = "all", py::arg("binaries") = py::none(),
        "fmu(scenario=None, overrides=None, out_dir=None, model='all', binaries=None)\n--\n\n"
        "As `ehsctl fmu` (docs/embedding.md): FMI 2.0 Co-Simulation FMUs of the scenario's controller,\n"
        "plant and reference (model: 'controller', 'plant', 'reference' or 'all'), written to\n"
        "out_dir/ehs_controller.fmu, ... Returns {model identifier: {path, guid, variables [{name,\n"
        "value_reference, causality, type, unit, start, description}]}}; with out_dir=None nothing is\n"
        "written (the interfaces only, as `ehsctl fmu --variables`). binaries: the folder of the FMU\n"
        "binaries (default: beside the module, or the build tree's lib/ehsctl/fmu).");
  m.def("controllers", &controllers, "controllers()\n--\n\n"
        "The controllers (controller.type), each with one line on what it is.");
  m.def("scenario_keys", &scenario_keys,
        "scenario_keys()\n--\n\n"
        "Every scenario key: {key, kind, unit, allowed, choices, default, doc} (docs/scenarios.md).");
  }
  // A function defined here is bound to a capsule, and help() would call it a "method of
  // builtins.PyCapsule instance": each becomes a plain Python function of the module, with the
  // same signature and doc, calling it.
  py::exec(R"(
import functools as _functools, inspect as _inspect
def _as_python_function(f):
    @_functools.wraps(f)
    def function(*args, **kwargs):
        return f(*args, **kwargs)
    function.__module__ = "ehsctl"
    function.__signature__ = _inspect.signature(f)
    del function.__wrapped__
    return function
for _name in ("run", "reproduce", "montecarlo", "compare", "sweep", "tune", "linearize", "frf", "bounds", "identify",
              "fmu", "controllers", "scenario_keys"):
    globals()[_name] = _as_python_function(globals()[_name])
for _name in ("from_file", "from_dict", "from_toml", "paper"):
    _f = _as_python_function(getattr(Scenario, _name))
    _f.__qualname__ = "Scenario." + _name
    setattr(Scenario, _name, staticmethod(_f))
del _name, _f, _as_python_function, _functools, _inspect
)", m.attr("__dict__"));
}
