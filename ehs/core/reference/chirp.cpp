#include "ehs/core/reference/chirp.hpp"

#include <cmath>
#include <numbers>

#include "ehs/core/math/sincos.hpp"

namespace ehs {

void ChirpParams::validate(check::Problems& problems) const {
  problems.finite("reference.offset_m", offset_m);
  problems.finite("reference.amplitude_m", amplitude_m);
  problems.non_negative("reference.frequency_hz", start_frequency_hz);
  problems.non_negative("reference.end_frequency_hz", end_frequency_hz);
  problems.positive("reference.sweep_duration_s", sweep_duration_s);
  problems.finite("reference.phase_rad", phase_rad);
}

void ChirpParams::validate() const { check::throw_if_invalid(*this); }

Chirp::Chirp(const ChirpParams& params) : p_(params) { p_.validate(); }

ReferenceSample Chirp::sample(double t_s) const noexcept {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const double f0 = p_.start_frequency_hz;
  const double T = p_.sweep_duration_s;
  const double k = (p_.end_frequency_hz - f0) / T;
  double phi = 0.0;
  double d1 = 0.0;  // φ'
  double d2 = 0.0;  // φ''
  if (t_s <= T) {
    phi = p_.phase_rad + two_pi * (f0 * t_s + 0.5 * k * t_s * t_s);
    d1 = two_pi * (f0 + k * t_s);
    d2 = two_pi * k;
  } else {
    phi = p_.phase_rad + two_pi * (f0 * T + 0.5 * k * T * T + p_.end_frequency_hz * (t_s - T));
    d1 = two_pi * p_.end_frequency_hz;
  }
  const auto [s, c] = sin_cos(phi);  // ehs/core/math/sincos.hpp
  const double a = p_.amplitude_m;
  return {p_.offset_m + a * s, a * d1 * c, a * (d2 * c - d1 * d1 * s),
          -a * (d1 * d1 * d1 * c + 3.0 * d1 * d2 * s)};
}

double Chirp::cycle_s() const noexcept {
  return p_.end_frequency_hz > 0.0 ? 1.0 / p_.end_frequency_hz : 0.0;
}

}  // namespace ehs
