#include "ehs/core/sim/sim_config.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ehs/core/validation.hpp"

namespace ehs {

std::string_view to_string(SimMode mode) noexcept {
  return mode == SimMode::sampled ? "sampled" : "continuous";
}

SimMode parse_sim_mode(std::string_view name) {
  if (name == "continuous") return SimMode::continuous;
  if (name == "sampled") return SimMode::sampled;
  throw std::invalid_argument("simulation mode '" + std::string(name) +
                              "' is not known; expected one of: continuous, sampled");
}

std::size_t integer_ratio(double a, double b) noexcept {
  if (!(a > 0.0) || !(b > 0.0) || !std::isfinite(a / b)) return 0;
  const double q = a / b;
  const double n = std::round(q);
  // The tolerance is a fraction of one step (1e-9 of the ratio, at least 1e-9), so that
  // 40.000004 s is not taken for 4e6 steps of 1e-5 s, while 40/1e-5 = 3999999.9999999995 is.
  if (n < 1.0 || n > 1e15 || std::abs(q - n) > 1e-9 * std::max(1.0, q)) return 0;
  return static_cast<std::size_t>(n);
}

std::size_t floor_ratio(double a, double b) noexcept {
  if (!(a > 0.0) || !(b > 0.0) || !std::isfinite(a / b)) return 0;
  if (const std::size_t n = integer_ratio(a, b); n > 0) return n;
  const double q = std::floor(a / b);
  return q > 1e15 ? 0 : static_cast<std::size_t>(q);
}

void SimConfig::validate(check::Problems& problems) const {
  const bool dt_ok = problems.positive("simulation.dt_s", dt_s);
  const bool duration_ok = problems.positive("simulation.duration_s", duration_s);
  const bool output_ok = problems.positive("simulation.output_interval_s", output_interval_s);
  const bool sample_ok = problems.positive("simulation.sample_time_s", sample_time_s);
  const std::string multiple_of_dt =
      "must be an integer multiple of simulation.dt_s = " + check::format_value(dt_s);
  if (dt_ok && duration_ok) {
    if (dt_s > duration_s) {
      problems.add("simulation.dt_s", dt_s,
                   "must be <= simulation.duration_s = " + check::format_value(duration_s));
    } else if (integer_ratio(duration_s, dt_s) == 0) {
      problems.add("simulation.duration_s", duration_s, multiple_of_dt);
    } else if (num_steps() > 2'000'000'000u) {
      problems.add("simulation.dt_s", dt_s,
                   "gives more than 2e9 steps over simulation.duration_s; use a larger step");
    }
  }
  if (dt_ok && output_ok && integer_ratio(output_interval_s, dt_s) == 0) {
    problems.add("simulation.output_interval_s", output_interval_s,
                 output_interval_s < dt_s ? "must be >= simulation.dt_s = " + check::format_value(dt_s)
                                          : multiple_of_dt);
  }
  // T_s matters only in sampled mode: a continuous run with dt = 1 ms and the default
  // T_s = 0.1 ms is fine.
  if (dt_ok && sample_ok && mode == SimMode::sampled) {
    if (sample_time_s < dt_s * (1.0 - 1e-9)) {
      problems.add("simulation.sample_time_s", sample_time_s,
                   "must be >= simulation.dt_s = " + check::format_value(dt_s));
    } else if (integer_ratio(sample_time_s, dt_s) == 0) {
      problems.add("simulation.sample_time_s", sample_time_s, multiple_of_dt);
    }
  }
  problems.finite("initial_state.y_m", initial_state.y_m);
  problems.finite("initial_state.v_m_s", initial_state.v_m_s);
  problems.finite("initial_state.p_L_pa", initial_state.p_L_pa);
  problems.positive("simulation.divergence_position_m", divergence_position_m);
  if (std::isfinite(rel_tol) && !(rel_tol > 0.0 && rel_tol < 1.0)) {
    problems.add("simulation.rel_tol", rel_tol, "must be > 0 and < 1");
  } else {
    problems.finite("simulation.rel_tol", rel_tol);
  }
}

void SimConfig::validate() const { check::throw_if_invalid(*this); }

std::size_t SimConfig::num_steps() const noexcept { return integer_ratio(duration_s, dt_s); }
std::size_t SimConfig::output_stride() const noexcept {
  return integer_ratio(output_interval_s, dt_s);
}
std::size_t SimConfig::substeps() const noexcept { return integer_ratio(sample_time_s, dt_s); }

std::size_t SimConfig::output_count() const noexcept {
  const std::size_t whole = floor_ratio(duration_s, output_interval_s);
  return integer_ratio(duration_s, output_interval_s) == whole && whole > 0 ? whole : whole + 1;
}

OutputTimes::OutputTimes(const SimConfig& cfg) noexcept
    : whole_(floor_ratio(cfg.duration_s, cfg.output_interval_s)),
      count_(cfg.output_count()),
      interval_s_(cfg.output_interval_s),
      duration_s_(cfg.duration_s) {}

double SimConfig::output_time(std::size_t k) const noexcept {
  const std::size_t whole = floor_ratio(duration_s, output_interval_s);
  return k <= whole ? static_cast<double>(k) * output_interval_s : duration_s;
}

}  // namespace ehs
