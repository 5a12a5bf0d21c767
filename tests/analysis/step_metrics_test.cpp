#include "ehs/core/analysis/step_metrics.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/reference/prefiltered_step.hpp"
#include "ehs/core/reference/scurve.hpp"

namespace ehs {
namespace {

constexpr double kPi = std::numbers::pi;

// Feeds y(t) on [0, t_end] at step dt.
template <class F>
std::vector<MoveMetrics> feed(StepMetricsAccumulator acc, double t_end, double dt, F y) {
  const auto n = static_cast<std::size_t>(std::llround(t_end / dt));
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) * dt;
    acc.add(t, y(t));
  }
  return acc.result();
}

TEST(StepMetrics, FirstOrderLagByHand) {
  // A step of D = 40 mm at t0 = 1 s through 1/(τs + 1), τ = 0.1 s:
  //   π(t) = 1 − e^{−(t−t0)/τ}: π = 0.1 at τ ln(10/9), π = 0.9 at τ ln 10, so the rise time is
  //   τ ln 9 = 0.219722 s; |π − 1| = e^{−(t−t0)/τ} ≤ 0.02 from τ ln 50 = 0.391202 s on; no
  //   overshoot; at the end (t = 3 s) e_ss = D e^{−20} = 8.2e-11 m.
  const double tau = 0.1;
  const double D = 0.04;
  const auto y = [&](double t) { return t < 1.0 ? 0.01 : 0.01 + D * (1.0 - std::exp(-(t - 1.0) / tau)); };
  const auto m = feed(StepMetricsAccumulator({{1.0, 0.01, 0.05}}, 0.02), 3.0, 1e-4, y);
  ASSERT_EQ(m.size(), 1u);
  // Linear interpolation between samples 1e-4 s apart: error ≈ dt²·|π''|/(8|π'|) < 2e-8 s.
  EXPECT_NEAR(m[0].rise_time_s, tau * std::log(9.0), 1e-7);
  EXPECT_NEAR(m[0].settling_time_s, tau * std::log(50.0), 1e-7);
  EXPECT_EQ(m[0].overshoot_percent, 0.0);
  EXPECT_NEAR(m[0].steady_state_error_m, D * std::exp(-20.0), 1e-15);
  EXPECT_NEAR(m[0].t_end_s, 3.0, 1e-12);
  EXPECT_EQ(m[0].samples, 20001u);  // 1 s to 3 s at 1e-4 s
}

TEST(StepMetrics, UnderdampedSecondOrderByHand) {
  // A downward move (D = −20 mm) through ωn²/(s² + 2ζωn s + ωn²), ζ = 0.3, ωn = 20 rad/s:
  // overshoot = 100 e^{−ζπ/√(1−ζ²)} = 37.23 %, peak at π/ωd with ωd = ωn √(1−ζ²), and the peak
  // lies *below* the target (progress, not position, is what overshoots).
  const double zeta = 0.3;
  const double wn = 20.0;
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double phi = std::acos(zeta);
  const double from = 0.05;
  const double to = 0.03;
  const auto progress = [&](double s) {
    return 1.0 - std::exp(-zeta * wn * s) * std::sin(wd * s + phi) / std::sqrt(1.0 - zeta * zeta);
  };
  const auto y = [&](double t) { return t < 0.5 ? from : from + (to - from) * progress(t - 0.5); };
  const auto m = feed(StepMetricsAccumulator({{0.5, from, to}}, 0.05), 3.0, 1e-5, y);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0].overshoot_percent, 100.0 * std::exp(-zeta * kPi / std::sqrt(1.0 - zeta * zeta)), 1e-5);
  EXPECT_NEAR(m[0].peak_time_s, kPi / wd, 1e-5);
  EXPECT_LT(m[0].peak_m, to);
  // Settling into 5 %: the envelope e^{−ζωn s}/√(1−ζ²) bounds it from above, so the settling
  // time lies below s* = ln(1/(0.05√(1−ζ²)))/(ζωn) = 0.5070 s, and past the last peak of the
  // oscillation that still leaves the band (each extremum k at kπ/ωd has |π−1| = e^{−ζωn kπ/ωd}:
  // k = 2 gives 0.1386 > 0.05, k = 3 gives 0.0516 > 0.05, k = 4 gives 0.0192 < 0.05), so it
  // lies between the third extremum 3π/ωd = 0.4941 s and the fourth.
  EXPECT_GT(m[0].settling_time_s, 3.0 * kPi / wd);
  EXPECT_LT(m[0].settling_time_s, 4.0 * kPi / wd);
  // Rise: solved by bisection on the analytic response, independently of the sampling.
  const auto first_crossing = [&](double level) {
    double lo = 0.0;
    double hi = kPi / wd;  // π rises monotonically up to the first peak
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (progress(mid) < level ? lo : hi) = mid;
    }
    return lo;
  };
  EXPECT_NEAR(m[0].rise_time_s, first_crossing(0.9) - first_crossing(0.1), 1e-8);
}

