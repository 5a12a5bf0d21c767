// The trajectories besides the paper's sinusoid: values worked by hand, derivatives against
// finite differences, and the limits each promises.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/reference/reference.hpp"

namespace ehs {
namespace {

// Central differences of y, ẏ, ÿ against ẏ, ÿ, y⁽³⁾ at the given times.
template <class T>
void expect_consistent(const T& ref, std::initializer_list<double> times, double h, double tol1, double tol2,
                       double tol3) {
  for (const double t : times) {
    const auto m = ref.sample(t - h), p = ref.sample(t + h), c = ref.sample(t);
    EXPECT_NEAR((p.y_m - m.y_m) / (2 * h), c.dy_m_s, tol1) << "t = " << t;
    EXPECT_NEAR((p.dy_m_s - m.dy_m_s) / (2 * h), c.ddy_m_s2, tol2) << "t = " << t;
    EXPECT_NEAR((p.ddy_m_s2 - m.ddy_m_s2) / (2 * h), c.dddy_m_s3, tol3) << "t = " << t;
  }
}

TableParams table(std::vector<double> t_s, std::vector<double> y_m,
                  TableInterpolation how = TableInterpolation::pchip) {
  TableParams p;
  p.t_s = std::move(t_s);
  p.y_m = std::move(y_m);
  p.interpolation = how;
  return p;
}

TEST(MultiSine, ByHandAndDerivatives) {
  const MultiSine ms(MultiSineParams{0.02, {0.01, 0.002}, {0.5, 2.0}, {0.0, std::numbers::pi / 2}});
  // t = 0: 0.02 + 0.01·sin 0 + 0.002·sin(π/2) = 0.022; ẏ = 0.01·π·1 + 0.002·4π·cos(π/2) = 0.01π
  const auto s = ms.sample(0.0);
  EXPECT_NEAR(s.y_m, 0.022, 1e-15);
  EXPECT_NEAR(s.dy_m_s, 0.01 * std::numbers::pi, 1e-15);
  EXPECT_NEAR(ms.cycle_s(), 2.0, 1e-15);
  expect_consistent(ms, {0.1, 0.77, 3.3}, 1e-5, 1e-8, 1e-7, 1e-5);
  EXPECT_THROW(MultiSine(MultiSineParams{0.0, {0.01}, {0.5, 1.0}, {}}), std::invalid_argument);
  EXPECT_THROW(MultiSine(MultiSineParams{0.0, {0.01}, {0.0}, {}}), std::invalid_argument);
}

TEST(Chirp, InstantaneousFrequencyAndDerivatives) {
  const Chirp ch(ChirpParams{0.028, 0.01, 0.1, 2.1, 10.0, 0.0});
  // φ(t) = 2π(0.1 t + 0.1 t²) (k = 0.2 Hz/s); at t = 5: φ = 2π(0.5 + 2.5) = 6π → y = c
  EXPECT_NEAR(ch.sample(5.0).y_m, 0.028, 1e-14);
  // ẏ = a φ' cos φ with φ' = 2π(0.1 + 0.2·5) = 2.2π at φ = 6π: 0.01·2.2π
  EXPECT_NEAR(ch.sample(5.0).dy_m_s, 0.01 * 2.2 * std::numbers::pi, 1e-13);
  expect_consistent(ch, {0.3, 4.1, 9.2, 12.0}, 1e-6, 1e-7, 1e-5, 2e-3);
  // After the sweep: the end frequency, f₁ = 2.1 Hz, so the period is 1/2.1 s.
  EXPECT_NEAR(ch.sample(11.0).y_m, ch.sample(11.0 + 1.0 / 2.1).y_m, 1e-12);
  EXPECT_NEAR(ch.cycle_s(), 1.0 / 2.1, 1e-15);
}

TEST(SCurve, ReachesWaypointsWithinLimits) {
  const SCurveParams p{{0.01, 0.05, 0.02}, 1.0, 0.01, 0.05, 0.5};
  const SCurve sc(p);
  // Move 1: D = 0.04; v·j = 0.005 ≥ a² = 0.0025 → T_j = 0.1, T_a = 0.1 + 0.2 = 0.3;
  // D ≥ v T_a = 0.003 → T_v = (0.04 − 0.003)/0.01 = 3.7: duration 2·0.3 + 3.7 = 4.3 s.
  const auto d = sc.move_durations_s();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0], 4.3, 1e-12);
  // Move 2 (D = 0.03): T_v = (0.03 − 0.003)/0.01 = 2.7 → 3.3 s; it starts at 1 + 4.3 + 1 = 6.3 s.
  EXPECT_NEAR(d[1], 3.3, 1e-12);
  EXPECT_NEAR(sc.sample(0.5).y_m, 0.01, 1e-15);
  EXPECT_NEAR(sc.sample(5.3).y_m, 0.05, 1e-12);
  EXPECT_NEAR(sc.sample(6.0).y_m, 0.05, 1e-12);
  EXPECT_NEAR(sc.sample(9.6).y_m, 0.02, 1e-12);
  EXPECT_NEAR(sc.sample(20.0).y_m, 0.02, 1e-15);
  EXPECT_NEAR(sc.cycle_s(), 4.3, 1e-12);  // the last move (3.3 s) and the dwell before it
  double vmax = 0, amax = 0, jmax = 0;
  for (double t = 0.0; t < 12.0; t += 1e-3) {
    const auto s = sc.sample(t);
    vmax = std::max(vmax, std::abs(s.dy_m_s));
    amax = std::max(amax, std::abs(s.ddy_m_s2));
    jmax = std::max(jmax, std::abs(s.dddy_m_s3));
  }
  EXPECT_NEAR(vmax, 0.01, 1e-9);
  EXPECT_NEAR(amax, 0.05, 1e-9);
  EXPECT_NEAR(jmax, 0.5, 1e-12);
  expect_consistent(sc, {1.05, 1.15, 3.0, 5.25, 7.0, 8.5}, 1e-6, 1e-9, 1e-7, 1e-12 + 1e-6);
}

