#pragma once
/// \file Tracking and saturation metrics, accumulated sample by sample so that memory does
/// not grow with the run. Integrals use the trapezoidal rule over the samples given (the
/// simulation feeds every integration step).
///
///   max |e|,   RMS e = √(∫e² dt / T),   IAE = ∫|e| dt,   ITAE = ∫ t|e| dt,
///   saturation time fraction = (time with u ∉ [u_l, u_u]) / T,
///   saturation entries = number of transitions from inside the limits to outside,
///   control energy = ∫ sat(u)² dt, on the spool the valve actually sees,
///   chattering index = L2[Δū]/L2[ū] = √(Σ (ū_k − ū_{k−1})²) / √(Σ ū_k²) over the output
///     samples k (a fixed grid, Δt apart), of ū = sat(u) through the anti-aliasing filter
///     ω_a²/(s + ω_a)² with ω_a = π/Δt (its double pole at the output's Nyquist rate). The
///     filter runs on every integration step, exactly for sat(u) linear between two steps, so
///     switching faster than the output grid counts by its effect below ω_a and not by where
///     the samples happen to fall: without it the index moved with the integrator (0.006 to
///     0.029 on the paper's run) while the runs agreed to 0.1 µm RMS,
/// and for each window [t0, t1]: max |e| and RMS e over the samples with t0 ≤ t ≤ t1; the
/// final-cycle window (e_F = its max |e|) is one more, kept apart.

#include <cstddef>
#include <optional>
#include <vector>

#include "ehs/core/analysis/step_metrics.hpp"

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
  double control_energy_m2_s = 0.0;  ///< ∫ sat(u)² dt [m²·s]
  double chattering_index = 0.0;     ///< L2[Δū]/L2[ū] over the output samples [–]; 0 when u ≡ 0
  std::vector<WindowMetrics> windows;
  WindowMetrics final_cycle;         ///< e_F = final_cycle.max_abs_error_m (samples = 0: none)
  std::vector<MoveMetrics> moves;    ///< Step-response metrics per move (step, scurve); else none
};

/// The q-quantile (q in [0, 1]) of `values`, linear between order statistics (type 7 of
/// Hyndman & Fan, numpy's default); NaN for no values. The Monte Carlo summary's and the
/// tuner's percentiles.
[[nodiscard]] double percentile(std::vector<double> values, double q);

class MetricsAccumulator {
 public:
  /// Windows (and the final cycle, if any) are fixed here; add() then never allocates.
  /// `output_interval_s` > 0 sets the chattering index's filter (ω_a = π/Δt); 0: none (the
  /// output samples as they are).
  explicit MetricsAccumulator(std::vector<TimeWindow> windows = {}, std::optional<TimeWindow> final_cycle = {},
                              double output_interval_s = 0.0);

  /// One sample: time t [s] (strictly increasing), error e [m], the spool applied sat(u) [m],
  /// whether u was outside its limits, and whether t is an output time (chattering index).
  void add(double t_s, double e_m, double u_applied_m, bool saturated, bool at_output) noexcept;
  /// The same without the spool: energy and chattering stay 0.
  void add(double t_s, double e_m, bool saturated) noexcept { add(t_s, e_m, 0.0, saturated, false); }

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
  void add_to_window(WindowAcc& w, double t_s, double e_m, double a) const noexcept;
  std::vector<WindowAcc> windows_;
  std::optional<WindowAcc> final_;
  std::size_t n_ = 0;
  double u_prev_ = 0.0;
  double int_u2_ = 0.0;
  double out_u2_ = 0.0;   // Σ u_k² over output samples
  double out_du2_ = 0.0;  // Σ (u_k − u_{k−1})²
  double out_u_prev_ = 0.0;
  std::size_t out_n_ = 0;
  double omega_a_ = 0.0;   // the filter's double pole [rad/s]; 0: none
  double filt1_ = 0.0;     // its two first-order stages
  double filt2_ = 0.0;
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
