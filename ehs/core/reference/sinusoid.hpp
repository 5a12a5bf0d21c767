#pragma once
/// \file Sinusoidal reference y_d = c + a sin(2π f t + φ), with analytic derivatives.

#include "ehs/core/math/sincos.hpp"
#include "ehs/core/reference/trajectory.hpp"

#include "ehs/core/validation.hpp"

namespace ehs {

struct SinusoidParams {
  double offset_m = 28e-3;           ///< c [m], finite. Paper: 28 mm.
  double amplitude_m = 24.5e-3;      ///< a [m], finite. Paper: 24.5 mm.
  double frequency_hz = 0.1;         ///< f [Hz], ≥ 0. Paper: 0.1 Hz.
  double phase_rad = -1.5707963267948966;  ///< φ [rad], finite. Paper: −π/2.

  /// Records every problem (field, value, allowed range) in `problems`.
  void validate(check::Problems& problems) const;
  /// Throws ValidationError (a std::invalid_argument) listing every problem.
  void validate() const;
};

/// The paper's reference (DESIGN.md §5): y_d = 28 + 24.5 sin(2π·0.1·t − π/2) mm.
class Sinusoid final : public Trajectory {
 public:
  explicit Sinusoid(const SinusoidParams& params);

  /// y_d = c + a sin(θ), ẏ_d = aω cos θ, ÿ_d = −aω² sin θ, y_d⁽³⁾ = −aω³ cos θ, θ = ωt + φ.
  /// Inline: the closed loop samples the reference at every integrator stage.
  [[nodiscard]] ReferenceSample sample(double t_s) const noexcept override {
    const double th = omega_rad_s_ * t_s + p_.phase_rad;
    const auto [s, c] = sin_cos(th);  // ehs/core/math/sincos.hpp
    const double a = p_.amplitude_m;
    const double w = omega_rad_s_;
    return {p_.offset_m + a * s, a * w * c, -a * w * w * s, -a * w * w * w * c};
  }

  [[nodiscard]] const SinusoidParams& params() const noexcept { return p_; }

 private:
  SinusoidParams p_;
  double omega_rad_s_;
};

}  // namespace ehs
