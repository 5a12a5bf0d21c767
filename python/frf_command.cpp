// ehsctl.frf(): the closed loop's and the plant's frequency responses estimated from a run
// with a chirp or multisine reference, as numpy arrays.
#include <complex>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/complex.h>

#include "bindings.hpp"
#include "ehs/freq/frf.hpp"
#include "ehs/freq/report.hpp"
#include "scenario_handle.hpp"

namespace ehs::bindings {

namespace {

py::dict estimate_dict(const freq::FrfEstimate& e) {
  py::dict d;
  d["f_hz"] = to_numpy(std::vector<double>(e.frf.f_hz));
  d["h"] = py::array_t<std::complex<double>>(static_cast<py::ssize_t>(e.frf.h.size()), e.frf.h.data());
  d["coherence"] = to_numpy(std::vector<double>(e.frf.coherence));
  d["valid"] = py::array_t<bool>(py::cast(std::vector<bool>(e.valid)));
  return d;
}

}  // namespace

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

}  // namespace ehs::bindings
