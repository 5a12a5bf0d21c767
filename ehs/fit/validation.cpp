#include "ehs/fit/validation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Dense>
#include <fmt/format.h>

namespace ehs::fit {

double fit_percent(const std::vector<double>& measured, const std::vector<double>& simulated) {
  double mean = 0.0;
  for (const double x : measured) mean += x;
  mean /= static_cast<double>(std::max<std::size_t>(measured.size(), 1));
  double err = 0.0, spread = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    err += (measured[i] - simulated[i]) * (measured[i] - simulated[i]);
    spread += (measured[i] - mean) * (measured[i] - mean);
  }
  if (spread == 0.0) return err == 0.0 ? 100.0 : -std::numeric_limits<double>::infinity();
  return 100.0 * (1.0 - std::sqrt(err / spread));
}

namespace {

ChannelValidation score(std::string name, std::string unit, const std::vector<double>& measured,
                        const std::vector<double>& simulated) {
  ChannelValidation c;
  c.name = std::move(name);
  c.unit = std::move(unit);
  c.samples = measured.size();
  c.fit_percent = fit_percent(measured, simulated);
  double sq = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const double e = measured[i] - simulated[i];
    sq += e * e;
    c.max_abs_error = std::max(c.max_abs_error, std::abs(e));
  }
  c.rms_error = measured.empty() ? 0.0 : std::sqrt(sq / static_cast<double>(measured.size()));
  return c;
}

// The input that drives the identified plant: the command for a spool with dynamics, else the
// spool the valve got (as the fit).
const std::vector<double>& plant_input(const MeasuredLog& log, const Scenario& identified) {
  const bool spool_states = identified.plant.valve_dynamics.info().num_states > 0;
  return spool_states && !log.command_m.empty() ? log.command_m : log.u_sat_m;
}

}  // namespace

State estimate_initial_state(const MeasuredLog& log, const Scenario& identified, InputHold hold,
                             double max_substep_s, const LogEffects& effects) {
  // The start: the log's first row, its ẏ or the slope of y, its p_L or the scenario's.
  State x0 = identified.sim.initial_state;
  x0.y_m = log.y_m.front() - effects.y_offset_m;
  x0.v_m_s = y_slope_at(log, 0);
  if (log.has_p_L()) x0.p_L_pa = log.p_L_pa.front() - effects.p_L_offset_pa;
  const std::size_t n = std::min(log.rows(), std::max<std::size_t>(kInitialStateRows, log.rows() / 10));
  const std::vector<double> t(log.t_s.begin(), log.t_s.begin() + static_cast<std::ptrdiff_t>(n));
  const std::vector<double>& input = plant_input(log, identified);
  const std::vector<double> u(input.begin(), input.begin() + static_cast<std::ptrdiff_t>(n));
  // Each channel's residual in its spread over the window, so that y and p_L weigh alike.
  const auto spread = [n](const std::vector<double>& x) {
    const auto [lo, hi] = std::minmax_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
    return std::max(*hi - *lo, 1e-300);
  };
  const double sy = spread(log.y_m);
  const double sp = log.has_p_L() ? spread(log.p_L_pa) : 1.0;
  const auto residuals = [&](const State& x) {
    const PlantResponse r = simulate_response(identified.plant, identified.load, x, t, u, hold, max_substep_s, effects);
    Eigen::VectorXd e(static_cast<Eigen::Index>(log.has_p_L() ? 2 * n : n));
    for (std::size_t i = 0; i < n; ++i) {
      e(static_cast<Eigen::Index>(i)) = (r.y_m[i] - log.y_m[i]) / sy;
      if (log.has_p_L()) e(static_cast<Eigen::Index>(n + i)) = (r.p_L_pa[i] - log.p_L_pa[i]) / sp;
    }
    return e;
  };
  // Gauss-Newton in (y, ẏ, p_L) scaled by the loops' error scales, central differences: the
  // response is nearly linear in the initial state over the window, and a few steps settle it.
  const std::array<double, 3> scale{Actuator::kStates[0].scale, Actuator::kStates[1].scale,
                                    Actuator::kStates[2].scale};
  const auto shifted = [&](State x, int c, double dz) {
    (c == 0 ? x.y_m : (c == 1 ? x.v_m_s : x.p_L_pa)) += dz * scale[static_cast<std::size_t>(c)];
    return x;
  };
  Eigen::VectorXd e = residuals(x0);
  for (int iteration = 0; iteration < 8; ++iteration) {
    Eigen::MatrixXd J(e.size(), 3);
    constexpr double h = 1e-6;
    for (int c = 0; c < 3; ++c) J.col(c) = (residuals(shifted(x0, c, h)) - residuals(shifted(x0, c, -h))) / (2 * h);
    const Eigen::Vector3d dz = J.colPivHouseholderQr().solve(-e);
    if (!dz.allFinite()) break;
    State next = x0;
    for (int c = 0; c < 3; ++c) next = shifted(next, c, dz(c));
    const Eigen::VectorXd e_next = residuals(next);
    if (!e_next.allFinite() || e_next.squaredNorm() >= e.squaredNorm()) break;
    const double gain = e.squaredNorm() - e_next.squaredNorm();
    x0 = next;
    e = e_next;
    if (gain <= 1e-12 * e.squaredNorm()) break;
  }
  return x0;
}

