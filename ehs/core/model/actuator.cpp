#include "ehs/core/model/actuator.hpp"

#include <cmath>

#include "ehs/core/validation.hpp"

namespace ehs {

void ActuatorParams::validate(check::Problems& problems) const {
  // Each number's own bound (> 0, >= 0, < 0, finite) as describe() declares it; below, only
  // the bounds between keys. The rig's physics are checked whether on or off, so that a value
  // written in a file is never silently wrong, only unused. valve.spool_lower_m < 0 <
  // spool_upper_m: the valve must be able to close (sgn(sat u) = sgn(u), which eq. (9)'s
  // θ_z0(p_L, u) relies on).
  check::check_value_bounds(problems, *this);
  ComponentParameters::validate(*this, problems);
  // The checks between slots.
  if (cylinder.is<TwoChamberCylinder<>>() && valve_law != ValveLaw::signed_load_pressure) {
    problems.add_text("valve.law", "\"unsigned\"",
                      "must be \"signed\" with plant.model = \"two_chamber\" (its metering edges have their own drops)");
  }
  if (pressure_limits && !cylinder.is<TwoChamberCylinder<>>()) {
    problems.add_text("pressure_limits.enabled", "true",
                      "needs plant.model = \"two_chamber\" (the limits act on the chamber pressures)");
  }
}

void ActuatorParams::validate() const { check::throw_if_invalid(*this); }

Actuator::Actuator(const ActuatorParams& params, const LoadProfile& load) : p_(params), load_(load) {
  p_.validate();
  load_.validate();
  c_ = plant_coefficients(p_);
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