TEST(SCurve, ShortMovesLowerThePeakSpeed) {
  // D = 1e-4: far below 2a³/j² = 2·1.25e-4/0.25 = 1e-3 → a_max is not reached:
  // v' = (D √j / 2)^(2/3) = (1e-4·0.7071/2)^(2/3), T_j = √(v'/j), duration 4 T_j.
  const SCurve sc(SCurveParams{{0.0, 1e-4}, 0.0, 0.01, 0.05, 0.5});
  const double vp = std::pow(1e-4 * std::sqrt(0.5) / 2.0, 2.0 / 3.0);
  const double tj = std::sqrt(vp / 0.5);
  EXPECT_NEAR(sc.move_durations_s()[0], 4.0 * tj, 1e-12);
  EXPECT_NEAR(sc.sample(2.0 * tj).dy_m_s, vp, 1e-12);
  EXPECT_NEAR(sc.sample(4.0 * tj + 1e-9).y_m, 1e-4, 1e-12);
}

TEST(PrefilteredStep, ResponseByHandAndContinuity) {
  const PrefilteredStep st(PrefilteredStepParams{{0.01, 0.03}, 1.0, 10.0});
  // Before the step at t = 1: w₀ at rest.
  EXPECT_EQ(st.sample(0.999).y_m, 0.01);
  // τ = 0.1 s, x = ωτ = 1: S = 1 − e⁻¹(1 + 1 + 1/2 + 1/6) = 1 − 2.6667/e = 0.018988...
  const double s_by_hand = 1.0 - std::exp(-1.0) * (1.0 + 1.0 + 0.5 + 1.0 / 6.0);
  EXPECT_NEAR(st.sample(1.1).y_m, 0.01 + 0.02 * s_by_hand, 1e-15);
  // S' = ω e⁻ˣ x³/6 at x = 1: 10/(6e)
  EXPECT_NEAR(st.sample(1.1).dy_m_s, 0.02 * 10.0 / (6.0 * std::exp(1.0)), 1e-15);
  // y_d, ẏ_d, ÿ_d and y_d⁽³⁾ all continuous at the step: S, S', S'', S''' are 0 at x = 0.
  const auto after = st.sample(1.0 + 1e-9);
  EXPECT_NEAR(after.y_m, 0.01, 1e-12);
  EXPECT_NEAR(after.dy_m_s, 0.0, 1e-12);
  EXPECT_NEAR(after.dddy_m_s3, 0.0, 1e-3);
  EXPECT_NEAR(st.sample(5.0).y_m, 0.03, 1e-9);  // e⁻⁴⁰ is gone
  expect_consistent(st, {1.05, 1.3, 1.8}, 1e-6, 1e-9, 1e-6, 1e-3);
}

