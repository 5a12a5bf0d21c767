#pragma once
/// \file Sinusoidal reference y_d = c + a sin(2π f t + φ), with analytic derivatives.

#include <string_view>

#include "ehs/core/math/sincos.hpp"
#include "ehs/core/reference/trajectory.hpp"

#include "ehs/core/validation.hpp"

namespace ehs {

/// The [reference] keys of every kind are one flat set: a key that several kinds read
/// (offset_m, amplitude_m, ...) has one meaning and one default in all of them.
struct SinusoidParams {
  double offset_m = 28e-3;           ///< c [m], finite. Paper: 28 mm.
  double amplitude_m = 24.5e-3;      ///< a [m], finite. Paper: 24.5 mm.
  double frequency_hz = 0.1;         ///< f [Hz], ≥ 0. Paper: 0.1 Hz.
  double phase_rad = -1.5707963267948966;  ///< φ [rad], finite. Paper: −π/2.

  /// The scenario keys, parameters.hpp.
  template <class V>
  static void describe(V& v) {
    using P = SinusoidParams;
    v.section("reference");
    v.number("offset_m", "m", "finite", "Offset c of y_d (sinusoid, multisine, chirp).", &P::offset_m);
    v.number("amplitude_m", "m", "finite", "Amplitude a of y_d (sinusoid, chirp).", &P::amplitude_m);
    v.number("frequency_hz", "Hz", ">= 0", "Frequency f of y_d (sinusoid; chirp: start).", &P::frequency_hz);
    v.number("phase_rad", "rad", "finite", "Phase φ of y_d (sinusoid, chirp).", &P::phase_rad);
  }

  /// Records every problem (field, value, allowed range) in `problems`.
  void validate(check::Problems& problems) const;
  /// Throws ValidationError (a std::invalid_argument) listing every problem.
  void validate() const;
};

/// The paper's reference (docs/design.md §5): y_d = 28 + 24.5 sin(2π·0.1·t − π/2) mm.
class Sinusoid {
 public:
  static constexpr std::string_view kName = "sinusoid";  ///< reference.type (registry.hpp)
  static constexpr std::string_view kDescription = "offset + amplitude·sin(2π f t + phase)";
  using Params = SinusoidParams;

  explicit Sinusoid(const SinusoidParams& params);

  /// y_d = c + a sin(θ), ẏ_d = aω cos θ, ÿ_d = −aω² sin θ, y_d⁽³⁾ = −aω³ cos θ, θ = ωt + φ.
  /// Inline: the closed loop samples the reference at every integrator stage.
  [[nodiscard]] ReferenceSample sample(double t_s) const noexcept {
    const double th = omega_rad_s_ * t_s + p_.phase_rad;
    const auto [s, c] = sin_cos(th);  // ehs/core/math/sincos.hpp
    const double a = p_.amplitude_m;
    const double w = omega_rad_s_;
    return {p_.offset_m + a * s, a * w * c, -a * w * w * s, -a * w * w * w * c};
  }

  [[nodiscard]] const SinusoidParams& params() const noexcept { return p_; }
  /// The period 1/f (0 when f = 0) [s].
  [[nodiscard]] double cycle_s() const noexcept { return p_.frequency_hz > 0.0 ? 1.0 / p_.frequency_hz : 0.0; }

 private:
  SinusoidParams p_;
  double omega_rad_s_;
};

}  // namespace ehs
