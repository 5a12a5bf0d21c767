#pragma once
/// \file The paper's cylinder as a plant component (plant_components.hpp): one load pressure
/// p_L and its continuity equation, eq. (2),
///   ṗ_L = 4β_e/V_t (−A_p ẏ − C_tl p_L + Q(x_v, p_L)),
/// with the valve's load flow Q of valve.hpp, and the piston force A_p p_L of eq. (1). The law
/// is actuator_rates.hpp's, the one the paper's plant (Actuator) and identification use.

#include <array>
#include <string_view>

#include "ehs/core/model/actuator_rates.hpp"
#include "ehs/core/model/component_columns.hpp"
#include "ehs/core/state_info.hpp"

namespace ehs {

/// Eq. (2)'s groups of a plant's parameters in T, each number read by read_number
/// (actuator.hpp defines it, beside the double overload both plants use).
template <class T, class Params>
[[nodiscard]] PlantCoefficients<T> plant_coefficients_in(const Params& plant);

template <class T = double>
class LumpedCylinder {
 public:
  static constexpr std::string_view kName = "paper";
  static constexpr std::string_view kDescription = "one load pressure p_L, eq. (2)";
  /// 1 bar: the error control's scale.
  static constexpr std::array<StateInfo, 1> kStates{{{"p_L", "Pa", 1e5}}};
  static constexpr ComponentColumns kColumns = ComponentColumns::none;

  LumpedCylinder() = default;
  /// From eq. (2)'s groups (actuator_rates.hpp).
  explicit LumpedCylinder(const PlantCoefficients<T>& c) noexcept : c_(c) {}
  /// From the plant's parameters (ActuatorParams).
  template <class Params>
    requires requires(const Params& p) { p.half_volume_m3; }
  explicit LumpedCylinder(const Params& plant) : LumpedCylinder(plant_coefficients_in<T>(plant)) {}

  /// The states at rest with load pressure p_L [Pa].
  void initial(double p_L_pa, T* x) const noexcept { x[0] = p_L_pa; }
  /// p_L [Pa].
  [[nodiscard]] T load_pressure(const T* x) const noexcept { return x[0]; }
  /// Eq. (2): writes ṗ_L [Pa/s] for the piston at y [m], ẏ [m/s] and the metering spool x_v
  /// [m]; returns the piston force A_p p_L [N] of eq. (1).
  template <class X>
  T rates(const T& /*y_m*/, const T& v_m_s, const X& x_v_m, const T* x, T* dxdt) const noexcept {
    const T& p_L = x[0];
    dxdt[0] = load_pressure_rate(c_, v_m_s, p_L, x_v_m);
    return c_.piston_area_m2 * p_L;
  }

 private:
  PlantCoefficients<T> c_{};
};

}  // namespace ehs
