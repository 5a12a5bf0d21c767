#pragma once
/// \file The third-order electro-hydraulic actuator of the paper, eqs. (1)-(10).
///
///   m ÿ = −b ẏ − k y + A_p p_L − F_L                                          (1)
///   ṗ_L = (4β_e/V_t) (−A_p ẏ − C_tl p_L + Q(sat u, p_L))                       (2)
/// with Q the valve law of valve.hpp. The description (ActuatorParams, validated and then
/// immutable) is kept apart from the state (State), and the right-hand side is a pure function.

#include <array>
#include <cstddef>

#include "ehs/core/model/load.hpp"
#include "ehs/core/model/valve.hpp"

#include "ehs/core/validation.hpp"

namespace ehs {

/// Plant description: Table I with the values of Section V, in SI units.
struct ActuatorParams {
  double mass_kg = 3.0;                  ///< Load mass m [kg], > 0.
  double damping_n_s_m = 2200.0;         ///< Viscous damping b [N·s/m], ≥ 0.
  double stiffness_n_m = 0.0;            ///< Load spring constant k [N/m], ≥ 0.
  double piston_area_m2 = 2.01e-4;       ///< Annulus area of the symmetric chamber A_p [m²], > 0.
  double load_force_n = 0.0;             ///< External load F_L [N], finite.
  double bulk_modulus_pa = 7e8;          ///< Effective bulk modulus β_e [Pa], > 0.
  double half_volume_m3 = 1.74e-5;       ///< Half-volume of the cylinder V_t [m³], > 0.
  double leakage_m3_s_pa = 2.5e-11;      ///< Total leakage coefficient C_tl [m³/(s·Pa)], ≥ 0.
  double discharge_coeff = 0.62;         ///< Discharge coefficient C_d [–], > 0.
  double area_gradient_m = 2.04e-5;      ///< Area gradient of the spool ω [m], > 0.
  double oil_density_kg_m3 = 850.0;      ///< Oil density ρ [kg/m³], > 0.
  double supply_pressure_pa = 40e5;      ///< Supply pressure p_s [Pa], > 0 (40 bar).
  SpoolLimits spool{};                   ///< Spool travel u_l < 0 < u_u [m] (±7.9 mm).
  ValveLaw valve_law = ValveLaw::signed_load_pressure;  ///< DESIGN.md §1.

  /// Records every problem (field, value, allowed range) in `problems`.
  void validate(check::Problems& problems) const;
  /// Throws ValidationError (a std::invalid_argument) listing every problem.
  void validate() const;
};

/// Plant state x = [y, ẏ, p_L].
struct State {
  double y_m = 0.0;       ///< Piston displacement y [m].
  double v_m_s = 0.0;     ///< Piston velocity ẏ [m/s].
  double p_L_pa = 0.0;    ///< Load pressure p_L [Pa].
};

/// Time derivative of State: [ẏ, ÿ, ṗ_L] in [m/s, m/s², Pa/s].
struct StateDerivative {
  double dy_m_s = 0.0;
  double dv_m_s2 = 0.0;
  double dp_L_pa_s = 0.0;
};

/// The actuator: validated parameters plus the right-hand side of eqs. (1)-(2).
class Actuator {
 public:
  /// Validates `params` and `load` (throws std::invalid_argument) and precomputes constant
  /// groups. F_L(t) = load.force_n(t, params.load_force_n).
  explicit Actuator(const ActuatorParams& params, const LoadProfile& load = {});

  [[nodiscard]] const ActuatorParams& params() const noexcept { return p_; }
  [[nodiscard]] const LoadProfile& load() const noexcept { return load_; }

  // The right-hand side is defined inline (below): the closed loop calls it at every
  // integrator stage, and across a translation unit the call and its spills were a tenth of
  // a run's time.

  /// Right-hand side of eqs. (1)-(2) for a commanded spool u [m] and the constant load
  /// plant.load_force_n; sat(u) is applied here.
  void derivatives(const State& x, double u_m, StateDerivative& dxdt) const noexcept {
    derivatives_with_load(x, u_m, p_.load_force_n, dxdt);
  }
  /// The same at time t, with the load F_L(t) of the profile.
  void derivatives(double t_s, const State& x, double u_m, StateDerivative& dxdt) const noexcept {
    derivatives_with_load(x, u_m, load_.force_n(t_s, p_.load_force_n), dxdt);
  }
  /// Eqs. (1)-(2) with the external load given [N].
  void derivatives_with_load(const State& x, double u_m, double load_force_n,
                             StateDerivative& dxdt) const noexcept;

