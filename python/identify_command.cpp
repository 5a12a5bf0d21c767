// ehsctl.identify(): the plant's parameters estimated from a log measured on the rig, a CSV
// file or a mapping of arrays, as `ehsctl identify` estimates them, with summary.json's document
// and the identified plant's response and scenario.
#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "ehs/fit/fit_parameters.hpp"
#include "ehs/fit/identify.hpp"
#include "ehs/fit/identify_report.hpp"
#include "ehs/fit/identify_request.hpp"
#include "ehs/fit/measured_log.hpp"
#include "ehs/fit/validation.hpp"
#include "python_values.hpp"
#include "scenario_handle.hpp"

namespace ehs::bindings {

namespace {

// A log given as a mapping of arrays (a dict, a DataFrame) as the CSV text identify reads: the
// signals' columns that are present, under their names, each value in its shortest
// round-trip form, so that parse_log checks the arrays exactly as it checks a file.
std::string log_text(py::handle mapping, const fit::LogColumns& columns) {
  const py::module_ np = py::module_::import("numpy");
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
  for (const std::string* signal_name : columns.names()) {
    const std::string& name = *signal_name;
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

}  // namespace

py::dict identify(py::handle log_obj, py::handle scenario_obj, py::handle overrides, const std::string& estimate,
                  const std::string& columns_text, const std::string& input_hold, const std::string& derivatives,
                  double segment_s, double max_substep_s, int max_iterations, int threads, py::handle out_dir,
                  bool figures, py::object progress, py::handle validate_obj) {
  const ScenarioHandle h = to_scenario(scenario_obj, overrides);
  const Scenario& prior = h.scenario();
  if (!out_dir.is_none()) check_output_dir(path_text(out_dir), figures);
  fit::IdentifyRequest request;
  request.estimate = estimate;
  request.columns = columns_text;
  request.input_hold = input_hold;
  request.derivatives = derivatives;
  request.segment_s = segment_s;
  request.max_substep_s = max_substep_s;
  request.max_iterations = max_iterations;
  request.threads = threads;
  fit::IdentifyPlan plan;
  fit::MeasuredLog log;
  fit::IdentifyRun run;
  std::optional<fit::MeasuredLog> held_out;
  try {
    plan = fit::plan_identify(prior, request);  // an ArgumentError's what() is Python's spelling
    // A path or a mapping of arrays, read and checked as the command reads a file.
    const auto read_any = [&](py::handle obj, const std::string& what) {
      fit::MeasuredLog l;
      if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) {
        l = fit::read_log(path_text(obj), plan.columns, prior.plant.spool);
      } else if (py::hasattr(obj, "__getitem__") && py::hasattr(obj, "__contains__")) {
        l = fit::parse_log(log_text(obj, plan.columns), what + " (arrays)", plan.columns, prior.plant.spool);
      } else {
        raise(PyExc_TypeError, what + " must be the path of a CSV log or a mapping of arrays {t, u_sat (or x_v "
                                      "or u), y[, p_L (or p_A, p_B), y_dot]}, got " +
                                      py::repr(obj).cast<std::string>());
      }
      fit::check_log_against_plant(l, prior.plant.stroke_m, prior.plant.supply_pressure_pa);
      return l;
    };
    log = read_any(log_obj, "log");
    run.log_file = log.file;
    if (!validate_obj.is_none()) held_out = read_any(validate_obj, "validate");
  } catch (const std::invalid_argument& e) {  // fit::LogError names the file, line and column
    raise(PyExc_ValueError, e.what());
  }
  for (const auto& n : fit::identify_notes(log, prior, plan)) {
    // As the command line's "note:" (UserWarning) or "warning:" (RuntimeWarning).
    warn(n.warning ? PyExc_RuntimeWarning : PyExc_UserWarning, "ehsctl.identify: " + n.text);
  }
  run.prior_file = h.source() == "built-in" ? std::string() : h.source();
  run.options = plan.options;
  // Iterations counted across the fit's passes (each pass counts from 0 again), so that the
  // progress never goes back; shown up to max_iterations.
  std::atomic<std::size_t> iterations{0};
  run.options.progress = [&iterations](const fit::IterationReport&) { ++iterations; };
  const auto total = static_cast<std::size_t>(run.options.max_iterations);
  Progress shown(std::move(progress), total, "iteration");
  fit::IdentifyResult result;
  const auto start = std::chrono::steady_clock::now();
  try {
    run_interruptibly(
        [&](const std::atomic<bool>& cancel) {
          run.options.cancel = &cancel;
          result = fit::identify(log, prior, plan.parameters, run.options);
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
  std::optional<fit::Validation> validation;
  if (held_out) validation = fit::validate(*held_out, result.identified, run.options.hold, result.substep_s,
                                           result.log_effects);
  const fit::Validation* v = validation ? &*validation : nullptr;
  if (!out_dir.is_none()) {
    write_staged(path_text(out_dir), [&](const std::filesystem::path& stage) {
      fit::write_identify_outputs(stage, log, result, run, figures, held_out ? &*held_out : nullptr, v);
    });
  }
  for (const auto& w : result.warnings) warn(PyExc_RuntimeWarning, "ehsctl.identify: " + w);
  if (validation && validation->diverged()) {
    // As the program exits 3: the result is returned, its "validation" names the line.
    warn(PyExc_RuntimeWarning, "ehsctl.identify: " + validation->diverged_text() + "; the estimates are not to be used");
  }
  if (result.status != fit::FitStatus::converged) {
    // As the program exits 3: the result is returned (it holds what the fit reached), and said.
    const std::string text = result.status == fit::FitStatus::unexplained
                                 ? "ehsctl.identify: the model does not explain the log (status 'unexplained'): " +
                                       result.message + "; the estimates are not to be used"
                                 : "ehsctl.identify: the fit did not converge (status 'not_converged'): " + result.message;
    warn(PyExc_RuntimeWarning, text);
  }
  // summary.json's document, name for name (identify_report.hpp), with what a file cannot
  // hold: the identified plant's response as arrays and the identified scenario.
  py::dict out = to_python(fit::summary_document(result, run, v));
  py::dict simulated;
  simulated["t"] = to_numpy(std::vector<double>(log.t_s));
  simulated["y"] = to_numpy(std::vector<double>(result.simulated.y_m));
  simulated["y_dot"] = to_numpy(std::vector<double>(result.simulated.y_dot_m_s));
  simulated["p_L"] = to_numpy(std::vector<double>(result.simulated.p_L_pa));
  out["simulated"] = simulated;
  out["scenario"] = ScenarioHandle::text(fit::identified_toml(result, run), "identified from " + run.log_file, {});
  return out;
}

}  // namespace ehs::bindings
