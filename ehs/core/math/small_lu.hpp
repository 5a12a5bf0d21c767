#pragma once
/// \file LU factorisation with partial pivoting of a small dense N×N matrix, on the stack.
///
/// For the Rosenbrock-W step (rosenbrock_step.hpp), whose iteration matrix I − hγJ has the
/// dimension of the closed loop's state (4 for the paper's loop). N is a template parameter,
/// so the loops unroll and nothing is allocated.

#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

namespace ehs {

template <std::size_t N>
class SmallLu {
 public:
  using Matrix = std::array<std::array<double, N>, N>;
  using Vector = std::array<double, N>;

  /// Factors P·A = L·U in place of the stored matrix (Doolittle, row pivoting). Returns false
  /// when a pivot is exactly zero or not finite (A singular, or holding NaN or inf), and then
  /// solve() must not be called. A nearly singular A is factored; its caller judges the result.
  [[nodiscard]] bool factor(const Matrix& a) noexcept {
    lu_ = a;
    for (std::size_t k = 0; k < N; ++k) {
      std::size_t p = k;
      for (std::size_t i = k + 1; i < N; ++i) {
        if (std::abs(lu_[i][k]) > std::abs(lu_[p][k])) p = i;
      }
      piv_[k] = p;
      const double pivot = lu_[p][k];
      if (pivot == 0.0 || !std::isfinite(pivot)) return false;
      if (p != k) std::swap(lu_[k], lu_[p]);
      const double inv = 1.0 / pivot;
      for (std::size_t i = k + 1; i < N; ++i) {
        const double l = lu_[i][k] * inv;
        lu_[i][k] = l;
        for (std::size_t j = k + 1; j < N; ++j) lu_[i][j] -= l * lu_[k][j];
      }
    }
    return true;
  }

  /// Overwrites b with A⁻¹ b, for the matrix of the last successful factor().
  void solve(Vector& b) const noexcept {
    for (std::size_t k = 0; k < N; ++k) std::swap(b[k], b[piv_[k]]);
    for (std::size_t i = 1; i < N; ++i) {
      for (std::size_t j = 0; j < i; ++j) b[i] -= lu_[i][j] * b[j];
    }
    for (std::size_t i = N; i-- > 0;) {
      for (std::size_t j = i + 1; j < N; ++j) b[i] -= lu_[i][j] * b[j];
      b[i] /= lu_[i][i];
    }
  }

 private:
  Matrix lu_{};
  std::array<std::size_t, N> piv_{};
};

}  // namespace ehs