TEST(TableTrajectory, NaturalSplineByHand) {
  // (0, 0), (1, 1), (2, 0): M₁ = 6(−1 − 1)/(2·2) = −3; at t = 0.5 (a = b = ½):
  // S = ½·1 + (b³ − b)·M₁/6 = 0.5 + (−0.375)(−3)/6 = 0.6875; S'' = b M₁ = −1.5; S''' = M₁/1 = −3.
  const TableTrajectory tt(table({0.0, 1.0, 2.0}, {0.0, 1.0, 0.0}, TableInterpolation::cubic));
  const auto s = tt.sample(0.5);
  EXPECT_NEAR(s.y_m, 0.6875, 1e-15);
  EXPECT_NEAR(s.ddy_m_s2, -1.5, 1e-15);
  EXPECT_NEAR(s.dddy_m_s3, -3.0, 1e-15);
  EXPECT_NEAR(tt.sample(1.0).y_m, 1.0, 1e-15);
  EXPECT_EQ(tt.sample(-1.0).y_m, 0.0);
  EXPECT_EQ(tt.sample(3.0).dy_m_s, 0.0);
  expect_consistent(tt, {0.3, 0.8, 1.4}, 1e-6, 1e-8, 1e-7, 1e-6);
  for (const auto how : {TableInterpolation::pchip, TableInterpolation::cubic, TableInterpolation::linear}) {
    EXPECT_THROW(TableTrajectory(table({0.0, 0.0}, {1.0, 2.0}, how)), std::invalid_argument);
  }
}

TEST(TableTrajectory, ReproducesASampledCubicInTheInterior) {
  // A natural spline of y = t³ sampled every 0.01 s converges to it away from the ends
  // (the natural end condition S'' = 0 is wrong there, and its effect decays by ~3.7× per knot).
  TableParams p;
  p.interpolation = TableInterpolation::cubic;
  for (int k = 0; k <= 200; ++k) {
    p.t_s.push_back(0.01 * k);
    p.y_m.push_back(std::pow(0.01 * k, 3));
  }
  const TableTrajectory tt(p);
  const auto s = tt.sample(1.005);
  EXPECT_NEAR(s.y_m, std::pow(1.005, 3), 1e-9);
  EXPECT_NEAR(s.dy_m_s, 3 * 1.005 * 1.005, 1e-6);
  EXPECT_NEAR(s.ddy_m_s2, 6 * 1.005, 1e-4);
  EXPECT_NEAR(s.dddy_m_s3, 6.0, 1e-2);
}

TEST(TableTrajectory, PchipNeverOvershootsAMoveAndTheNaturalSplineDoes) {
  // A 20 → 30 mm move between two holds. The natural spline's M₁ = 0.02, M₂ = −0.02 (4M₁ + M₂
  // = 0.06, M₁ + 4M₂ = −0.06) bend it past both holds by 0.02/6 · 2/(3√3) = 1.28 mm; pchip's
  // slopes are 0 at every sample (each touches a flat interval), so the move is the smoothstep
  // 20 + 10 (3x² − 2x³) mm and stays inside [20, 30] mm.
  const std::vector<double> t{0.0, 1.0, 2.0, 3.0};
  const std::vector<double> y{0.020, 0.020, 0.030, 0.030};
  const TableTrajectory pchip(table(t, y));
  const TableTrajectory cubic(table(t, y, TableInterpolation::cubic));
  double pchip_min = 1.0, pchip_max = -1.0, cubic_min = 1.0, cubic_max = -1.0, previous = 0.0;
  bool monotone = true;
  for (int k = 0; k <= 30000; ++k) {
    const double tk = 1e-4 * k;
    const double yp = pchip.sample(tk).y_m;
    const double yc = cubic.sample(tk).y_m;
    pchip_min = std::min(pchip_min, yp);
    pchip_max = std::max(pchip_max, yp);
    cubic_min = std::min(cubic_min, yc);
    cubic_max = std::max(cubic_max, yc);
    monotone = monotone && (k == 0 || yp >= previous);
    previous = yp;
  }
  EXPECT_LE(pchip_max, 0.030);
  EXPECT_GE(pchip_min, 0.020);
  EXPECT_TRUE(monotone);
  EXPECT_NEAR(cubic_max, 0.030 + 0.02 / 6.0 * 2.0 / (3.0 * std::sqrt(3.0)), 1e-9);  // 31.28 mm
  EXPECT_NEAR(cubic_min, 0.020 - 0.02 / 6.0 * 2.0 / (3.0 * std::sqrt(3.0)), 1e-9);  // 18.72 mm
  // The smoothstep at mid-move: y = 25 mm, ẏ = 1.5 · 10 mm/s, ÿ = 0, y⁽³⁾ = −12 · 10 mm/s³.
  const auto mid = pchip.sample(1.5);
  EXPECT_NEAR(mid.y_m, 0.025, 1e-15);
  EXPECT_NEAR(mid.dy_m_s, 0.015, 1e-15);
  EXPECT_NEAR(mid.ddy_m_s2, 0.0, 1e-15);
  EXPECT_NEAR(mid.dddy_m_s3, -0.12, 1e-14);
}