Validation validate(const MeasuredLog& log, const Scenario& identified, InputHold hold, double max_substep_s,
                    const LogEffects& effects) {
  Validation v;
  v.log_file = log.file;
  v.rows = log.rows();
  v.duration_s = log.t_s.back() - log.t_s.front();
  v.initial_state = estimate_initial_state(log, identified, hold, max_substep_s, effects);
  v.simulated = simulate_response(identified.plant, identified.load, v.initial_state, log.t_s,
                                  plant_input(log, identified), hold, max_substep_s, effects);
  for (std::size_t i = 0; i < log.rows(); ++i) {
    const auto finite_at = [i](const std::vector<double>& x) { return x.empty() || std::isfinite(x[i]); };
    if (!finite_at(v.simulated.p_A_pa) || !finite_at(v.simulated.p_B_pa) || !finite_at(v.simulated.x_v_m) ||
        !std::isfinite(v.simulated.y_m[i]) || !std::isfinite(v.simulated.y_dot_m_s[i]) ||
        !std::isfinite(v.simulated.p_L_pa[i])) {
      v.diverged_row = i;
      v.diverged_line = i < log.lines.size() ? log.lines[i] : 0;
      v.diverged_at_s = log.t_s[i];
      return v;
    }
  }
  v.channels.push_back(score("y", "m", log.y_m, v.simulated.y_m));
  if (log.has_p_L()) v.channels.push_back(score("p_L", "Pa", log.p_L_pa, v.simulated.p_L_pa));
  if (log.has_y_dot()) v.channels.push_back(score("y_dot", "m/s", log.y_dot_m_s, v.simulated.y_dot_m_s));
  // A rig's own channels, where both the plant and the log have them.
  if (log.has_chambers() && !v.simulated.p_A_pa.empty()) {
    v.channels.push_back(score("p_A", "Pa", log.p_A_pa, v.simulated.p_A_pa));
    v.channels.push_back(score("p_B", "Pa", log.p_B_pa, v.simulated.p_B_pa));
  }
  if (log.has_x_v() && !v.simulated.x_v_m.empty()) v.channels.push_back(score("x_v", "m", log.x_v_m, v.simulated.x_v_m));
  return v;
}

std::string Validation::diverged_text() const {
  if (!diverged_row) return {};
  const std::size_t i = *diverged_row;
  return fmt::format("the identified plant's simulation of the held-out log {} is not finite from line {} on (row "
                     "{}, t = {:.6g} s): the identified plant is unstable on that input, or the fit's sub-step does "
                     "not resolve it there; nothing was scored",
                     log_file, diverged_line, i + 1, diverged_at_s);
}

std::string validation_csv(const MeasuredLog& log, const Validation& v) {
  std::string out = "t,u_sat,y,y_sim";
  if (log.has_p_L()) out += ",p_L,p_L_sim";
  if (log.has_y_dot()) out += ",y_dot,y_dot_sim";
  out += "\n";
  for (std::size_t i = 0; i < log.rows(); ++i) {
    out += fmt::format("{},{},{},{}", log.t_s[i], log.u_sat_m[i], log.y_m[i], v.simulated.y_m[i]);
    if (log.has_p_L()) out += fmt::format(",{},{}", log.p_L_pa[i], v.simulated.p_L_pa[i]);
    if (log.has_y_dot()) out += fmt::format(",{},{}", log.y_dot_m_s[i], v.simulated.y_dot_m_s[i]);
    out += "\n";
  }
  return out;
}

}  // namespace ehs::fit
