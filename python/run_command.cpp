// ehsctl.run(): one scenario run as `ehsctl run` runs it, its columns kept in memory for numpy
// arrays; with a controller written in Python, a reference or a load given as arrays, and the
// files of `ehsctl run --out` when out_dir is given.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "column_sink.hpp"
#include "ehs/core/control/external_controller.hpp"
#include "ehs/core/reference/table.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/io/csv_writer.hpp"
#include "ehs/io/output_dir.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/study.hpp"
#include "ehs/io/summary.hpp"
#include "scenario_handle.hpp"

namespace ehs::bindings {

namespace {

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

}  // namespace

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
    warn(PyExc_RuntimeWarning, "ehsctl.run: " + w);
  }
  RunResult r{std::move(h), controller_label, {}, metrics_dict(outcome.metrics),
              std::string(io::to_string(outcome.sim.status)), outcome.sim.t_end_s, outcome.sim.steps, wall};
  for (auto& [name, col] : columns.columns().columns()) r.columns[py::str(std::string(name))] = to_numpy(std::move(*col));
  return r;
}

}  // namespace ehs::bindings
