#pragma once
/// \file Linear chirp y_d = c + a sin φ(t), sweeping from f₀ to f₁ over [0, T], then holding f₁:
///   φ(t) = φ₀ + 2π (f₀ t + ½ k t²),  k = (f₁ − f₀)/T   for t ≤ T,
///   φ(t) = φ(T) + 2π f₁ (t − T)                          for t > T.
/// With φ' = 2π(f₀ + k t), φ'' = 2πk (0 after T), φ''' = 0:
///   ẏ_d = a φ' cos φ,  ÿ_d = a (φ'' cos φ − φ'² sin φ),
///   y_d⁽³⁾ = −a (φ'³ cos φ + 3 φ' φ'' sin φ).
/// ÿ_d steps by a·2πk·cos φ(T) at t = T, where the sweep stops (bounded, as Section III asks).

#include <string_view>

#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

struct ChirpParams {
  // offset, amplitude, start frequency and phase are the sinusoid's keys, with its defaults.
  double offset_m = 28e-3;          ///< c [m], finite.
  double amplitude_m = 24.5e-3;     ///< a [m], finite.
  double start_frequency_hz = 0.1;  ///< f₀ [Hz], ≥ 0.
  double end_frequency_hz = 2.0;    ///< f₁ [Hz], ≥ 0.
  double sweep_duration_s = 40.0;   ///< T [s], > 0.
  double phase_rad = -1.5707963267948966;  ///< φ₀ [rad], finite.

  /// The scenario keys, parameters.hpp.
  template <class V>
  static void describe(V& v) {
    using P = ChirpParams;
    v.section("reference");
    v.number("offset_m", "m", "finite", "Offset c of y_d (sinusoid, multisine, chirp).", &P::offset_m);
    v.number("amplitude_m", "m", "finite", "Amplitude a of y_d (sinusoid, chirp).", &P::amplitude_m);
    v.number("frequency_hz", "Hz", ">= 0", "Frequency f of y_d (sinusoid; chirp: start).", &P::start_frequency_hz);
    v.number("phase_rad", "rad", "finite", "Phase φ of y_d (sinusoid, chirp).", &P::phase_rad);
    v.number("end_frequency_hz", "Hz", ">= 0", "Chirp: frequency at the end of the sweep.", &P::end_frequency_hz);
    v.number("sweep_duration_s", "s", "> 0", "Chirp: duration of the sweep; f stays at the end value after it.",
             &P::sweep_duration_s);
  }

  void validate(check::Problems& problems) const;
  void validate() const;
};

class Chirp {
 public:
  static constexpr std::string_view kName = "chirp";  ///< reference.type (registry.hpp)
  static constexpr std::string_view kDescription = "from frequency_hz to end_frequency_hz over sweep_duration_s";
  using Params = ChirpParams;

  explicit Chirp(const ChirpParams& params);
  [[nodiscard]] ReferenceSample sample(double t_s) const noexcept;
  /// The period at the end of the sweep, 1/f₁ (0 when f₁ = 0) [s].
  [[nodiscard]] double cycle_s() const noexcept;

 private:
  ChirpParams p_;
};

}  // namespace ehs
