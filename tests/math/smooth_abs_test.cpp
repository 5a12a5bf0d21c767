#include "ehs/core/math/smooth_abs.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace ehs {
namespace {

constexpr double kXi = 1e-6;  // the default ξ [(m/s)²], docs/design.md §3

TEST(SmoothAbs, IsZeroAtZero) { EXPECT_EQ(smooth_abs(0.0, kXi), 0.0); }

TEST(SmoothAbs, HandValues) {
  // r = 1e-3, ξ = 1e-6: √(1e-6 + 1e-6) − 1e-3 = 1e-3(√2 − 1) = 4.142135623730951e-4
  EXPECT_NEAR(smooth_abs(1e-3, kXi), 1e-3 * (std::sqrt(2.0) - 1.0), 1e-18);
  // r = 1e-6 ≪ √ξ: |r|_ξ ≈ r²/(2√ξ) = 1e-12/2e-3 = 5e-10. The naive √(r²+ξ) − √ξ loses
  // about half its digits here; the rearranged form keeps them.
  EXPECT_NEAR(smooth_abs(1e-6, kXi), 5e-10, 5e-10 * 1e-6);
  // even in r
  EXPECT_EQ(smooth_abs(-0.3, kXi), smooth_abs(0.3, kXi));
}

TEST(SmoothAbs, FiniteForHugeArguments) {
  // regression: r² overflowed to inf and inf/inf gave NaN for |r| ≳ 1.3e154
  EXPECT_DOUBLE_EQ(smooth_abs(1e200, kXi), 1e200);
  EXPECT_DOUBLE_EQ(smooth_abs(-1e300, kXi), 1e300);
}

TEST(SmoothAbs, LiesBetweenAbsMinusRootXiAndAbs) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> logr(-9.0, 1.0);
  for (double xi : {1e-10, 1e-6, 1e-3}) {
    for (int i = 0; i < 2000; ++i) {
      const double r = (i % 2 ? 1.0 : -1.0) * std::pow(10.0, logr(rng));
      const double v = smooth_abs(r, xi);
      EXPECT_LE(v, std::abs(r) * (1.0 + 1e-15)) << "r=" << r << " xi=" << xi;
      EXPECT_GE(v, std::abs(r) - std::sqrt(xi) - 1e-18) << "r=" << r << " xi=" << xi;
    }
  }
}

TEST(SmoothAbs, DerivativeIsContinuousAndMatchesFiniteDifferences) {
  // d|r|_ξ/dr = r/√(r² + ξ): continuous, 0 at r = 0, slopes ±1 far away.
  const auto deriv = [](double r) { return r / std::sqrt(r * r + kXi); };
  for (double r : {-1e-2, -1e-3, -1e-5, 0.0, 1e-5, 1e-3, 1e-2}) {
    const double h = 1e-9;  // central difference error ~ h² f''' ≪ 1e-6 here
    const double fd = (smooth_abs(r + h, kXi) - smooth_abs(r - h, kXi)) / (2 * h);
    EXPECT_NEAR(fd, deriv(r), 1e-6) << "r=" << r;
  }
  // Continuity at the origin: the one-sided slopes agree (both → 0), unlike |r|.
  const double h = 1e-10;
  const double right = (smooth_abs(h, kXi) - smooth_abs(0.0, kXi)) / h;
  const double left = (smooth_abs(0.0, kXi) - smooth_abs(-h, kXi)) / h;
  EXPECT_NEAR(right, left, 1e-6);
  EXPECT_NEAR(right, 0.0, 1e-6);
}

TEST(Sgn, ThreeValues) {
  EXPECT_EQ(sgn(-2.0), -1.0);
  EXPECT_EQ(sgn(0.0), 0.0);
  EXPECT_EQ(sgn(1e-300), 1.0);
}

}  // namespace
}  // namespace ehs
