#pragma once
/// \file Step-response metrics per move of a step or S-curve reference, as MATLAB's
/// `stepinfo(y, t, yfinal, yinit)` gives them, with the move's commanded end as y_final and its
/// start as y_init. For a move of height D = to − from starting at t₀, with the progress
/// π(t) = (y(t) − from)/D (so direction does not matter):
///   rise time      t(π = 0.9) − t(π = 0.1), the first crossings of each level,
///   overshoot      100 · max(0, max π − 1) [%], and the peak y and its time,
///   settling time  the last entry into |y − to| ≤ band·|D|, minus t₀, when y stays inside to
///                  the end of the move (none otherwise); band = metrics.settling_band (2 %),
///   steady-state error  to − y at the move's last sample (the sign of e = y_d − y),
/// each move lasting until the next one starts, or the run ends. The samples are the run's
/// output samples (the rows of timeseries.csv, a fixed grid that does not depend on the
/// integrator), and crossing times are interpolated linearly between two of them.

#include <cstddef>
#include <limits>
#include <vector>

#include "ehs/core/reference/trajectory.hpp"

namespace ehs {

struct MoveMetrics {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double t_start_s = 0.0;                 ///< The move's start t₀ [s].
  double from_m = 0.0;                    ///< Position before the move [m].
  double to_m = 0.0;                      ///< Commanded end [m].
  double t_end_s = 0.0;                   ///< Its last sample [s] (next move's start, or the end).
  double rise_time_s = kNone;             ///< 10–90 % [s]; NaN: 90 % never reached.
  double overshoot_percent = 0.0;         ///< ≥ 0 [%] of |D|.
  double peak_m = 0.0;                    ///< y at the furthest progress [m].
  double peak_time_s = 0.0;               ///< Time of the peak after t₀ [s].
  double settling_time_s = kNone;         ///< After t₀ [s]; NaN: not inside the band at the end.
  double steady_state_error_m = 0.0;      ///< to − y(t_end) [m].
  std::size_t samples = 0;
};

/// The worst over moves, for one table row: the longest rise and settling times (NaN when any
/// move lacks one: a move that never rose or never settled is worse than any that did), the
/// largest overshoot and the largest |steady-state error|. All NaN for no moves.
struct WorstMove {
  double rise_time_s = MoveMetrics::kNone;
  double overshoot_percent = MoveMetrics::kNone;
  double settling_time_s = MoveMetrics::kNone;
  double abs_steady_state_error_m = MoveMetrics::kNone;
};
[[nodiscard]] WorstMove worst_move(const std::vector<MoveMetrics>& moves) noexcept;

class StepMetricsAccumulator {
 public:
  /// `moves` in time order; band: the settling band as a fraction of the move, in (0, 1).
  /// Every allocation happens here; add() never allocates.
  explicit StepMetricsAccumulator(std::vector<Move> moves = {}, double settling_band = 0.02);

  /// One output sample: time t [s] (increasing) and position y [m].
  void add(double t_s, double y_m) noexcept;

  /// The moves that received samples, in order.
  [[nodiscard]] std::vector<MoveMetrics> result() const;

 private:
  struct Acc {
    MoveMetrics m;
    double distance_m = 0.0;  // D
    double max_progress = -std::numeric_limits<double>::infinity();
    double t10 = MoveMetrics::kNone;
    double t90 = MoveMetrics::kNone;
    double settle_entry = MoveMetrics::kNone;  // the last entry into the band
    bool inside = false;
    double y_last = 0.0;
  };
  void add_to(Acc& a, double t_s, double y_m) const noexcept;

  std::vector<Acc> moves_;
  double band_ = 0.02;
  std::size_t current_ = 0;  // the move the next sample may belong to
  bool have_prev_ = false;
  double t_prev_ = 0.0;
  double y_prev_ = 0.0;
};

}  // namespace ehs
