#pragma once
/// \file What the controller measures in sampled-data mode: the true y, ẏ, p_L with seeded
/// Gaussian noise, ADC quantisation and an optional one-sample delay. For each channel x:
///   x_m = q · round((x + n)/q),   n ~ N(0, σ²)   (q = 0: no quantisation, σ = 0: no noise)
/// and with delay_samples = 1 the controller at t_k reads the measurement taken at t_{k−1}
/// (the true state at t = 0 is read at k = 0). The noise comes from one SplitMix64 stream per
/// run, seeded by (seed, run index, StreamPurpose::sensor_noise): independent of the run's
/// plant draw, and reproducible. The seed is sensor.seed when it is set (> 0), and otherwise
/// the batch's: a Monte Carlo's --seed, 1 for a single run. Continuous mode has no sampling instants, so these apply to sampled mode only.

#include <cmath>
#include <cstdint>
#include <string_view>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/sim/uncertainty.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

struct SensorSpec {
  double noise_y_m = 0.0;          ///< σ of the noise on y [m], ≥ 0.
  double noise_v_m_s = 0.0;        ///< σ of the noise on ẏ [m/s], ≥ 0.
  double noise_p_L_pa = 0.0;       ///< σ of the noise on p_L [Pa], ≥ 0.
  double quantum_y_m = 0.0;        ///< ADC step on y [m], ≥ 0 (0: none).
  double quantum_v_m_s = 0.0;      ///< ADC step on ẏ [m/s], ≥ 0.
  double quantum_p_L_pa = 0.0;     ///< ADC step on p_L [Pa], ≥ 0.
  std::uint32_t delay_samples = 0;  ///< 0 or 1: one-sample measurement delay.
  /// Seed of the noise; 0: follow the batch's seed (a Monte Carlo's --seed, 1 for a single
  /// run). A scenario file holds up to 2^53.
  std::uint64_t seed = 0;

  /// The scenario keys, parameters.hpp.
  template <class V>
  static void describe(V& v) {
    using S = SensorSpec;
    v.section("sensor");  // sampled mode only
    v.number("noise_y_m", "m", ">= 0", "σ of Gaussian noise on the measured y.", &S::noise_y_m);
    v.number("noise_v_m_s", "m/s", ">= 0", "σ of Gaussian noise on the measured ẏ.", &S::noise_v_m_s);
    v.number("noise_p_L_pa", "Pa", ">= 0", "σ of Gaussian noise on the measured p_L.", &S::noise_p_L_pa);
    v.number("quantum_y_m", "m", ">= 0", "ADC step on y (0: none).", &S::quantum_y_m);
    v.number("quantum_v_m_s", "m/s", ">= 0", "ADC step on ẏ (0: none).", &S::quantum_v_m_s);
    v.number("quantum_p_L_pa", "Pa", ">= 0", "ADC step on p_L (0: none).", &S::quantum_p_L_pa);
    v.integer("delay_samples", 0, 1, "Measurement delay in controller periods.", &S::delay_samples);
    v.integer("seed", 0, std::uint64_t{1} << 53,
              "Seed of the sensor noise; 0: the batch's seed (montecarlo's --seed, 1 for a single run).", &S::seed);
  }

  /// True when the sensor is not the identity.
  [[nodiscard]] bool any() const noexcept;
  void validate(check::Problems& problems) const;
  void validate() const;
};

class Sensor {
 public:
  /// `run` picks the noise stream (a Monte Carlo run's index; 0 for a single run), and
  /// `batch_seed` seeds it when spec.seed is 0.
  explicit Sensor(const SensorSpec& spec, std::uint64_t run = 0, std::uint64_t batch_seed = 1);

  /// The measurement the controller gets at this sampling instant, from the true one.
  /// noexcept and allocation-free.
  [[nodiscard]] Measurement read(const Measurement& truth) noexcept {
    const Measurement now{channel(truth.y_m, s_.noise_y_m, s_.quantum_y_m),
                          channel(truth.v_m_s, s_.noise_v_m_s, s_.quantum_v_m_s),
                          channel(truth.p_L_pa, s_.noise_p_L_pa, s_.quantum_p_L_pa)};
    if (!delayed_) return now;
    const Measurement out = has_previous_ ? previous_ : now;
    previous_ = now;
    has_previous_ = true;
    return out;
  }

 private:
  double channel(double x, double sigma, double q) noexcept {
    if (sigma > 0.0) x += sigma * stream_.standard_normal();
    if (q > 0.0) x = q * std::nearbyint(x / q);
    return x;
  }
  SensorSpec s_;
  RunStream stream_;
  bool delayed_;
  bool has_previous_ = false;
  Measurement previous_{};
};

}  // namespace ehs
