#include "ehs/core/analysis/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace ehs {

namespace {
// Window edges are compared with a tolerance, since sample times are n·dt in floating point.
constexpr double kEdgeTolS = 1e-9;
}  // namespace

MetricsAccumulator::MetricsAccumulator(std::vector<TimeWindow> windows, std::optional<TimeWindow> final_cycle,
                                       double output_interval_s)
    : omega_a_(output_interval_s > 0.0 ? std::numbers::pi / output_interval_s : 0.0) {
  windows_.reserve(windows.size());
  for (const auto& w : windows) windows_.push_back(WindowAcc{w});
  if (final_cycle) final_ = WindowAcc{*final_cycle};
}

void MetricsAccumulator::add_to_window(WindowAcc& w, double t_s, double e_m, double a) const noexcept {
  if (t_s < w.w.t0_s - kEdgeTolS || t_s > w.w.t1_s + kEdgeTolS) return;
  w.max_abs = std::max(w.max_abs, a);
  if (w.n == 0) {
    w.t_first = t_s;
  } else {
    w.int_e2 += 0.5 * (t_s - t_prev_) * (e_prev_ * e_prev_ + e_m * e_m);
  }
  w.t_last = t_s;
  ++w.n;
}

void MetricsAccumulator::add(double t_s, double e_m, double u_applied_m, bool saturated, bool at_output) noexcept {
  const double a = std::abs(e_m);
  max_abs_ = std::max(max_abs_, a);
  if (n_ == 0) {
    t_first_ = t_s;
    if (saturated) ++entries_;
    filt1_ = filt2_ = u_applied_m;  // the filter starts at rest on the first spool value
  } else {
    const double h = t_s - t_prev_;
    const double a_prev = std::abs(e_prev_);
    int_e2_ += 0.5 * h * (e_prev_ * e_prev_ + e_m * e_m);
    int_abs_ += 0.5 * h * (a_prev + a);
    int_t_abs_ += 0.5 * h * (t_prev_ * a_prev + t_s * a);
    t_sat_ += 0.5 * h * ((sat_prev_ ? 1.0 : 0.0) + (saturated ? 1.0 : 0.0));
    int_u2_ += 0.5 * h * (u_prev_ * u_prev_ + u_applied_m * u_applied_m);
    if (saturated && !sat_prev_) ++entries_;
    if (omega_a_ > 0.0 && h > 0.0) {
      // x₁' = ω(u − x₁), x₂' = ω(x₁ − x₂) over one step with u = u₀ + s τ: the ramp's
      // particular solution x₁ = u − s/ω, x₂ = u − 2s/ω, plus the homogeneous part
      // e^{Aτ} = e^{−ωτ} [[1, 0], [ωτ, 1]] acting on the deviation from it at τ = 0.
      const double w = omega_a_;
      const double s = (u_applied_m - u_prev_) / h;
      const double d1 = filt1_ - (u_prev_ - s / w);
      const double d2 = filt2_ - (u_prev_ - 2.0 * s / w);
      const double decay = std::exp(-w * h);
      filt1_ = u_applied_m - s / w + decay * d1;
      filt2_ = u_applied_m - 2.0 * s / w + decay * (w * h * d1 + d2);
    }
  }
  if (at_output) {
    const double u = omega_a_ > 0.0 ? filt2_ : u_applied_m;
    out_u2_ += u * u;
    if (out_n_ > 0) out_du2_ += (u - out_u_prev_) * (u - out_u_prev_);
    out_u_prev_ = u;
    ++out_n_;
  }
  for (auto& w : windows_) add_to_window(w, t_s, e_m, a);
  if (final_) add_to_window(*final_, t_s, e_m, a);
  ++n_;
  t_prev_ = t_s;
  e_prev_ = e_m;
  u_prev_ = u_applied_m;
  sat_prev_ = saturated;
}

Metrics MetricsAccumulator::result() const {
  Metrics m;
  m.samples = n_;
  m.max_abs_error_m = max_abs_;
  m.iae_m_s = int_abs_;
  m.itae_m_s2 = int_t_abs_;
  m.saturation_entries = entries_;
  const double span = n_ > 1 ? t_prev_ - t_first_ : 0.0;
  m.duration_s = span;
  if (span > 0.0) {
    m.rms_error_m = std::sqrt(int_e2_ / span);
    m.saturation_time_fraction = t_sat_ / span;
  } else if (n_ == 1) {
    m.rms_error_m = std::abs(e_prev_);
    m.saturation_time_fraction = sat_prev_ ? 1.0 : 0.0;
  }
  m.control_energy_m2_s = int_u2_;
  m.chattering_index = out_u2_ > 0.0 ? std::sqrt(out_du2_ / out_u2_) : 0.0;
  auto window = [](const WindowAcc& w) {
    WindowMetrics wm{w.w.t0_s, w.w.t1_s, w.max_abs, 0.0, w.n};
    const double ws = w.t_last - w.t_first;
    wm.rms_error_m = ws > 0.0 ? std::sqrt(w.int_e2 / ws) : w.max_abs;
    return wm;
  };
  m.windows.reserve(windows_.size());
  for (const auto& w : windows_) m.windows.push_back(window(w));
  if (final_) m.final_cycle = window(*final_);
  return m;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace ehs