TEST(TableTrajectory, PchipReproducesAStraightLine) {
  // Every secant is the line's slope, so every slope (harmonic means, end formula) is too and
  // the cubic terms vanish.
  const std::vector<double> t{0.0, 0.3, 1.0, 1.1, 2.5};
  std::vector<double> y;
  for (const double tk : t) y.push_back(0.01 + 0.004 * tk);
  const TableTrajectory line(table(t, y));
  for (double tk = 0.01; tk < 2.5; tk += 0.0137) {
    const auto s = line.sample(tk);
    EXPECT_NEAR(s.y_m, 0.01 + 0.004 * tk, 1e-17) << tk;
    EXPECT_NEAR(s.dy_m_s, 0.004, 1e-16) << tk;
    EXPECT_NEAR(s.ddy_m_s2, 0.0, 1e-14) << tk;
    EXPECT_NEAR(s.dddy_m_s3, 0.0, 1e-12) << tk;
  }
}

TEST(TableTrajectory, PchipSlopesByHand) {
  // Samples (0, 0), (1, 1), (3, 2): h = 1, 2; δ = 1, 1/2.
  //   interior: w₁ = 2h₁ + h₀ = 5, w₂ = h₁ + 2h₀ = 4, d₁ = (w₁ + w₂)/(w₁/δ₀ + w₂/δ₁) = 9/13;
  //   ends: d₀ = ((2h₀ + h₁)δ₀ − h₀δ₁)/(h₀ + h₁) = (4 − 1/2)/3 = 7/6 (same sign as δ₀, no clamp),
  //         d₂ = ((2h₁ + h₀)δ₁ − h₁δ₀)/(h₁ + h₀) = (5/2 − 2)/3 = 1/6.
  // On [0, 1]: c₂ = (3δ − 2d₀ − d₁)/h = 3 − 7/3 − 9/13 = −1/39, c₃ = (d₀ + d₁ − 2δ)/h² = −11/78, so
  // at x = 1/2: y = 7/12 − 1/156 − 11/624 = 349/624, ẏ = 7/6 − 1/39 − 11/104 = 323/312,
  // ÿ = 2c₂ + 3c₃ = −37/78, y⁽³⁾ = 6c₃ = −11/13.
  const TableTrajectory p(table({0.0, 1.0, 3.0}, {0.0, 1.0, 2.0}));
  const auto s = p.sample(0.5);
  EXPECT_NEAR(s.y_m, 349.0 / 624.0, 1e-15);
  EXPECT_NEAR(s.dy_m_s, 323.0 / 312.0, 1e-15);
  EXPECT_NEAR(s.ddy_m_s2, -37.0 / 78.0, 1e-14);
  EXPECT_NEAR(s.dddy_m_s3, -11.0 / 13.0, 1e-14);
  // The slopes at the samples, from either side where both exist.
  EXPECT_NEAR(p.sample(1e-12).dy_m_s, 7.0 / 6.0, 1e-9);
  EXPECT_NEAR(p.sample(1.0 - 1e-12).dy_m_s, 9.0 / 13.0, 1e-9);
  EXPECT_NEAR(p.sample(1.0).dy_m_s, 9.0 / 13.0, 1e-15);
  EXPECT_NEAR(p.sample(3.0 - 1e-12).dy_m_s, 1.0 / 6.0, 1e-9);
  // At the end samples themselves, the end pieces' slopes (the first and last instants of a
  // run); only outside the table the hold, with ẏ = 0.
  EXPECT_NEAR(p.sample(0.0).dy_m_s, 7.0 / 6.0, 1e-15);
  EXPECT_EQ(p.sample(0.0).y_m, 0.0);
  EXPECT_NEAR(p.sample(3.0).dy_m_s, 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(p.sample(3.0).y_m, 2.0, 1e-15);
  EXPECT_EQ(p.sample(-0.5).dy_m_s, 0.0);
  EXPECT_EQ(p.sample(3.5).dy_m_s, 0.0);
  EXPECT_EQ(p.sample(3.5).y_m, 2.0);
  // On [1, 3] at x = 1: c₂ = (3/2 − 18/13 − 1/6)/2 = −1/39, c₃ = (9/13 + 1/6 − 1)/4 = −11/312,
  // y = 1 + 9/13 − 1/39 − 11/312 = 509/312.
  EXPECT_NEAR(p.sample(2.0).y_m, 509.0 / 312.0, 1e-15);
  // The end formula's clamps: (0, 0), (1, 1), (2, 5) gives d₀ = (3 − 4)/2 < 0, against δ₀ = 1: 0;
  // (0, 0), (1, 1), (2, −4) gives d₀ = (3 + 5)/2 = 4 > 3δ₀ where δ changes sign: 3.
  EXPECT_NEAR(TableTrajectory(table({0.0, 1.0, 2.0}, {0.0, 1.0, 5.0})).sample(1e-12).dy_m_s, 0.0, 1e-9);
  EXPECT_NEAR(TableTrajectory(table({0.0, 1.0, 2.0}, {0.0, 1.0, -4.0})).sample(1e-12).dy_m_s, 3.0, 1e-9);
  // Two samples: the straight line.
  const auto two = TableTrajectory(table({0.0, 2.0}, {0.01, 0.03})).sample(0.5);
  EXPECT_NEAR(two.y_m, 0.015, 1e-17);
  EXPECT_NEAR(two.dy_m_s, 0.01, 1e-17);
  EXPECT_NEAR(two.ddy_m_s2, 0.0, 1e-15);
}

TEST(TableTrajectory, PchipMatchesSciPysPchipInterpolator) {
  // scipy.interpolate.PchipInterpolator(t, y) (SciPy 1.10) on an irregular table with a
  // local maximum, a dip and a flat end: y and ẏ at five times.
  const TableTrajectory p(table({0.0, 0.4, 1.0, 1.7, 2.5, 3.0}, {0.010, 0.012, 0.020, 0.019, 0.030, 0.030}));
  const struct {
    double t, y, dy;
  } scipy[] = {{0.2, 0.010730392156862745, 0.005318627450980392}, {0.7, 0.016529411764705883, 0.018235294117647058},
               {1.3, 0.019606413994169097, -0.0020991253644314888}, {2.1, 0.0245, 0.020624999999999998},
               {2.8, 0.03, 0.0}};
  for (const auto& r : scipy) {
    EXPECT_NEAR(p.sample(r.t).y_m, r.y, 1e-17) << r.t;
    EXPECT_NEAR(p.sample(r.t).dy_m_s, r.dy, 1e-16) << r.t;
  }
}

TEST(TableTrajectory, LinearIsExactAtMidpoints) {
  const TableTrajectory lin(table({0.0, 1.0, 3.0}, {0.01, 0.03, 0.02}, TableInterpolation::linear));
  const auto a = lin.sample(0.5);
  EXPECT_EQ(a.y_m, (0.01 + 0.03) / 2);  // the mean of the samples, bit for bit
  EXPECT_NEAR(a.dy_m_s, 0.02, 1e-17);
  EXPECT_EQ(a.ddy_m_s2, 0.0);
  EXPECT_EQ(a.dddy_m_s3, 0.0);
  const auto b = lin.sample(2.0);
  EXPECT_EQ(b.y_m, (0.03 + 0.02) / 2);
  EXPECT_NEAR(b.dy_m_s, -0.005, 1e-17);
  EXPECT_EQ(lin.sample(1.0).y_m, 0.03);
}

TEST(TableTrajectory, DerivativesAgreeWithFiniteDifferencesInEveryMode) {
  const std::vector<double> t{0.0, 0.4, 1.0, 1.7, 2.5, 3.0};
  const std::vector<double> y{0.010, 0.012, 0.020, 0.019, 0.030, 0.030};
  for (const auto how : {TableInterpolation::pchip, TableInterpolation::cubic, TableInterpolation::linear}) {
    SCOPED_TRACE(std::string(to_string(how)));
    const TableTrajectory tt(table(t, y, how));
    // Inside the intervals, where every mode is a polynomial.
    expect_consistent(tt, {0.2, 0.7, 1.3, 2.1, 2.8}, 1e-6, 1e-9, 1e-7, 1e-6);
    // ẏ_d is continuous at the samples in pchip and cubic, ÿ_d in cubic only.
    for (std::size_t k = 1; k + 1 < t.size(); ++k) {
      const auto before = tt.sample(t[k] - 1e-9);
      const auto after = tt.sample(t[k] + 1e-9);
      if (how != TableInterpolation::linear) {
        EXPECT_NEAR(before.dy_m_s, after.dy_m_s, 1e-8) << t[k];
      }
      if (how == TableInterpolation::cubic) {
        EXPECT_NEAR(before.ddy_m_s2, after.ddy_m_s2, 1e-7) << t[k];
      }
    }
  }
  EXPECT_EQ(parse_table_interpolation("linear"), TableInterpolation::linear);
  EXPECT_EQ(to_string(TableInterpolation::pchip), "pchip");
  EXPECT_THROW((void)parse_table_interpolation("spline"), std::invalid_argument);
}

TEST(TableTrajectory, ProblemsNameTheLineOfTheFile) {
  TableParams p;
  p.t_s = {0.0, 1.0, 2.0};
  p.y_m = {0.0, std::nan(""), 1.0};
  p.lines = {3, 4, 7};
  p.file = "r.csv";
  check::Problems problems;
  p.validate(problems);
  ASSERT_EQ(problems.items().size(), 1u);
  EXPECT_EQ(problems.items()[0].message(), "reference.file = \"r.csv\": line 4: y_d = nan must be finite");
  p.y_m[1] = 0.5;
  p.t_s[2] = std::numeric_limits<double>::infinity();
  check::Problems more;
  p.validate(more);
  ASSERT_EQ(more.items().size(), 1u);
  EXPECT_EQ(more.items()[0].message(), "reference.file = \"r.csv\": line 7: t = inf must be finite");
  // Samples not read from a file: their rows, counted from 1.
  p.lines.clear();
  p.file.clear();
  p.t_s = {0.0, 2.0, 1.0};
  try {
    p.validate();
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "reference.file = (samples): row 3: t = 1 is not after the previous row's t = 2 "
                                     "(row 2); times must strictly increase");
  }
}

