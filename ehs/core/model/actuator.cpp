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
  c_ = plant_coefficients(p_.mass_kg, p_.damping_n_s_m, p_.stiffness_n_m, p_.piston_area_m2, p_.bulk_modulus_pa,
                          p_.half_volume_m3, p_.leakage_m3_s_pa, p_.discharge_coeff, p_.area_gradient_m,
                          p_.oil_density_kg_m3, p_.supply_pressure_pa, p_.valve_law);
  valve_ = valve_model(p_);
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
