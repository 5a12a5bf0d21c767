#pragma once
/// \file Tracking and saturation metrics, accumulated sample by sample so that memory does
/// not grow with the run. Integrals use the trapezoidal rule over the samples given (the
/// simulation feeds every integration step).
///
///   max |e|,   RMS e = √(∫e² dt / T),   IAE = ∫|e| dt,   ITAE = ∫ t|e| dt,
///   saturation time fraction = (time with u ∉ [u_l, u_u]) / T,
///   saturation entries = number of transitions from inside the limits to outside,
/// and for each window [t0, t1]: max |e| and RMS e over the samples with t0 ≤ t ≤ t1.

#include <cstddef>
#include <vector>

namespace ehs {

struct TimeWindow {
  double t0_s = 0.0;  ///< Window start [s].
  double t1_s = 0.0;  ///< Window end [s], > t0.
  friend bool operator==(const TimeWindow&, const TimeWindow&) = default;
};

struct WindowMetrics {
  double t0_s = 0.0;
  double t1_s = 0.0;
  double max_abs_error_m = 0.0;
  double rms_error_m = 0.0;
  std::size_t samples = 0;
};

struct Metrics {
  double max_abs_error_m = 0.0;
  double rms_error_m = 0.0;
  double iae_m_s = 0.0;
  double itae_m_s2 = 0.0;
  double saturation_time_fraction = 0.0;
  std::size_t saturation_entries = 0;
  double duration_s = 0.0;
  std::size_t samples = 0;
  std::vector<WindowMetrics> windows;
};

class MetricsAccumulator {
 public:
  /// Windows are fixed here; add() then never allocates.
  explicit MetricsAccumulator(std::vector<TimeWindow> windows = {});

  /// One sample: time t [s] (strictly increasing), error e [m], and whether u was outside
  /// its limits.
  void add(double t_s, double e_m, bool saturated) noexcept;

  [[nodiscard]] Metrics result() const;

 private:
  struct WindowAcc {
    TimeWindow w;
    double max_abs = 0.0;
    double int_e2 = 0.0;
    double t_first = 0.0;
    double t_last = 0.0;
    std::size_t n = 0;
  };
  std::vector<WindowAcc> windows_;
  std::size_t n_ = 0;
  double t_first_ = 0.0;
  double t_prev_ = 0.0;
  double e_prev_ = 0.0;
  bool sat_prev_ = false;
  double max_abs_ = 0.0;
  double int_e2_ = 0.0;
  double int_abs_ = 0.0;
  double int_t_abs_ = 0.0;
  double t_sat_ = 0.0;
  std::size_t entries_ = 0;
};

}  // namespace ehs