TEST(Reference, DispatchCycleAndStroke) {
  ReferenceSpec spec;  // the paper's sinusoid: 3.5 … 52.5 mm
  const Reference paper(spec);
  EXPECT_NEAR(paper.sample(5.0).y_m, 52.5e-3, 1e-15);
  EXPECT_NEAR(paper.cycle_s(), 10.0, 1e-12);
  EXPECT_FALSE(leaves_stroke(paper, 40.0, 1e-3, 0.0, 0.058));
  spec.params_of<Sinusoid>().amplitude_m = 0.03;  // 28 ± 30 mm: below 0 at t = 0
  const auto exit = leaves_stroke(Reference(spec), 40.0, 1e-3, 0.0, 0.058);
  ASSERT_TRUE(exit);
  EXPECT_EQ(exit->t_s, 0.0);
  EXPECT_NEAR(exit->y_m, -2e-3, 1e-15);
  spec.type = ReferenceType::of<PrefilteredStep>();
  EXPECT_NEAR(Reference(spec).cycle_s(), spec.params_of<PrefilteredStep>().dwell_s, 1e-15);
  EXPECT_EQ(parse_reference_type("scurve"), ReferenceType::of<SCurve>());
  EXPECT_THROW((void)parse_reference_type("ramp"), std::invalid_argument);
}

}  // namespace
}  // namespace ehs
