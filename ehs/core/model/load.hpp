#pragma once
/// \file The external load F_L(t) of eq. (1): the plant's constant plant.load_force_n plus a
/// profile in time, which the controllers do not know (they see F_L only as the nominal
/// constant, if at all).
///   constant:  F_L(t) = F₀
///   step:      F_L(t) = F₀ + ΔF·[t ≥ t_step]
///   sinusoid:  F_L(t) = F₀ + F_a sin(2π f t)

#include <cmath>
#include <numbers>
#include <string_view>

#include "ehs/core/validation.hpp"

namespace ehs {

enum class LoadType { constant, step, sinusoid };

[[nodiscard]] std::string_view to_string(LoadType type) noexcept;
/// "constant", "step" or "sinusoid"; throws std::invalid_argument listing them.
[[nodiscard]] LoadType parse_load_type(std::string_view name);

struct LoadProfile {
  LoadType type = LoadType::constant;
  double step_n = 0.0;         ///< ΔF [N], finite (step).
  double step_time_s = 0.0;    ///< t_step [s], ≥ 0 (step).
  double amplitude_n = 0.0;    ///< F_a [N], finite (sinusoid).
  double frequency_hz = 0.0;   ///< f [Hz], ≥ 0 (sinusoid).

  /// F_L(t) for the constant part F₀ [N].
  [[nodiscard]] double force_n(double t_s, double constant_n) const noexcept {
    switch (type) {
      case LoadType::constant: return constant_n;
      case LoadType::step: return t_s >= step_time_s ? constant_n + step_n : constant_n;
      case LoadType::sinusoid:
        return constant_n + amplitude_n * std::sin(2.0 * std::numbers::pi * frequency_hz * t_s);
    }
    return constant_n;
  }

  void validate(check::Problems& problems) const;
  void validate() const;
};

}  // namespace ehs
