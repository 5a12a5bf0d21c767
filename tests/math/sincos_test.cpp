#include "ehs/core/math/sincos.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <utility>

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

// The bound sincos.hpp states: |error| ≤ max(2 ulp of the libm result, 1.1e-25), with the
// absolute error ≤ 1.2e-16 everywhere. The ulp part holds where |result| ≥ 1e-9; near the
// zeros of sin and cos at multiples of π/2 the result is tiny and only the absolute part holds.
constexpr double kAbsoluteBound = 1.2e-16;
constexpr double kNearZeroBound = 1.1e-25;

double ulp_of(double want) {
  const double a = std::abs(want);
  return std::nextafter(a, std::numeric_limits<double>::infinity()) - a;
}

/// sin_cos(x) against libm within the stated bound; returns the larger absolute error.
double expect_within_bound(double x) {
  const SinCos sc = sin_cos(x);
  double worst = 0.0;
  for (const auto& [got, want] : {std::pair{sc.sin, std::sin(x)}, std::pair{sc.cos, std::cos(x)}}) {
    const double err = std::abs(got - want);
    EXPECT_LE(err, kAbsoluteBound) << "x = " << x;
    EXPECT_LE(err, std::max(2.0 * ulp_of(want), kNearZeroBound)) << "x = " << x << ", result " << want;
    worst = std::max(worst, err);
  }
  return worst;
}

TEST(SinCos, WithinTwoUlpOfLibmOverTheFastRange) {
  // 1e6 seeded angles over four ranges up to the reduction limit; the worst error measured
  // when this was written: 1 ulp below |x| = 60 rad, 2 ulp above, absolute ≤ 1.2e-16. (None of
  // these seeded angles comes within 1e-9 of a zero of sin or cos, so 2 ulp holds for all.)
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

// Near the zeros, where the ulp of the result is tiny, the error is the reduction's, and absolute:
// at x = 29π (the double nearest it) sin x = −1.24e-18 and the error 4.9e-30 is 2.6e4 ulp; at
// x = 321307.9594422229 (k = 204551) cos x = −4.4e-17 and the error 1.7e-26 is 2.8e6 ulp.
TEST(SinCos, NearTheZerosTheErrorIsAbsolute) {
  const double pi = 3.141592653589793;
  const double x29 = 29 * pi;
  EXPECT_LT(std::abs(std::sin(x29)), 1e-17);
  EXPECT_LE(std::abs(sin_cos(x29).sin - std::sin(x29)), 1e-29);
  EXPECT_GT(ulps(sin_cos(x29).sin, std::sin(x29)), 1e4);  // why the bound is not in ulp here
  const double x = 321307.9594422229;
  EXPECT_LT(std::abs(std::cos(x)), 1e-16);
  EXPECT_LE(std::abs(sin_cos(x).cos - std::cos(x)), 2e-26);
  EXPECT_GT(ulps(sin_cos(x).cos, std::cos(x)), 1e6);
  for (const double y : {x29, -x29, x, -x}) expect_within_bound(y);

  // The doubles nearest k·π/2 (every 37th k over the whole fast range, |k| < 2^19) and their
  // neighbours 1 and 3 ulp away: at most 5.2e-26 measured, 1.03e-25 within 1e-9 of
  // a zero (x near the limit, where an ulp of x moves the result by 1e-10).
  double worst = 0.0;
  for (long k = -524287; k <= 524287; k += 37) {
    const double x0 = static_cast<double>(static_cast<long double>(k) * 1.57079632679489661923132169163975144L);
    const double lo = std::nextafter(x0, -HUGE_VAL), hi = std::nextafter(x0, HUGE_VAL);
    for (const double y : {x0, lo, hi, std::nextafter(std::nextafter(hi, HUGE_VAL), HUGE_VAL)}) {
      if (std::abs(y) <= kSinCosFastLimit) worst = std::max(worst, expect_within_bound(y));
    }
  }
  std::cout << "near the zeros: max |sin_cos − libm| = " << worst << "\n";
  // …and small angles off the zeros, 1e-15 to 1e-3 rad from them, where the result itself is.
  std::mt19937_64 rng(20261216);
  std::uniform_int_distribution<long> kd(-524287, 524287);
  std::uniform_real_distribution<double> log_offset(-15.0, -3.0);
  for (int i = 0; i < 20000; ++i) {
    const double x0 = static_cast<double>(static_cast<long double>(kd(rng)) * 1.57079632679489661923132169163975144L);
    const double y = x0 + ((rng() & 1) != 0 ? 1.0 : -1.0) * std::pow(10.0, log_offset(rng));
    if (std::abs(y) <= kSinCosFastLimit) expect_within_bound(y);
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
