#pragma once
/// \file The PI step-size controller of the error-controlled loop (Hairer, Nørsett & Wanner,
/// Solving ODEs I, Sec. II.4, and their DOPRI5 code): after a step with the scaled error err,
/// the next step is h·0.9·err^(−α)·err_prev^(β), α = 1/k − 0.75β for a method whose error
/// estimate goes as h^k, within [0.2, 5], and within [0.2, 1] right after a rejection. The
/// previous error damps the step's swings; against the plain h·err^(−1/k) rule it cut
/// dopri5's rejected steps on the paper run by two thirds (docs/performance.md).

#include <algorithm>
#include <cmath>

namespace ehs::detail {

class PiStepControl {
 public:
  /// log(1e-4), the floor of err: a literal, so that the constructor stays constexpr (std::log
  /// is not constexpr for every compiler); a test holds it equal to std::log(1e-4).
  static constexpr double kLogErrFloor = -9.210340371976182;

  /// k, the order of the error estimate's h^k, and β.
  constexpr PiStepControl(double error_order, double beta) noexcept
      : beta_(beta), alpha_(1.0 / error_order - 0.75 * beta) {}

  /// The factor for the step after an accepted one with error err.
  double accepted(double err) noexcept {
    // err^(−α)·err_prev^β as one exp of logs: two pow calls were 8 % of the run.
    const double log_err = std::log(std::max(err, 1e-4));
    double grow = 0.9 * std::exp(beta_ * log_err_prev_ - alpha_ * log_err);
    grow = std::min(rejected_last_ ? 1.0 : 5.0, std::max(0.2, grow));
    log_err_prev_ = log_err;
    rejected_last_ = false;
    return grow;
  }

  /// The factor for the retry after a rejected step with error err > 1.
  double rejected(double err) noexcept {
    rejected_last_ = true;
    return std::max(0.2, 0.9 * std::pow(err, -alpha_));
  }

 private:
  double beta_;
  double alpha_;
  double log_err_prev_ = kLogErrFloor;
  bool rejected_last_ = false;
};

}  // namespace ehs::detail
