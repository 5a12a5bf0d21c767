// ehsctl.linearize(): the plant's and the closed loop's state-space models at an operating
// point, their poles and Bode, as numpy arrays.
#include <algorithm>
#include <complex>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/complex.h>

#include "bindings.hpp"
#include "ehs/core/analysis/linearize.hpp"
#include "ehs/core/sim/operating_point.hpp"
#include "ehs/freq/report.hpp"
#include "ehs/freq/state_space.hpp"
#include "ehs/io/scenario_schema.hpp"

namespace ehs::bindings {

namespace {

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

}  // namespace

py::dict linearize(py::handle scenario_obj, py::handle overrides, const std::string& at_text, double f_min_hz,
                   double f_max_hz, std::size_t per_decade, py::handle out_dir, bool figures) {
  const Scenario s = to_scenario(scenario_obj, overrides).scenario();
  if (!out_dir.is_none()) check_output_dir(path_text(out_dir), figures);
  freq::LinearizationReport report;
  try {
    const py::gil_scoped_release no_gil;
    report = freq::run_linearize(s, {at_text, f_min_hz, f_max_hz, per_decade});
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());  // an ArgumentError's what() is Python's spelling: "at=y=0.5: ..."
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
  out["loop_u"] = model_dict(report.lin.loop_u);
  out["loop_bode"] = py::array_t<std::complex<double>>(static_cast<py::ssize_t>(report.loop_bode.size()),
                                                       report.loop_bode.data());
  const freq::LoopMargins& m = report.margins;
  py::dict margins;
  margins["gain_margin_db"] = m.gain_margin_db;
  margins["gain_margin_f_hz"] = m.gain_margin_f_hz;
  margins["phase_margin_deg"] = m.phase_margin_deg;
  margins["gain_crossover_f_hz"] = m.phase_margin_f_hz;
  margins["disk_margin_alpha"] = m.disk_alpha;
  margins["disk_gain_margin_db"] = py::make_tuple(m.disk_gain_low_db, m.disk_gain_high_db);
  margins["disk_phase_margin_deg"] = m.disk_phase_deg;
  margins["disk_margin_f_hz"] = m.disk_f_hz;
  margins["peak_sensitivity"] = m.peak_sensitivity;
  margins["peak_sensitivity_f_hz"] = m.peak_sensitivity_f_hz;
  margins["peak_complementary_sensitivity"] = m.peak_complementary;
  margins["peak_complementary_sensitivity_f_hz"] = m.peak_complementary_f_hz;
  margins["gain_crossovers_hz"] = m.gain_crossovers_hz;
  margins["phase_crossovers_hz"] = m.phase_crossovers_hz;
  margins["open_loop_unstable_poles"] = m.open_loop_unstable_poles;
  margins["closed_loop_unstable_poles"] = m.closed_loop_unstable_poles;
  margins["closed_loop_stable"] = m.closed_loop_stable;
  margins["notes"] = m.notes;
  out["margins"] = margins;
  py::dict point;
  point["t_s"] = report.lin.point.t_s;
  point["x"] = to_numpy(std::vector<double>(report.lin.point.x));
  point["u_m"] = report.lin.point.u_m;
  point["equilibrium"] = report.lin.point.equilibrium;
  point["held"] = report.lin.point.held;
  out["operating_point"] = point;
  return out;
}

}  // namespace ehs::bindings
