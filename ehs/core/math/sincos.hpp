#pragma once
/// \file sin and cos of one angle together, for the references on the hot path.
///
/// The closed loop samples the reference at every integrator stage, and the paper run spent
/// 12-15 % of its time in libm's sincos (perf, docs/performance.md). This one is inlined:
///   1. Cody-Waite reduction x = k·π/2 + r, |r| ≤ π/4, with π/2 split in three parts of
///      33 bits (k·part is exact for |k| < 2^20), valid for |x| ≤ kSinCosFastLimit;
///   2. minimax polynomials for sin r (degree 13) and cos r (degree 14) on [−π/4, π/4] (the
///      coefficients of the classic fdlibm kernels), cos with its 1 − r²/2 step compensated;
///   3. the quadrant k mod 4 picks ±sin r, ±cos r.
/// Outside the limit, or for a non-finite x, it falls back to std::sin and std::cos.
///
/// Its error against them (sincos_test.cpp; measured on 8e6 random angles, every
/// double nearest k·π/2 for |k| < 2^19 with its 4 neighbours each side, and 2e6 angles at
/// 1e-16 to 0.1 rad from them):
///   - absolute, everywhere: ≤ 1.2e-16 (measured 1.11e-16: 1 ulp of a result in [0.5, 1));
///   - relative: ≤ 2 ulp wherever |result| ≥ 1e-9;
///   - near the zeros at multiples of π/2, where |result| < 1e-9: ≤ 1.1e-25 absolute
///     (measured 1.03e-25; at the doubles nearest k·π/2 themselves 5.2e-26, at most 7e-32·|x|:
///     the reduction's error, which grows with k). In ulp of the tiny result that is large,
///     and not bounded: 2.6e4 ulp at x = 29π, 2.8e6 ulp at x = 321307.9594422229.
/// Together: |error| ≤ max(2 ulp of the result, 1.1e-25). A reference scales sin and cos by
/// its amplitude (sinusoid.hpp), so what reaches y_d and its derivatives is the absolute error
/// times the amplitude.

#include <cmath>
#include <cstdint>

namespace ehs {

struct SinCos {
  double sin;
  double cos;
};

/// |x| up to which sin_cos() reduces the angle itself [rad]: 2^19·π/2 ≈ 8.2e5 (k < 2^20).
inline constexpr double kSinCosFastLimit = 823549.6639463;

[[nodiscard]] inline SinCos sin_cos(double x) noexcept {
  if (!(std::abs(x) <= kSinCosFastLimit)) return {std::sin(x), std::cos(x)};
  // π/2 = p1 + p2 + p3 (+ 8.5e-32): p1 and p2 carry 33 bits each, so k·p1, k·p2 are exact.
  constexpr double two_over_pi = 6.36619772367581382433e-01;
  constexpr double p1 = 1.57079632673412561417e+00;
  constexpr double p2 = 6.07710050630396597660e-11;
  constexpr double p3 = 2.02226624871116645580e-21;
  // k = round(x·2/π) by the 1.5·2^52 shift (round-to-nearest, |x·2/π| < 2^51): the portable
  // x86-64 baseline has no rounding instruction, and std::nearbyint would be a call.
  constexpr double shift = 6755399441055744.0;
  const double k = (x * two_over_pi + shift) - shift;
  // x − k·p1 is exact (the operands agree in their leading bits); the last terms round once.
  const double r = ((x - k * p1) - k * p2) - k * p3;
  const double z = r * r;
  // sin r = r + r³ (S1 + z S2 + … + z⁵ S6)
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double sin_r = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
  // cos r = 1 − z/2 + z² (C1 + z C2 + … + z⁵ C6), with 1 − z/2 formed as w plus its
  // rounding error, so the sum loses no bit for r near π/4.
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double tail = z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  const double cos_r = w + (((1.0 - w) - hz) + tail);
  switch (static_cast<std::int64_t>(k) & 3) {
    case 0: return {sin_r, cos_r};
    case 1: return {cos_r, -sin_r};
    case 2: return {-sin_r, -cos_r};
    default: return {-cos_r, sin_r};
  }
}

}  // namespace ehs
