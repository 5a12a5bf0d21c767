#pragma once
/// \file Multi-sine reference y_d = c + Σᵢ aᵢ sin(2π fᵢ t + φᵢ), with analytic derivatives.

#include <vector>

#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

struct MultiSineParams {
  double offset_m = 28e-3;                 ///< c [m], finite.
  std::vector<double> amplitudes_m;        ///< aᵢ [m], finite; 1 to 16 components.
  std::vector<double> frequencies_hz;      ///< fᵢ [Hz], > 0; as many as amplitudes.
  std::vector<double> phases_rad;          ///< φᵢ [rad], finite; as many, or empty (all 0).

  void validate(check::Problems& problems) const;
  void validate() const;
};

class MultiSine final : public Trajectory {
 public:
  explicit MultiSine(const MultiSineParams& params);
  /// Each component as Sinusoid: derivative k carries (2π fᵢ)^k.
  [[nodiscard]] ReferenceSample sample(double t_s) const noexcept override;
  /// 1/min fᵢ: the slowest component's period [s].
  [[nodiscard]] double cycle_s() const noexcept;

 private:
  MultiSineParams p_;
  std::vector<double> omega_rad_s_;
};

}  // namespace ehs
