#include "ehs/fit/closed_loop_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

#include <fmt/format.h>

#include "ehs/core/reference/reference.hpp"
#include "ehs/core/sim/run.hpp"

namespace ehs::fit {

namespace {

constexpr double kMm = 1e3;  // a value in metres shown in millimetres

// The harmonic numbers k (of f0 = 1/duration) the reference holds: every one in
// [f_min, f_max] when they are few enough, else kMaxClosedLoopHarmonics log-spaced ones.
std::vector<std::uint64_t> harmonics(const ExcitationSpec& spec) {
  const double f0 = 1.0 / spec.duration_s;
  const auto k_lo = static_cast<std::uint64_t>(std::max(1.0, std::ceil(spec.f_min_hz / f0 - 1e-9)));
  const auto k_hi = std::max(k_lo, static_cast<std::uint64_t>(std::floor(spec.f_max_hz / f0 + 1e-9)));
  std::vector<std::uint64_t> ks;
  if (k_hi - k_lo + 1 <= kMaxClosedLoopHarmonics) {
    for (std::uint64_t k = k_lo; k <= k_hi; ++k) ks.push_back(k);
    return ks;
  }
  const double ratio = static_cast<double>(k_hi) / static_cast<double>(k_lo);
  const auto n = static_cast<double>(kMaxClosedLoopHarmonics - 1);
  for (std::size_t j = 0; j < kMaxClosedLoopHarmonics; ++j) {
    const auto k = static_cast<std::uint64_t>(
        std::llround(static_cast<double>(k_lo) * std::pow(ratio, static_cast<double>(j) / n)));
    // Rounding may land two on one harmonic at the low end: take the next one up instead.
    ks.push_back(ks.empty() ? k : std::max(k, ks.back() + 1));
  }
  return ks;
}

}  // namespace

MultiSineParams closed_loop_reference(const ExcitationSpec& spec, double y0_m, double stroke_m) {
  MultiSineParams p;  // its defaults hold a reference of their own: every field is set
  p.offset_m = 0.0;
  p.amplitudes_m.clear();
  p.frequencies_hz.clear();
  p.phases_rad.clear();
  const std::vector<std::uint64_t> ks = harmonics(spec);
  const auto count = static_cast<double>(ks.size());
  for (std::size_t j = 0; j < ks.size(); ++j) {
    const double jj = static_cast<double>(j + 1);
    p.frequencies_hz.push_back(static_cast<double>(ks[j]) / spec.duration_s);
    p.phases_rad.push_back(-std::numbers::pi * jj * (jj - 1.0) / count);  // Schroeder
    p.amplitudes_m.push_back(1.0);
  }
  // The unit-amplitude sum's extremes over its period (the duration): 16 points a period of
  // the highest harmonic, and each local extreme of that grid refined inside its two
  // neighbours' bracket, so that y_d's peak is the asked one and its
  // range is exact (the scenario refuses a y_d that leaves the stroke by a nanometre).
  const MultiSine unit(p);
  const double f_hi = p.frequencies_hz.back();
  const auto points = static_cast<std::size_t>(std::ceil(16.0 * f_hi * spec.duration_s)) + 1;
  const double h = spec.duration_s / static_cast<double>(points - 1);
  std::vector<double> grid(points);
  for (std::size_t i = 0; i < points; ++i) grid[i] = unit.sample(h * static_cast<double>(i)).y_m;
  double lo = 0.0;
  double hi = 0.0;
  for (std::size_t i = 0; i < points; ++i) {
    lo = std::min(lo, grid[i]);
    hi = std::max(hi, grid[i]);
    const double prev = grid[i == 0 ? points - 2 : i - 1];  // the signal is periodic in the duration
    const double next = grid[i + 1 == points ? 1 : i + 1];
    const bool extreme = (grid[i] >= prev && grid[i] >= next) || (grid[i] <= prev && grid[i] <= next);
    if (!extreme) continue;
    // A ternary search for the extreme in [t_i − h, t_i + h], which holds one (y at t_i is
    // at least its neighbours'): 80 rounds shrink the bracket to 1e-14 of it.
    const double sign = grid[i] >= prev && grid[i] >= next ? 1.0 : -1.0;
    double a = h * static_cast<double>(i) - h;
    double b = a + 2.0 * h;
    for (int it = 0; it < 80; ++it) {
      const double m1 = a + (b - a) / 3.0;
      const double m2 = b - (b - a) / 3.0;
      if (sign * unit.sample(m1).y_m < sign * unit.sample(m2).y_m) {
        a = m1;
      } else {
        b = m2;
      }
    }
    const double y = unit.sample(0.5 * (a + b)).y_m;
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
  const double scale = spec.amplitude_m / std::max(-lo, hi);
  for (double& a : p.amplitudes_m) a = scale;
  // y_d(0) = y0 when the excursion [offset + lo, offset + hi] then stays in [0, L]; else the
  // offset moved the least that keeps it there.
  const double start = unit.sample(0.0).y_m * scale;
  p.offset_m = std::clamp(y0_m - start, -lo * scale, stroke_m - hi * scale);
  return p;
}

ClosedLoopExperiment closed_loop_experiment(const Scenario& s, const ExcitationSpec& spec) {
  spec.validate_closed_loop(s.plant.stroke_m);
  const double period = 1.0 / spec.sample_rate_hz;
  const auto rows = static_cast<std::size_t>(std::floor(spec.duration_s * spec.sample_rate_hz + 1e-9)) + 1;
  Scenario r = s;
  r.sim.mode = SimMode::sampled;
  r.sim.sample_time_s = period;
  r.sim.output_interval_s = period;
  r.sim.dt_s = period / std::ceil(period / s.sim.dt_s - 1e-9);
  r.sim.duration_s = static_cast<double>(rows - 1) * period;
  r.reference.type = ReferenceType::of<MultiSine>();
  r.reference.params_of<MultiSine>() = closed_loop_reference(spec, s.sim.initial_state.y_m, s.plant.stroke_m);
  r.windows = {{0.5 * r.sim.duration_s, r.sim.duration_s}};
  const double steps = r.sim.duration_s / r.sim.dt_s;
  if (!(steps <= static_cast<double>(kMaxDryRunSubsteps))) {
    throw std::invalid_argument(fmt::format("the closed-loop experiment of {} s needs {:.3g} steps of the loop's dt {} "
                                            "s, more than the {:.3g} it may take; shorten --duration, or split the "
                                            "experiment",
                                            r.sim.duration_s, steps, r.sim.dt_s,
                                            static_cast<double>(kMaxDryRunSubsteps)));
  }

  ClosedLoopExperiment out;
  const bool chambers = s.plant.cylinder.info().columns == ComponentColumns::chambers;
  const bool spool = s.plant.valve_dynamics.info().num_states > 0;
  std::size_t saturated = 0;
  const auto collect = [&](const Sample& x) {
    out.t_s.push_back(x.t_s);
    out.reference.push_back(x.ref);
    out.u_sat_m.push_back(x.u_sat_m);
    out.response.y_m.push_back(x.x.y_m);
    out.response.y_dot_m_s.push_back(x.x.v_m_s);
    out.response.p_L_pa.push_back(x.x.p_L_pa);
    if (chambers) {
      out.response.p_A_pa.push_back(x.rig.p_A_pa);
      out.response.p_B_pa.push_back(x.rig.p_B_pa);
    }
    if (spool) out.response.x_v_m.push_back(x.rig.x_v_m);
    if (x.saturated) ++saturated;
  };
  ScenarioRunner runner(r);  // validates r: the law's gains for T_s, the reference in the stroke
  const SimResult res = runner.run(collect);
  if (res.status != SimStatus::ok || out.t_s.size() != rows) {
    throw DryRunDiverged(fmt::format(
        "the closed-loop experiment stopped at t = {} s ({} of {} rows): the scenario's controller did not keep the "
        "plant finite on the reference, so no log is written; lower --amplitude or --f-max, or check the "
        "controller's gains for T_s = 1/--rate = {} s",
        res.t_end_s, out.t_s.size(), rows, period));
  }
  const PlantResponse& p = out.response;
  for (std::size_t i = 0; i < rows; ++i) {
    const char* bad = !std::isfinite(p.y_m[i]) ? "y" : !std::isfinite(p.y_dot_m_s[i]) ? "y_dot"
                                                   : !std::isfinite(p.p_L_pa[i])    ? "p_L"
                                                   : !std::isfinite(out.u_sat_m[i]) ? "u_sat"
                                                                                    : nullptr;
    if (bad != nullptr) {
      throw DryRunDiverged(fmt::format("the closed-loop experiment diverged: {} is not finite at t = {} s (row {}), "
                                       "so no log is written",
                                       bad, out.t_s[i], i + 1));
    }
    out.max_abs_error_m = std::max(out.max_abs_error_m, std::abs(out.reference[i].y_m - p.y_m[i]));
    out.p_L_abs_max_pa = std::max(out.p_L_abs_max_pa, std::abs(p.p_L_pa[i]));
  }
  const auto [y_lo, y_hi] = std::minmax_element(p.y_m.begin(), p.y_m.end());
  out.y_min_m = *y_lo;
  out.y_max_m = *y_hi;
  out.saturated_fraction = static_cast<double>(saturated) / static_cast<double>(rows);
  if (out.saturated_fraction > kSaturatedWarningFraction) {
    out.warnings.push_back(fmt::format(
        "the controller's command left the spool limits in {:.1f} % of the periods: there the loop does not follow "
        "the reference and the log excites less than asked (max |y_d - y| = {:.4g} mm); lower --amplitude or --f-max",
        100.0 * out.saturated_fraction, out.max_abs_error_m * kMm));
  }
  if (std::string w = near_supply_warning("the loop's", out.p_L_abs_max_pa, s.plant.supply_pressure_pa,
                                          "lower --amplitude or --f-max");
      !w.empty()) {
    out.warnings.push_back(std::move(w));
  }
  return out;
}

std::string reference_csv(const ClosedLoopExperiment& e) {
  std::string out = "t,y_d,dy_d,ddy_d,dddy_d\n";
  for (std::size_t i = 0; i < e.t_s.size(); ++i) {
    const ReferenceSample& r = e.reference[i];
    out += fmt::format("{},{},{},{},{}\n", e.t_s[i], r.y_m, r.dy_m_s, r.ddy_m_s2, r.dddy_m_s3);
  }
  return out;
}

}  // namespace ehs::fit
