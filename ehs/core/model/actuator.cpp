#include "ehs/core/model/actuator.hpp"

#include <cmath>

#include "ehs/core/validation.hpp"

namespace ehs {

void ActuatorParams::validate(check::Problems& problems) const {
  problems.positive("plant.mass_kg", mass_kg);
  problems.non_negative("plant.damping_n_s_m", damping_n_s_m);
  problems.non_negative("plant.stiffness_n_m", stiffness_n_m);
  problems.positive("plant.piston_area_m2", piston_area_m2);
  problems.finite("plant.load_force_n", load_force_n);
  problems.positive("plant.bulk_modulus_pa", bulk_modulus_pa);
  problems.positive("plant.half_volume_m3", half_volume_m3);
  problems.non_negative("plant.leakage_m3_s_pa", leakage_m3_s_pa);
  problems.positive("plant.oil_density_kg_m3", oil_density_kg_m3);
  problems.positive("plant.supply_pressure_pa", supply_pressure_pa);
  problems.positive("valve.discharge_coeff", discharge_coeff);
  problems.positive("valve.area_gradient_m", area_gradient_m);
  // The valve must be able to close: sgn(sat u) = sgn(u) only when u_l < 0 < u_u, which
  // eq. (9)'s θ_z0(p_L, u) relies on.
  if (!(std::isfinite(spool.lower_m) && spool.lower_m < 0.0)) {
    problems.add("valve.spool_lower_m", spool.lower_m, "must be finite and < 0");
  }
  if (!(std::isfinite(spool.upper_m) && spool.upper_m > 0.0)) {
    problems.add("valve.spool_upper_m", spool.upper_m, "must be finite and > 0");
  }
}

void ActuatorParams::validate() const { check::throw_if_invalid(*this); }

Actuator::Actuator(const ActuatorParams& params, const LoadProfile& load) : p_(params), load_(load) {
  p_.validate();
  load_.validate();
  inv_mass_ = 1.0 / p_.mass_kg;
  pressure_gain_ = 4.0 * p_.bulk_modulus_pa / p_.half_volume_m3;
  flow_gain_ = p_.discharge_coeff * p_.area_gradient_m / std::sqrt(p_.oil_density_kg_m3);
}

double Actuator::valve_flow(double u_m, double p_L_pa) const noexcept {
  const double x_v = sat(u_m);
  // Both roots depend on p_L alone, so they are taken without waiting for u (the end of the
  // controller's chain); x_v's sign then picks one. At x_v = 0 either gives Q = 0.
  const double root_pos = pressure_drop_root(p_.supply_pressure_pa, p_L_pa, 1.0, p_.valve_law);
  const double root_neg = pressure_drop_root(p_.supply_pressure_pa, p_L_pa, -1.0, p_.valve_law);
  return flow_gain_ * x_v * (x_v < 0.0 ? root_neg : root_pos);
}

void Actuator::derivatives(const State& x, double u_m, StateDerivative& dxdt) const noexcept {
  derivatives_with_load(x, u_m, p_.load_force_n, dxdt);
}

void Actuator::derivatives(double t_s, const State& x, double u_m, StateDerivative& dxdt) const noexcept {
  derivatives_with_load(x, u_m, load_.force_n(t_s, p_.load_force_n), dxdt);
}

void Actuator::derivatives_with_load(const State& x, double u_m, double load_force_n,
                                     StateDerivative& dxdt) const noexcept {
  dxdt.dy_m_s = x.v_m_s;
  // Eq. (1): m ÿ = −b ẏ − k y + A_p p_L − F_L
  dxdt.dv_m_s2 = inv_mass_ * (-p_.damping_n_s_m * x.v_m_s - p_.stiffness_n_m * x.y_m +
                              p_.piston_area_m2 * x.p_L_pa - load_force_n);
  // Eq. (2): ṗ_L = 4β_e/V_t (−A_p ẏ − C_tl p_L + Q)
  dxdt.dp_L_pa_s = pressure_gain_ * (-p_.piston_area_m2 * x.v_m_s -
                                     p_.leakage_m3_s_pa * x.p_L_pa + valve_flow(u_m, x.p_L_pa));
}

double theta_z0(const ActuatorParams& p, double p_L_pa, double u_m) noexcept {
  return pressure_drop_root(p.supply_pressure_pa, p_L_pa, sgn(u_m), p.valve_law);
}

double theta_z1(const ActuatorParams& p) noexcept {
  return p.half_volume_m3 * std::sqrt(p.oil_density_kg_m3) /
         (4.0 * p.bulk_modulus_pa * p.discharge_coeff * p.area_gradient_m);
}

double theta_z2(const ActuatorParams& p) noexcept {
  return p.piston_area_m2 * std::sqrt(p.oil_density_kg_m3) /
         (p.discharge_coeff * p.area_gradient_m);
}

double theta_z3(const ActuatorParams& p) noexcept {
  return p.leakage_m3_s_pa * std::sqrt(p.oil_density_kg_m3) /
         (p.discharge_coeff * p.area_gradient_m);
}

double theta_z3_as_printed(const ActuatorParams& p) noexcept {
  return theta_z3(p) / p.piston_area_m2;
}

double delta_bar(const ActuatorParams& p, double p_L_pa, double u_m) noexcept {
  return theta_z0(p, p_L_pa, u_m) * saturation_excess(u_m, p.spool);  // (10), (8)
}

double scaled_pressure_rate_eq9(const ActuatorParams& p, const State& x, double u_m) noexcept {
  // (9): θ_z1 ṗ_L = −θ_z2 ẏ − θ_z3 p_L + θ_z0 u − δ̄
  return -theta_z2(p) * x.v_m_s - theta_z3(p) * x.p_L_pa + theta_z0(p, x.p_L_pa, u_m) * u_m -
         delta_bar(p, x.p_L_pa, u_m);
}

}  // namespace ehs
