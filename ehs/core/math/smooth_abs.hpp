#pragma once
/// \file Scalar helpers shared by the model and the controllers.

#include <cmath>
#include <concepts>

namespace ehs {

/// Signum: −1, 0 or +1. sgn(0) = 0, which closes the valve law at u = 0.
template <std::floating_point T>
[[nodiscard]] constexpr T sgn(T x) noexcept {
  return static_cast<T>((T(0) < x) - (x < T(0)));
}

/// Differentiable absolute value of the paper, used in eq. (18):
///   |r|_ξ = √(r² + ξ) − √ξ,   ξ > 0.
/// Evaluated as r² / (√(r² + ξ) + √ξ), which is the same quantity without the
/// cancellation of two nearly equal roots when r² ≪ ξ. Properties used by the proof
/// (eq. 36): |r|_ξ(0) = 0 and |r| − √ξ ≤ |r|_ξ ≤ |r|; its derivative r/√(r² + ξ) is continuous.
[[nodiscard]] inline double smooth_abs(double r, double xi) noexcept {
  const double r2 = r * r;
  // For |r| > ~1e154, r² overflows; there |r|_ξ = |r| − √ξ to every digit.
  if (r2 > 1e300) return std::abs(r) - std::sqrt(xi);
  return r2 / (std::sqrt(r2 + xi) + std::sqrt(xi));
}

}  // namespace ehs
