#pragma once
/// \file What a plant's sensors give the controllers: y, ẏ and p_L (the paper assumes all
/// three are measured, Section III).

#include <cmath>

namespace ehs {

struct Measurement {
  double y_m = 0.0;     ///< Displacement y [m].
  double v_m_s = 0.0;   ///< Velocity ẏ [m/s].
  double p_L_pa = 0.0;  ///< Load pressure p_L [Pa].
};

[[nodiscard]] inline bool is_finite(const Measurement& m) noexcept {
  return std::isfinite(m.y_m) && std::isfinite(m.v_m_s) && std::isfinite(m.p_L_pa);
}

}  // namespace ehs
