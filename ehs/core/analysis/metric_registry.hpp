#pragma once
/// \file The whole-run metrics of a Metrics (metrics.hpp), once: name, unit, what it is and
/// its field. summary.json's "metrics" (and so Python's Result.metrics), tune's objective and
/// constraints and the candidates' bytes between MPI ranks (tune/evaluation_codec.hpp) read
/// this table. A new metric is its accumulation in MetricsAccumulator, its field in Metrics
/// and one line here; tests/tune/metric_registry_test.cpp fails when a reader does not see it.
/// The tables of sweep, compare and montecarlo keep their own chosen columns.
///
/// The windows, the final cycle and the moves are structured (a list of windows, one per move)
/// and have their own names: windows[K].*, final_cycle.*, moves[].

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string_view>

#include "ehs/core/analysis/metrics.hpp"

namespace ehs {

struct RunMetric {
  std::string_view name;         ///< summary.json's key; the name tune's expressions take
  std::string_view unit;         ///< SI; "" for a number without one
  std::string_view description;  ///< how it is computed
  double Metrics::*real = nullptr;        ///< its field, when a real number
  std::size_t Metrics::*count = nullptr;  ///< its field, when a count (summary.json: an integer)
  std::string_view alias = {};            ///< a shorter name expressions also take, or none

  [[nodiscard]] constexpr double value(const Metrics& m) const noexcept {
    return real != nullptr ? m.*real : static_cast<double>(m.*count);
  }
};

// clang-format off
inline constexpr std::array kRunMetrics{
    RunMetric{"max_abs_error_m", "m", "max |e| over the run", &Metrics::max_abs_error_m, nullptr},
    RunMetric{"rms_error_m", "m", "RMS e = sqrt(int e^2 dt / T)", &Metrics::rms_error_m, nullptr},
    RunMetric{"iae_m_s", "m·s", "IAE = int |e| dt", &Metrics::iae_m_s, nullptr},
    RunMetric{"itae_m_s2", "m·s²", "ITAE = int t |e| dt", &Metrics::itae_m_s2, nullptr},
    RunMetric{"saturation_time_fraction", "", "time with u outside [u_l, u_u], over T", &Metrics::saturation_time_fraction,
              nullptr},
    RunMetric{"saturation_entries", "", "transitions of u from inside its limits to outside", nullptr,
              &Metrics::saturation_entries},
    RunMetric{"duration_s", "s", "the run's length T", &Metrics::duration_s, nullptr},
    RunMetric{"samples", "", "the samples the metrics are accumulated over (every integration step)", nullptr,
              &Metrics::samples},
    RunMetric{"control_energy_m2_s", "m²·s", "int sat(u)^2 dt, on the spool the valve sees", &Metrics::control_energy_m2_s,
              nullptr, "control_energy"},
    RunMetric{"chattering_index", "", "L2[du]/L2[u] of sat(u) on the output grid, anti-aliased", &Metrics::chattering_index,
              nullptr, "chattering"},
};
// clang-format on

inline constexpr std::size_t kNumRunMetrics = kRunMetrics.size();

/// The index of `name` in kRunMetrics; kNumRunMetrics when none.
[[nodiscard]] constexpr std::size_t run_metric_index(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kNumRunMetrics; ++i) {
    if (kRunMetrics[i].name == name) return i;
  }
  return kNumRunMetrics;
}

/// The registered metric `name`, for a table's columns: a name not in the table does not
/// compile (consteval).
[[nodiscard]] consteval const RunMetric& run_metric(std::string_view name) {
  const std::size_t i = run_metric_index(name);
  if (i == kNumRunMetrics) throw std::logic_error("not a registered metric");
  return kRunMetrics[i];
}

}  // namespace ehs
