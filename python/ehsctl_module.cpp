// The Python module `ehsctl`: scenarios, runs and the paper's study, over ehs::core and
// ehs::io (docs/python.md). It adds no model or control code of its own: a run is
// ehs::run_scenario with a sink that keeps the columns of timeseries.csv, and the study is
// ehs::io::reproduce. This file binds the classes and the functions, with their docstrings;
// each function is in a file of its own (bindings.hpp).
#include <cstddef>
#include <exception>
#include <string>
#include <vector>

#include <pybind11/eval.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "ehs/core/sim/timeseries_columns.hpp"
#include "ehs/fit/fit_parameters.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/scenario_schema.hpp"
#include "python_values.hpp"
#include "scenario_handle.hpp"

namespace py = pybind11;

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
        py::arg("constraints") = std::vector<std::string>{}, py::arg("loop_at") = "", py::arg("robust") = 0,
        py::arg("algorithm") = "crs2+bobyqa", py::arg("max_evals") = 400, py::arg("starts") = 2,
        py::arg("threads") = 0u, py::arg("seed") = 1, py::arg("out_dir") = py::none(), py::arg("progress") = py::none(),
        "tune(scenario=None, overrides=None, gains=None, objective='rms_error_m', constraints=[], loop_at='', robust=0, algorithm='crs2+bobyqa', max_evals=400, starts=2, threads=0, seed=1, out_dir=None, progress=None)\n--\n\n"
        "As `ehsctl tune` (docs/tuning.md): the gains of the scenario's controller that minimise `objective`\n"
        "subject to `constraints` (expressions over the metrics, e.g. 'chattering <= 0.05', 'overshoot_percent <= 5',\n"
        "'phase_margin_deg >= 45'; the loop metrics linearise at `loop_at`, '' for y = y_d(0)), searched by\n"
        "NLopt over `gains` = {key: (lower, upper)} (None: the law's default intervals); robust=N scores each\n"
        "candidate over N plants drawn from [uncertainty]. Returns {status, scenario (the tuned Scenario),\n"
        "gains, gains_before, objective, objective_before, feasible, evaluations (the start apart), wall_time_s,\n"
        "history_objective (the start first)}; out_dir also writes tune's files (tuned.toml, summary.json, history.csv,\n"
        "figures). The same seed gives the same result on any number of threads; Ctrl-C stops it.\n"
        "progress: a callable progress(done, max_evals) every 0.1 s, or True for a tqdm bar.");
  m.def("benchmark", &benchmark, py::arg("tasks") = py::none(), py::arg("overrides") = py::none(),
        py::arg("laws") = py::none(), py::arg("max_evals") = 120, py::arg("robust") = 4, py::arg("held_out") = 16,
        py::arg("threads") = 0u, py::arg("seed") = 1, py::arg("out_dir") = "results/benchmark",
        py::arg("resume") = false, py::arg("figures") = false, py::arg("progress") = py::none(),
        "benchmark(tasks=None, overrides=None, laws=None, max_evals=120, robust=4, held_out=16, threads=0, seed=1, out_dir='results/benchmark', resume=False, figures=False, progress=None)\n--\n\n"
        "As `ehsctl benchmark` (docs/benchmark.md): every law (or `laws`) tuned alike on every task (a scenario\n"
        "path, a directory of them, a Scenario, or a list; None: scenarios/benchmark), max_evals candidates on\n"
        "`robust` drawn plants under max(chattering_index) <= 0.05 and max(saturation_time_fraction) <= 0.2,\n"
        "then scored on `held_out` other plants. `overrides` apply to every task. Writes out_dir's table.md,\n"
        "table.csv, summary.json and tuned/TASK/LAW.toml (and the heat map with figures=True); returns\n"
        "summary.json's document with table_md. resume=True continues a benchmark killed part-way in out_dir.\n"
        "Ctrl-C stops it, keeping the finished cells. progress: a callable progress(done, cells), or True for tqdm.");
  m.def("linearize", &linearize, py::arg("scenario") = py::none(), py::arg("overrides") = py::none(),
        py::arg("at") = "y=0.028,v=0", py::arg("f_min_hz") = 0.01, py::arg("f_max_hz") = 1e6, py::arg("per_decade") = 20,
        py::arg("out_dir") = py::none(), py::arg("figures") = true,
        "linearize(scenario=None, overrides=None, at='y=0.028,v=0', f_min_hz=0.01, f_max_hz=1000000.0, per_decade=20, out_dir=None, figures=True)\n--\n\n"
        "As `ehsctl linearize --at AT` (docs/analysis.md): the plant's (u -> y) and the closed loop's (y_d and\n"
        "its derivatives -> y; closed_loop_yd: y_d alone) state-space models at 't=T' (the state the run\n"
        "reaches at T) or 'y=Y,v=0' (an equilibrium), each {A, B, C, D, states, state_units, inputs,\n"
        "outputs} as numpy arrays (scipy.signal.StateSpace(A, B, C, D) takes them); their poles\n"
        "{eigenvalues, natural_frequency_rad_s, damping_ratio}; the Bode on f_hz (complex); the closed\n"
        "loop's -3 dB bandwidth; how non-smooth terms were treated (notes); the loop broken at the spool\n"
        "command (loop_u, L = -C(sI - A)^-1 B; loop_bode: L on f_hz) and its margins {gain_margin_db,\n"
        "phase_margin_deg, disk_margin_alpha, peak_sensitivity, ..., closed_loop_stable, notes}. out_dir\n"
        "also writes linearization.json, linearization.mat, loop.csv and the Bode, loop and Nyquist figures.");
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
        py::arg("validate") = py::none(),
        ("identify(log, scenario=None, overrides=None, estimate='" + std::string(ehs::fit::kDefaultEstimateKeys) +
         "', columns='', input_hold='zoh', derivatives='automatic', segment_s=1.0, max_substep_s=0.0, "
         "max_iterations=100, threads=2, out_dir=None, figures=True, progress=None, validate=None)\n--\n\n"
         "As `ehsctl identify LOG` (docs/identification.md): estimates the `estimate` keys of the prior\n"
         "`scenario`'s plant from a log measured on the rig, by multiple shooting (Ceres). log: the path of\n"
         "a CSV log, or a mapping of arrays (a dict, a pandas DataFrame) with t [s], y [m], the spool (x_v,\n"
         "u_sat or the command u [m]) and optionally p_L (or p_A and p_B) [Pa], y_dot [m/s] (other names\n"
         "and units: columns='t=time,y=pos:mm,u=cmd:%'), checked as the file is.\n"
         "Returns summary.json's document, name for name: {status ('converged', 'not_converged' or\n"
         "'unexplained'), estimates [{key, symbol, unit, prior, estimate, std_error, ci95 [lower, upper], ...}],\n"
         "correlation {keys, matrix}, channels [{signal, residual_rms, measured_noise, ...}], warnings, solver\n"
         "{iterations, final_cost, ...}, ...}, and simulated (the identified plant's response to the log's\n"
         "input, as arrays) and scenario (the identified Scenario). validate: a held-out log (a path or\n"
         "arrays, as log) the identified plant is simulated on, its fit per channel in 'validation'\n"
         "(MATLAB compare's NRMSE, %), as --validate. out_dir also\n"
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
for _name in ("run", "reproduce", "montecarlo", "compare", "sweep", "tune", "benchmark", "linearize", "frf", "bounds", "identify",
              "fmu", "controllers", "scenario_keys"):
    globals()[_name] = _as_python_function(globals()[_name])
for _name in ("from_file", "from_dict", "from_toml", "paper"):
    _f = _as_python_function(getattr(Scenario, _name))
    _f.__qualname__ = "Scenario." + _name
    setattr(Scenario, _name, staticmethod(_f))
del _name, _f, _as_python_function, _functools, _inspect
)", m.attr("__dict__"));
}
