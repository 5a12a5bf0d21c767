#pragma once
/// \file The right-hand side of eqs. (1)-(2) on any scalar type: double for the simulation
/// loops, or an automatic-differentiation number (a dual number carrying ∂/∂θ) for the
/// identification of the plant's parameters (ehs/fit). One law, so that what is fitted is
/// exactly what `ehsctl run` simulates: Actuator::derivatives_with_load calls it with double.
///
/// The scalar T needs +, −, ×, comparison with double, and sqrt found by argument-dependent
/// lookup or in std.

#include <cmath>

#include "ehs/core/model/valve.hpp"

namespace ehs {

/// The constant groups of eqs. (1)-(2), in the scalar T.
template <class T>
struct PlantCoefficients {
  T inv_mass_1_kg{};           ///< 1/m                 [1/kg]
  T damping_n_s_m{};           ///< b                   [N·s/m]
  T stiffness_n_m{};           ///< k                   [N/m]
  T piston_area_m2{};          ///< A_p                 [m²]
  T pressure_gain_pa_m3{};     ///< 4 β_e / V_t         [Pa/m³]
  T leakage_m3_s_pa{};         ///< C_tl                [m³/(s·Pa)]
  T flow_gain{};               ///< C_d ω / √ρ          [m²/√(kg/m³)]
  T supply_pressure_pa{};      ///< p_s                 [Pa]
  ValveLaw law = ValveLaw::signed_load_pressure;
};

/// The groups from the physical parameters m, b, k, A_p, β_e, V_t, C_tl, C_d, ω, ρ, p_s.
template <class T>
[[nodiscard]] PlantCoefficients<T> plant_coefficients(const T& mass_kg, const T& damping_n_s_m,
                                                      const T& stiffness_n_m, const T& piston_area_m2,
                                                      const T& bulk_modulus_pa, const T& half_volume_m3,
                                                      const T& leakage_m3_s_pa, const T& discharge_coeff,
                                                      const T& area_gradient_m, const T& oil_density_kg_m3,
                                                      const T& supply_pressure_pa, ValveLaw law) {
  using std::sqrt;
  PlantCoefficients<T> c;
  c.inv_mass_1_kg = 1.0 / mass_kg;
  c.damping_n_s_m = damping_n_s_m;
  c.stiffness_n_m = stiffness_n_m;
  c.piston_area_m2 = piston_area_m2;
  c.pressure_gain_pa_m3 = 4.0 * bulk_modulus_pa / half_volume_m3;
  c.leakage_m3_s_pa = leakage_m3_s_pa;
  c.flow_gain = discharge_coeff * area_gradient_m / sqrt(oil_density_kg_m3);
  c.supply_pressure_pa = supply_pressure_pa;
  c.law = law;
  return c;
}

/// The valve's load flow Q for an already-saturated spool x_v [m]: ValveModel::flow in T
/// (valve.hpp, docs/design.md §1) [m³/s].
template <class T, class X = double>
[[nodiscard]] T valve_load_flow(const PlantCoefficients<T>& c, const X& x_v_m, const T& p_L_pa) {
  using std::sqrt;
  const double s = c.law == ValveLaw::signed_load_pressure ? (x_v_m < 0.0 ? -1.0 : 1.0) : 1.0;
  const T arg = c.supply_pressure_pa - s * p_L_pa;  // pressure_drop (valve.hpp)
  const T root = arg > 0.0 ? T(sqrt(arg)) : T(0.0);
  return c.flow_gain * x_v_m * root;
}

/// Eq. (2), ṗ_L = 4β_e/V_t (−A_p ẏ − C_tl p_L + Q), for an already-saturated spool x_v [m]:
/// the paper's plant and the rig's lumped cylinder (lumped_cylinder.hpp) both take it from here
/// [Pa/s].
template <class T, class X = double>
[[nodiscard]] T load_pressure_rate(const PlantCoefficients<T>& c, const T& v_m_s, const T& p_L_pa, const X& x_v_m) {
  return c.pressure_gain_pa_m3 *
         (-c.piston_area_m2 * v_m_s - c.leakage_m3_s_pa * p_L_pa + valve_load_flow(c, x_v_m, p_L_pa));
}

/// Eqs. (1)-(2) for the state (y, ẏ, p_L), an already-saturated spool x_v [m] and the load
/// F_L [N]: writes ẏ [m/s], ÿ [m/s²] and ṗ_L [Pa/s].
template <class T>
void plant_rates(const PlantCoefficients<T>& c, const T& y_m, const T& v_m_s, const T& p_L_pa, double x_v_m,
                 const T& load_force_n, T& dy_m_s, T& dv_m_s2, T& dp_L_pa_s) {
  dy_m_s = v_m_s;
  // Eq. (1): m ÿ = −b ẏ − k y + A_p p_L − F_L
  dv_m_s2 = c.inv_mass_1_kg *
            (-c.damping_n_s_m * v_m_s - c.stiffness_n_m * y_m + c.piston_area_m2 * p_L_pa - load_force_n);
  // Eq. (2): ṗ_L = 4β_e/V_t (−A_p ẏ − C_tl p_L + Q)
  dp_L_pa_s = load_pressure_rate(c, v_m_s, p_L_pa, x_v_m);
}

}  // namespace ehs
