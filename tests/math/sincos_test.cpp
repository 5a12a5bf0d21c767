#include "ehs/core/math/sincos.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace ehs {
namespace {

// Distance in units in the last place of `want` (the libm value, itself within 1 ulp).
double ulps(double got, double want) {
  if (got == want) return 0.0;
  const double a = std::abs(want);
  const double ulp = std::nextafter(a, std::numeric_limits<double>::infinity()) - a;
  return std::abs(got - want) / ulp;
}

TEST(SinCos, WithinTwoUlpOfLibmOverTheFastRange) {
  // 1e6 seeded angles over four ranges up to the reduction limit; the worst error measured
  // when this was written: 1 ulp below |x| = 60 rad, 2 ulp above, absolute ≤ 1.2e-16.
  std::mt19937_64 rng(20261215);
  for (const double lim : {1.0, 60.0, 1e4, kSinCosFastLimit}) {
    std::uniform_real_distribution<double> dist(-lim, lim);
    double worst_sin = 0.0, worst_cos = 0.0;
    for (int i = 0; i < 250000; ++i) {
      const double x = dist(rng);
      const SinCos sc = sin_cos(x);
      worst_sin = std::max(worst_sin, ulps(sc.sin, std::sin(x)));
      worst_cos = std::max(worst_cos, ulps(sc.cos, std::cos(x)));
      ASSERT_LE(std::abs(sc.sin - std::sin(x)), 2.3e-16) << "x = " << x;
      ASSERT_LE(std::abs(sc.cos - std::cos(x)), 2.3e-16) << "x = " << x;
    }
    EXPECT_LE(worst_sin, 2.0) << "|x| <= " << lim;
    EXPECT_LE(worst_cos, 2.0) << "|x| <= " << lim;
  }
}

TEST(SinCos, QuadrantsAndSpecialAngles) {
  // sin 0 = 0 and cos 0 = 1 exactly; at ±π/2, π the quadrant logic must pick the right
  // signs: sin(π/2) = 1, cos(π) = −1, sin(−π/2) = −1 (to 1 ulp; π is not a double).
  EXPECT_EQ(sin_cos(0.0).sin, 0.0);
  EXPECT_EQ(sin_cos(0.0).cos, 1.0);
  const double pi = 3.141592653589793;
  EXPECT_NEAR(sin_cos(pi / 2).sin, 1.0, 2.3e-16);
  EXPECT_NEAR(sin_cos(pi / 2).cos, std::cos(pi / 2), 1e-30);  // 6.1e-17, not 0
  EXPECT_NEAR(sin_cos(pi).cos, -1.0, 2.3e-16);
  EXPECT_NEAR(sin_cos(-pi / 2).sin, -1.0, 2.3e-16);
  EXPECT_NEAR(sin_cos(3 * pi / 2).cos, std::cos(3 * pi / 2), 1e-30);
  // Near the ends of each quadrant's interval, |r| ≈ π/4, where cos r needs its compensation.
  for (int q = -8; q <= 8; ++q) {
    for (const double d : {-0.785398, -0.785, 0.785, 0.785398}) {
      const double x = q * pi / 2 + d;
      EXPECT_LE(ulps(sin_cos(x).sin, std::sin(x)), 2.0) << x;
      EXPECT_LE(ulps(sin_cos(x).cos, std::cos(x)), 2.0) << x;
    }
  }
}

TEST(SinCos, BeyondTheLimitAndNonFiniteFallBackToLibm) {
  for (const double x : {1e6, -3.3e7, 1e300}) {
    EXPECT_EQ(sin_cos(x).sin, std::sin(x)) << x;
    EXPECT_EQ(sin_cos(x).cos, std::cos(x)) << x;
  }
  EXPECT_TRUE(std::isnan(sin_cos(std::numeric_limits<double>::infinity()).sin));
  EXPECT_TRUE(std::isnan(sin_cos(std::numeric_limits<double>::quiet_NaN()).cos));
}

}  // namespace
}  // namespace ehs