TEST(StepMetrics, UnsettledAndUnrisenMovesSayNone) {
  // A ramp that reaches 50 % of the move when the run ends: no rise, no settling.
  const auto m = feed(StepMetricsAccumulator({{0.0, 0.0, 1.0}}, 0.02), 1.0, 1e-3, [](double t) { return 0.5 * t; });
  ASSERT_EQ(m.size(), 1u);
  EXPECT_TRUE(std::isnan(m[0].rise_time_s));
  EXPECT_TRUE(std::isnan(m[0].settling_time_s));
  EXPECT_NEAR(m[0].steady_state_error_m, 0.5, 1e-12);
  const WorstMove w = worst_move(m);
  EXPECT_TRUE(std::isnan(w.rise_time_s));
  EXPECT_NEAR(w.abs_steady_state_error_m, 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(worst_move({}).overshoot_percent));
}

TEST(StepMetrics, EachMoveEndsWhereTheNextStarts) {
  // y follows the commanded steps exactly: rise and settling are one sample interval's
  // interpolation (0 < t < dt), and each move's samples stop at the next one's start.
  const std::vector<Move> moves = {{1.0, 0.0, 1.0}, {2.0, 1.0, -1.0}};
  const auto y = [](double t) { return t < 1.0 ? 0.0 : t < 2.0 ? 1.0 : -1.0; };
  const auto m = feed(StepMetricsAccumulator(moves, 0.02), 3.0, 0.01, y);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].samples, 100u);  // t = 1.00 ... 1.99
  EXPECT_NEAR(m[0].t_end_s, 1.99, 1e-12);
  EXPECT_EQ(m[1].samples, 101u);  // t = 2.00 ... 3.00
  for (const auto& x : m) {
    EXPECT_NEAR(x.rise_time_s, 0.8 * 0.01, 1e-12);  // 10 % and 90 % of one interpolated jump
    EXPECT_GE(x.settling_time_s, 0.0);
    EXPECT_LE(x.settling_time_s, 0.01);
    EXPECT_EQ(x.steady_state_error_m, 0.0);
    EXPECT_EQ(x.overshoot_percent, 0.0);
  }
  // A move whose start the run never reaches is left out.
  EXPECT_EQ(feed(StepMetricsAccumulator(moves, 0.02), 1.5, 0.01, y).size(), 1u);
}

TEST(StepMetrics, ReferencesListTheirMoves) {
  // step: w = {10, 50, 50, 10} mm every 2 s: steps at 2 s (10→50) and 6 s (50→10); the
  // zero-height one at 4 s is not a move.
  PrefilteredStepParams sp;
  sp.waypoints_m = {0.01, 0.05, 0.05, 0.01};
  const auto steps = PrefilteredStep(sp).moves();
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_DOUBLE_EQ(steps[0].t_start_s, 2.0);
  EXPECT_DOUBLE_EQ(steps[1].t_start_s, 6.0);
  EXPECT_DOUBLE_EQ(steps[1].from_m, 0.05);
  EXPECT_DOUBLE_EQ(steps[1].to_m, 0.01);
  // scurve: default 10 → 50 → 10 mm, dwell 2 s; the second move starts after the first one's
  // duration and another dwell.
  const SCurve sc(SCurveParams{});
  const auto moves = sc.moves();
  const auto durations = sc.move_durations_s();
  ASSERT_EQ(moves.size(), 2u);
  EXPECT_DOUBLE_EQ(moves[0].t_start_s, 2.0);
  EXPECT_NEAR(moves[1].t_start_s, 2.0 + durations[0] + 2.0, 1e-12);
  EXPECT_NEAR(sc.sample(moves[1].t_start_s).y_m, 0.05, 1e-12);
}

}  // namespace
}  // namespace ehs
