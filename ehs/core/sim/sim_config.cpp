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

void SimConfig::validate() const {
  check::positive("sim.dt_s", dt_s);
  check::positive("sim.duration_s", duration_s);
  check::positive("sim.output_interval_s", output_interval_s);
  check::positive("sim.sample_time_s", sample_time_s);
  if (dt_s > duration_s) check::fail("sim.dt_s", dt_s, "must be <= sim.duration_s");
  if (integer_ratio(duration_s, dt_s) == 0) {
    check::fail("sim.duration_s", duration_s, "must be an integer multiple of sim.dt_s = " +
                                                  check::format_value(dt_s));
  }
  if (num_steps() > 2'000'000'000u) {
    check::fail("sim.dt_s", dt_s, "gives more than 2e9 steps over sim.duration_s; use a larger step");
  }
  if (integer_ratio(output_interval_s, dt_s) == 0) {
    check::fail("sim.output_interval_s", output_interval_s,
                "must be an integer multiple of sim.dt_s = " + check::format_value(dt_s));
  }
  if (mode == SimMode::sampled && integer_ratio(sample_time_s, dt_s) == 0) {
    check::fail("sim.sample_time_s", sample_time_s,
                "must be an integer multiple of sim.dt_s = " + check::format_value(dt_s));
  }
  check::finite("sim.initial_state.y_m", initial_state.y_m);
  check::finite("sim.initial_state.v_m_s", initial_state.v_m_s);
  check::finite("sim.initial_state.p_L_pa", initial_state.p_L_pa);
  check::positive("sim.divergence_position_m", divergence_position_m);
}

std::size_t SimConfig::num_steps() const noexcept { return integer_ratio(duration_s, dt_s); }
std::size_t SimConfig::output_stride() const noexcept {
  return integer_ratio(output_interval_s, dt_s);
}
std::size_t SimConfig::substeps() const noexcept { return integer_ratio(sample_time_s, dt_s); }

}  // namespace ehs
