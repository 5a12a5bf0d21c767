#include "ehs/freq/margins.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "ehs/freq/state_space.hpp"

namespace ehs::freq {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = 180.0 / std::numbers::pi;

std::complex<double> loop_at(const LinearModel& loop, double f_hz) { return loop_response(loop, {f_hz})[0]; }

// Bisection in log f on [a, b] for a sign change of g; 60 halvings.
double bisect(const std::function<double(double)>& g, double a, double b) {
  double ga = g(a);
  for (int i = 0; i < 60; ++i) {
    const double m = std::sqrt(a * b);
    const double gm = g(m);
    if ((gm < 0.0) == (ga < 0.0)) {
      a = m;
      ga = gm;
    } else {
      b = m;
    }
  }
  return std::sqrt(a * b);
}

// The largest value of h on [a, b] (one peak inside: the grid's neighbours bracket it) by a
// golden-section search in log f.
double golden_max(const std::function<double(double)>& h, double a, double b, double& f_at) {
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  double la = std::log(a), lb = std::log(b);
  double l1 = lb - r * (lb - la), l2 = la + r * (lb - la);
  double h1 = h(std::exp(l1)), h2 = h(std::exp(l2));
  for (int i = 0; i < 80; ++i) {
    if (h1 < h2) {
      la = l1;
      l1 = l2;
      h1 = h2;
      l2 = la + r * (lb - la);
      h2 = h(std::exp(l2));
    } else {
      lb = l2;
      l2 = l1;
      h2 = h1;
      l1 = lb - r * (lb - la);
      h1 = h(std::exp(l1));
    }
  }
  f_at = std::exp(0.5 * (la + lb));
  return h(f_at);
}

// The peak of h over the grid, refined between the largest point's neighbours.
double refined_peak(const std::function<double(double)>& h, const std::vector<double>& f, const std::vector<double>& v,
                    double& f_at) {
  const auto it = std::max_element(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(it - v.begin());
  f_at = f[i];
  if (i == 0 || i + 1 == f.size()) return *it;  // at the band's edge: the peak may lie beyond it
  double f_ref = f[i];
  const double peak = golden_max(h, f[i - 1], f[i + 1], f_ref);
  if (peak >= *it) {
    f_at = f_ref;
    return peak;
  }
  return *it;
}

// (−180°, 180°]
double wrap_deg(double d) {
  d = std::fmod(d + 180.0, 360.0);
  if (d <= 0.0) d += 360.0;
  return d - 180.0;
}

}  // namespace

std::vector<std::complex<double>> loop_response(const LinearModel& loop, const std::vector<double>& f_hz) {
  std::vector<std::complex<double>> g = frequency_response(loop, f_hz);
  for (auto& v : g) v = -v;
  return g;
}

LoopMargins loop_margins(const LinearModel& loop, double f_min_hz, double f_max_hz, double plant_fastest_rad_s,
                         double sample_time_s) {
  LoopMargins m;
  const std::vector<double> f = log_grid(f_min_hz, f_max_hz, 100);
  const std::vector<std::complex<double>> l = loop_response(loop, f);

  // A loop that passes nothing (the plant's B is 0: a saturated spool, dsat/du = 0) has no
  // margin at all, not an infinite one.
  double largest_l = 0.0;
  for (const auto& v : l) largest_l = std::max(largest_l, std::abs(v));
  if (largest_l == 0.0) {
    m.gain_margin_db = m.gain_margin_f_hz = m.phase_margin_deg = m.phase_margin_f_hz = kNan;
    m.disk_alpha = m.disk_gain_low_db = m.disk_gain_high_db = m.disk_phase_deg = m.disk_f_hz = kNan;
    m.peak_sensitivity = m.peak_complementary = 1.0;
    m.peak_sensitivity_f_hz = m.peak_complementary_f_hz = kNan;
    m.open_loop_unstable_poles = unstable_count(poles(loop));
    m.closed_loop_unstable_poles = m.open_loop_unstable_poles;
    m.closed_loop_stable = m.closed_loop_unstable_poles == 0;
    m.notes.push_back("L(jw) is 0 at every frequency: the plant gets nothing of the law's u at this point (a spool "
                      "at its limit has dsat/du = 0), so the loop is open and no margin is defined");
    return m;
  }

  // Stability, from the eigenvalues of the open loop and of A + B C.
  m.open_loop_unstable_poles = unstable_count(poles(loop));
  LinearModel closed = loop;
  const std::size_t n = loop.n();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < n; ++k) closed.a[i * n + k] += loop.b[i] * loop.c[k];
  }
  m.closed_loop_unstable_poles = unstable_count(poles(closed));
  m.closed_loop_stable = m.closed_loop_unstable_poles == 0;

  // Gain crossovers: log|L| changes sign.
  const auto log_mag = [&](double fr) { return std::log(std::abs(loop_at(loop, fr))); };
  m.phase_margin_deg = kInf;
  m.phase_margin_f_hz = kNan;
  for (std::size_t i = 0; i + 1 < f.size(); ++i) {
    const double a = std::log(std::abs(l[i])), b = std::log(std::abs(l[i + 1]));
    if ((a < 0.0) == (b < 0.0)) continue;
    const double fc = bisect(log_mag, f[i], f[i + 1]);
    m.gain_crossovers_hz.push_back(fc);
    const double pm = wrap_deg(std::arg(loop_at(loop, fc)) * kDeg + 180.0);
    if (std::abs(pm) < std::abs(m.phase_margin_deg)) {
      m.phase_margin_deg = pm;
      m.phase_margin_f_hz = fc;
    }
  }
  // Phase crossovers: Im L changes sign where Re L < 0.
  const auto imag = [&](double fr) { return loop_at(loop, fr).imag(); };
  m.gain_margin_db = kInf;
  m.gain_margin_f_hz = kNan;
  for (std::size_t i = 0; i + 1 < f.size(); ++i) {
    if ((l[i].imag() < 0.0) == (l[i + 1].imag() < 0.0)) continue;
    const double fp = bisect(imag, f[i], f[i + 1]);
    const std::complex<double> at = loop_at(loop, fp);
    if (!(at.real() < 0.0)) continue;  // the positive real axis
    m.phase_crossovers_hz.push_back(fp);
    const double gm = -20.0 * std::log10(std::abs(at));
    if (std::abs(gm) < std::abs(m.gain_margin_db)) {
      m.gain_margin_db = gm;
      m.gain_margin_f_hz = fp;
    }
  }

  // Peaks of S, T and S − T.
  const auto s_mag = [&](double fr) { return 1.0 / std::abs(1.0 + loop_at(loop, fr)); };
  const auto t_mag = [&](double fr) {
    const auto v = loop_at(loop, fr);
    return std::abs(v / (1.0 + v));
  };
  const auto st_mag = [&](double fr) {
    const auto v = loop_at(loop, fr);
    return std::abs((1.0 - v) / (1.0 + v));
  };
  std::vector<double> sv(f.size()), tv(f.size()), dv(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    sv[i] = 1.0 / std::abs(1.0 + l[i]);
    tv[i] = std::abs(l[i] / (1.0 + l[i]));
    dv[i] = std::abs((1.0 - l[i]) / (1.0 + l[i]));
  }
  m.peak_sensitivity = refined_peak(s_mag, f, sv, m.peak_sensitivity_f_hz);
  m.peak_complementary = refined_peak(t_mag, f, tv, m.peak_complementary_f_hz);
  const double st = refined_peak(st_mag, f, dv, m.disk_f_hz);
  // An unstable closed loop has no disk margin (no size of disk keeps it stable).
  m.disk_alpha = m.closed_loop_stable ? 2.0 / st : 0.0;
  const double half = m.disk_alpha / 2.0;
  m.disk_gain_low_db = half >= 1.0 ? -kInf : 20.0 * std::log10((1.0 - half) / (1.0 + half));
  m.disk_gain_high_db = half >= 1.0 ? kInf : 20.0 * std::log10((1.0 + half) / (1.0 - half));
  m.disk_phase_deg = 2.0 * std::atan(half) * kDeg;

  // What the numbers mean here.
  if (!m.closed_loop_stable) {
    m.notes.push_back(fmt::format(
        "the closed loop is unstable at this point ({} eigenvalue(s) of A + BC in the right half-plane): its disk "
        "margin is 0, and the gain and phase margins measure how far the loop is past the boundary, not a reserve",
        m.closed_loop_unstable_poles));
  }
  if (m.open_loop_unstable_poles > 0) {
    m.notes.push_back(fmt::format("the open loop has {} unstable pole(s): by Nyquist's criterion L(jw) must encircle "
                                  "-1 that many times counter-clockwise, and the gain and phase margins alone do not "
                                  "say whether it does",
                                  m.open_loop_unstable_poles));
  }
  const double fastest_hz = plant_fastest_rad_s / (2.0 * std::numbers::pi);
  if (std::isfinite(m.phase_margin_f_hz) && plant_fastest_rad_s > 0.0 && m.phase_margin_f_hz > 10.0 * fastest_hz) {
    m.notes.push_back(fmt::format(
        "the gain crossover at {:.4g} Hz is more than 10 times the plant's fastest mode ({:.4g} Hz): it is the law's "
        "boundary-layer gain (a relay linearised inside its layer), which no spool or sampled controller realises; "
        "the margins there describe that artefact, not the physical loop",
        m.phase_margin_f_hz, fastest_hz));
  }
  if (sample_time_s > 0.0 && std::isfinite(m.phase_margin_f_hz)) {
    const double lag = 2.0 * std::numbers::pi * m.phase_margin_f_hz * sample_time_s / 2.0 * kDeg;
    m.notes.push_back(fmt::format("sampled at T_s = {} s, the zero-order hold's half-period delay takes {:.3g} deg of "
                                  "phase at the {:.4g} Hz crossover (continuous margins: the sampled loop has less)",
                                  sample_time_s, lag, m.phase_margin_f_hz));
  }
  if (m.closed_loop_stable && (m.gain_margin_db < 0.0 || m.phase_margin_deg < 0.0)) {
    m.notes.push_back(
        "the loop is stable with a negative margin: it is conditionally stable, and a gain decrease (a negative gain "
        "margin) or a phase lead (a negative phase margin) of that size destabilises it");
  }
  if (m.gain_crossovers_hz.empty()) {
    const double high = std::abs(l.back());
    m.notes.push_back(
        high > 1.0
            ? fmt::format("|L| stays above 1 over the whole band [{}, {}] Hz (|L| = {:.3g} at its top): no gain "
                          "crossover, so no phase margin{}; a law whose relays are linearised inside their boundary "
                          "layers has this loop gain, and the loop's robustness is then the relay's, which a linear "
                          "margin does not measure",
                          f_min_hz, f_max_hz, high,
                          std::isfinite(m.gain_margin_db) ? "" : " and no gain margin either")
            : fmt::format("|L| stays below 1 over the whole band [{}, {}] Hz: no gain crossover", f_min_hz, f_max_hz));
  }
  const auto at_edge = [&](double f_at) { return f_at <= f[0] * 1.0001 || f_at >= f.back() * 0.9999; };
  if (at_edge(m.peak_sensitivity_f_hz) || at_edge(m.disk_f_hz)) {
    m.notes.push_back(fmt::format("the peak of |S| or of |S - T| lies at the band's edge ({:.4g} Hz): it may lie "
                                  "beyond it, so widen --f-min/--f-max before reading M_S or the disk margin",
                                  at_edge(m.peak_sensitivity_f_hz) ? m.peak_sensitivity_f_hz : m.disk_f_hz));
  }
  return m;
}

}  // namespace ehs::freq
