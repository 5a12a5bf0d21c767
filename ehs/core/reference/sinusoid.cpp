#include "ehs/core/reference/sinusoid.hpp"

#include <cmath>
#include <numbers>

#include "ehs/core/validation.hpp"

namespace ehs {

void SinusoidParams::validate(check::Problems& problems) const {
  problems.finite("reference.offset_m", offset_m);
  problems.finite("reference.amplitude_m", amplitude_m);
  problems.non_negative("reference.frequency_hz", frequency_hz);
  problems.finite("reference.phase_rad", phase_rad);
}

void SinusoidParams::validate() const { check::throw_if_invalid(*this); }

Sinusoid::Sinusoid(const SinusoidParams& params)
    : p_(params), omega_rad_s_(2.0 * std::numbers::pi * params.frequency_hz) {
  p_.validate();
}

}  // namespace ehs
