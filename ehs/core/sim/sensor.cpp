#include "ehs/core/sim/sensor.hpp"

#include <string>

namespace ehs {

bool SensorSpec::any() const noexcept {
  return noise_y_m != 0.0 || noise_v_m_s != 0.0 || noise_p_L_pa != 0.0 || quantum_y_m != 0.0 ||
         quantum_v_m_s != 0.0 || quantum_p_L_pa != 0.0 || delay_samples != 0;
}

void SensorSpec::validate(check::Problems& problems) const {
  check::check_value_bounds(problems, *this);  // each σ and ADC step >= 0, as describe() declares it
  if (delay_samples > 1) {
    problems.add_text("sensor.delay_samples", std::to_string(delay_samples), "must be 0 or 1");
  }
}

void SensorSpec::validate() const { check::throw_if_invalid(*this); }

Sensor::Sensor(const SensorSpec& spec, std::uint64_t run, std::uint64_t batch_seed)
    : s_(spec),
      stream_((spec.validate(), spec.seed) > 0 ? spec.seed : batch_seed, run, StreamPurpose::sensor_noise),
      delayed_(spec.delay_samples == 1) {}

}  // namespace ehs
