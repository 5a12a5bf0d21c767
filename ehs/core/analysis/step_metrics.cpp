#include "ehs/core/analysis/step_metrics.hpp"

#include <cmath>

namespace ehs {

StepMetricsAccumulator::StepMetricsAccumulator(std::vector<Move> moves, double settling_band) : band_(settling_band) {
  moves_.reserve(moves.size());
  for (const auto& mv : moves) {
    Acc a;
    a.m.t_start_s = mv.t_start_s;
    a.m.from_m = mv.from_m;
    a.m.to_m = mv.to_m;
    a.m.peak_m = mv.from_m;
    a.distance_m = mv.to_m - mv.from_m;
    moves_.push_back(a);
  }
}

void StepMetricsAccumulator::add(double t_s, double y_m) noexcept {
  // The move in force at t: the last whose start is ≤ t.
  while (current_ + 1 < moves_.size() && t_s >= moves_[current_ + 1].m.t_start_s) ++current_;
  if (!moves_.empty() && t_s >= moves_[current_].m.t_start_s) add_to(moves_[current_], t_s, y_m);
  have_prev_ = true;
  t_prev_ = t_s;
  y_prev_ = y_m;
}

void StepMetricsAccumulator::add_to(Acc& a, double t_s, double y_m) const noexcept {
  const double d = a.distance_m;
  const double p = (y_m - a.m.from_m) / d;
  // The previous sample (possibly the last of the previous move: y is continuous) gives the
  // interpolated crossing times; the first sample of the run has none before it.
  const bool prev = have_prev_;
  const double p_prev = prev ? (y_prev_ - a.m.from_m) / d : p;
  const auto crossing = [&](double level) {
    if (!prev || p == p_prev) return t_s;
    const double f = (level - p_prev) / (p - p_prev);
    return t_prev_ + std::fmin(1.0, std::fmax(0.0, f)) * (t_s - t_prev_);
  };
  if (std::isnan(a.t10) && p >= 0.1) a.t10 = crossing(0.1);
  if (std::isnan(a.t90) && p >= 0.9) a.t90 = crossing(0.9);
  if (p > a.max_progress) {
    a.max_progress = p;
    a.m.peak_m = y_m;
    a.m.peak_time_s = t_s - a.m.t_start_s;
  }
  // Settling: |y − to| ≤ band·|D|, i.e. |π − 1| ≤ band.
  const bool inside = std::fabs(p - 1.0) <= band_;
  if (inside && !a.inside) {
    double entry = t_s;
    if (prev && a.m.samples > 0) {
      const double g0 = std::fabs(p_prev - 1.0) - band_;  // > 0: outside
      const double g1 = std::fabs(p - 1.0) - band_;       // ≤ 0: inside
      if (g0 > g1) entry = t_prev_ + (g0 / (g0 - g1)) * (t_s - t_prev_);
    }
    a.settle_entry = entry;
  }
  a.inside = inside;
  a.y_last = y_m;
  a.m.t_end_s = t_s;
  ++a.m.samples;
}

WorstMove worst_move(const std::vector<MoveMetrics>& moves) noexcept {
  WorstMove w;
  if (moves.empty()) return w;
  w.rise_time_s = w.overshoot_percent = w.settling_time_s = w.abs_steady_state_error_m = 0.0;
  for (const auto& m : moves) {
    // NaN propagates through fmax only when both are NaN: a missing time is carried explicitly.
    w.rise_time_s = std::isnan(m.rise_time_s) || std::isnan(w.rise_time_s) ? MoveMetrics::kNone
                                                                           : std::fmax(w.rise_time_s, m.rise_time_s);
    w.settling_time_s = std::isnan(m.settling_time_s) || std::isnan(w.settling_time_s)
                            ? MoveMetrics::kNone
                            : std::fmax(w.settling_time_s, m.settling_time_s);
    w.overshoot_percent = std::fmax(w.overshoot_percent, m.overshoot_percent);
    w.abs_steady_state_error_m = std::fmax(w.abs_steady_state_error_m, std::fabs(m.steady_state_error_m));
  }
  return w;
}

std::vector<MoveMetrics> StepMetricsAccumulator::result() const {
  std::vector<MoveMetrics> out;
  for (const auto& a : moves_) {
    if (a.m.samples == 0) continue;
    MoveMetrics m = a.m;
    if (!std::isnan(a.t10) && !std::isnan(a.t90)) m.rise_time_s = a.t90 - a.t10;
    m.overshoot_percent = 100.0 * std::fmax(0.0, a.max_progress - 1.0);
    m.settling_time_s = a.inside ? std::fmax(0.0, a.settle_entry - m.t_start_s) : MoveMetrics::kNone;
    m.steady_state_error_m = m.to_m - a.y_last;
    out.push_back(m);
  }
  return out;
}

}  // namespace ehs
