#pragma once
/// \file J = ∂f/∂x and ∂f/∂t of a system at (x, t) by forward differences, for the
/// linearly-implicit steps (rosenbrock_step.hpp): N + 1 evaluations, kept through a step's
/// rejections.
///
/// A jump in time (a load step) just after t would make the forward difference in t
/// meaningless, and it would be kept through the step's rejections. So after a rejection
/// ∂f/∂t is differenced backwards too (difference_time_backwards), and each component keeps
/// the smaller of the two one-sided differences (0 where they disagree in sign): one
/// evaluation, on rejections only.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/math/small_lu.hpp"
#include "ehs/core/reference/trajectory.hpp"

namespace ehs::detail {

template <std::size_t N>
class DifferenceJacobian {
 public:
  using X = std::array<double, N>;
  using Matrix = typename SmallLu<N>::Matrix;

  /// J and ∂f/∂t at (x, t), k1 = f(x, t). Each increment is √ε times the larger of |x_j|
  /// (or |t|) and its scale (1 s for t), rounded to what x + δ holds.
  template <class Sys>
  void differentiate(const Sys& sys, const X& x, const X& k1, double t, const X& scale) noexcept {
    const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
    ref_ = sys.reference->sample(t);  // the state columns share t's reference sample
    for (std::size_t j = 0; j < N; ++j) {
      xs_ = x;
      xs_[j] = x[j] + root_eps * std::max(std::abs(x[j]), scale[j]);
      const double dj = xs_[j] - x[j];
      sys.eval_with(xs_, f_, t, ref_, sig_);
      for (std::size_t i = 0; i < N; ++i) jac_[i][j] = (f_[i] - k1[i]) / dj;
    }
    const double t_plus = t + root_eps * std::max(std::abs(t), 1.0);
    const double dt = t_plus - t;
    sys.eval(x, f_, t_plus, sig_, ref_);
    for (std::size_t i = 0; i < N; ++i) dfdt_[i] = (f_[i] - k1[i]) / dt;
  }

  /// ∂f/∂t as the smaller (minmod) of the forward difference and a backward one, so that a
  /// jump in time on one side of t does not enter it.
  template <class Sys>
  void difference_time_backwards(const Sys& sys, const X& x, const X& k1, double t) noexcept {
    const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
    const double t_minus = t - root_eps * std::max(std::abs(t), 1.0);
    const double dt = t - t_minus;
    sys.eval(x, f_, t_minus, sig_, ref_);
    for (std::size_t i = 0; i < N; ++i) {
      const double back = (k1[i] - f_[i]) / dt;
      const double fwd = dfdt_[i];
      dfdt_[i] = fwd * back <= 0.0 ? 0.0 : (std::abs(fwd) < std::abs(back) ? fwd : back);
    }
  }

  [[nodiscard]] const Matrix& jacobian() const noexcept { return jac_; }
  [[nodiscard]] const X& time_derivative() const noexcept { return dfdt_; }

 private:
  Matrix jac_{};
  X dfdt_{};
  X xs_{}, f_{};
  ControlSignals sig_{};
  ReferenceSample ref_{};
};

}  // namespace ehs::detail