  /// Valve load flow Q(sat u, p_L) [m³/s] (DESIGN.md §1).
  [[nodiscard]] double valve_flow(double u_m, double p_L_pa) const noexcept;

  [[nodiscard]] double sat(double u_m) const noexcept { return ehs::sat(u_m, p_.spool); }

 private:
  ActuatorParams p_;
  LoadProfile load_;
  double inv_mass_;          // 1/m                    [1/kg]
  double pressure_gain_;     // 4 β_e / V_t            [Pa/m³]
  double flow_gain_;         // C_d ω / √ρ             [m²/√(kg/m³)]
};

inline double Actuator::valve_flow(double u_m, double p_L_pa) const noexcept {
  const double x_v = sat(u_m);
  // Both roots depend on p_L alone, so they are taken without waiting for u (the end of the
  // controller's chain); x_v's sign then picks one. At x_v = 0 either gives Q = 0.
  const double root_pos = pressure_drop_root(p_.supply_pressure_pa, p_L_pa, 1.0, p_.valve_law);
  const double root_neg = pressure_drop_root(p_.supply_pressure_pa, p_L_pa, -1.0, p_.valve_law);
  return flow_gain_ * x_v * (x_v < 0.0 ? root_neg : root_pos);
}

inline void Actuator::derivatives_with_load(const State& x, double u_m, double load_force_n,
                                            StateDerivative& dxdt) const noexcept {
  dxdt.dy_m_s = x.v_m_s;
  // Eq. (1): m ÿ = −b ẏ − k y + A_p p_L − F_L
  dxdt.dv_m_s2 = inv_mass_ * (-p_.damping_n_s_m * x.v_m_s - p_.stiffness_n_m * x.y_m +
                              p_.piston_area_m2 * x.p_L_pa - load_force_n);
  // Eq. (2): ṗ_L = 4β_e/V_t (−A_p ẏ − C_tl p_L + Q)
  dxdt.dp_L_pa_s = pressure_gain_ * (-p_.piston_area_m2 * x.v_m_s -
                                     p_.leakage_m3_s_pa * x.p_L_pa + valve_flow(u_m, x.p_L_pa));
}

/// θ_z0(p_L, u) = √(p_s − sgn(u)·p_L), eq. (3) with the sign inside the root (DESIGN.md §2)
/// [√Pa]. Clamped at 0 for |p_L| ≥ p_s.
[[nodiscard]] double theta_z0(const ActuatorParams& p, double p_L_pa, double u_m) noexcept;
/// θ_z1 = V_t √ρ / (4 β_e C_d ω), eq. (4)   [m²·√(kg/m³)/Pa].
[[nodiscard]] double theta_z1(const ActuatorParams& p) noexcept;
/// θ_z2 = A_p √ρ / (C_d ω), eq. (5)   [m·√(kg/m³)].
[[nodiscard]] double theta_z2(const ActuatorParams& p) noexcept;
/// θ_z3 = C_tl √ρ / (C_d ω)   [m²·√(kg/m³)/(s·Pa)]: the leakage group that makes eq. (7) the same equation as (2).
/// Eq. (6) as printed has an extra 1/A_p, C_tl √ρ/(A_p C_d ω); with it, (7) would not follow
/// from (2) (the leakage term would be 1/A_p ≈ 5000 times too large). See theta_z3_as_printed.
[[nodiscard]] double theta_z3(const ActuatorParams& p) noexcept;
/// Eq. (6) exactly as printed, C_tl √ρ / (A_p C_d ω); kept for comparison only.
[[nodiscard]] double theta_z3_as_printed(const ActuatorParams& p) noexcept;

/// Right-hand side of eq. (9), θ_z1 ṗ_L = −θ_z2 ẏ − θ_z3 p_L + θ_z0 u − δ̄, with
/// δ̄ = θ_z0 δ (eq. 10) and δ = u − sat(u) (eq. 8). Returns θ_z1·ṗ_L. It equals θ_z1 times the
/// ṗ_L of eq. (2) wherever the valve root is not clamped (|p_L| < p_s).
[[nodiscard]] double scaled_pressure_rate_eq9(const ActuatorParams& p, const State& x,
                                              double u_m) noexcept;

/// δ̄ = θ_z0(p_L, u)·(u − sat u), eq. (10).
[[nodiscard]] double delta_bar(const ActuatorParams& p, double p_L_pa, double u_m) noexcept;

}  // namespace ehs
