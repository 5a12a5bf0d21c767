#pragma once
/// \file Multi-sine reference y_d = c + Σᵢ aᵢ sin(2π fᵢ t + φᵢ), with analytic derivatives.

#include <string_view>
#include <vector>

#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

struct MultiSineParams {
  double offset_m = 28e-3;                              ///< c [m], finite.
  std::vector<double> amplitudes_m{10e-3, 5e-3, 2e-3};  ///< aᵢ [m], finite; 1 to 16 components.
  std::vector<double> frequencies_hz{0.1, 0.35, 1.1};   ///< fᵢ [Hz], > 0; as many as amplitudes.
  std::vector<double> phases_rad;                       ///< φᵢ [rad], finite; as many, or empty (all 0).

  /// The scenario keys, parameters.hpp.
  template <class V>
  static void describe(V& v) {
    using P = MultiSineParams;
    v.section("reference");
    v.number("offset_m", "m", "finite", "Offset c of y_d (sinusoid, multisine, chirp).", &P::offset_m);
    v.numbers("amplitudes_m", "m", "1-16 finite values", "Multisine amplitudes.", &P::amplitudes_m);
    v.numbers("frequencies_hz", "Hz", "> 0, as many as amplitudes_m", "Multisine frequencies.", &P::frequencies_hz);
    v.numbers("phases_rad", "rad", "[] (all 0) or as many as amplitudes_m", "Multisine phases.", &P::phases_rad);
  }

  void validate(check::Problems& problems) const;
  void validate() const;
};

class MultiSine {
 public:
  static constexpr std::string_view kName = "multisine";  ///< reference.type (registry.hpp)
  static constexpr std::string_view kDescription = "offset + Σ amplitudes·sin(2π frequencies t + phases)";
  using Params = MultiSineParams;

  explicit MultiSine(const MultiSineParams& params);
  /// Each component as Sinusoid: derivative k carries (2π fᵢ)^k.
  [[nodiscard]] ReferenceSample sample(double t_s) const noexcept;
  /// 1/min fᵢ: the slowest component's period [s].
  [[nodiscard]] double cycle_s() const noexcept;

 private:
  MultiSineParams p_;
  std::vector<double> omega_rad_s_;
};

}  // namespace ehs
