#include "ehs/core/analysis/lumped_uncertainty.hpp"

#include <cmath>

namespace ehs {

namespace {

struct Errors {
  double e, e_dot, r;
};

Errors errors(const RobustNnConfig& c, const ErrorSystemPoint& pt) noexcept {
  const double e = pt.ref.y_m - pt.x.y_m;         // (11)
  const double e_dot = pt.ref.dy_m_s - pt.x.v_m_s;
  return {e, e_dot, e_dot + c.k_e * e};           // (12)
}

}  // namespace

double lumped_f_r(const ActuatorParams& p, const RobustNnConfig& c, const ErrorSystemPoint& pt) noexcept {
  const auto [e, e_dot, r] = errors(c, pt);
  (void)e_dot;
  const double A = p.piston_area_m2;
  // (14)
  return (p.stiffness_n_m * pt.ref.y_m + p.damping_n_s_m * pt.ref.dy_m_s + p.mass_kg * pt.ref.ddy_m_s2 +
          p.load_force_n) / A +
         (p.mass_kg * c.k_e - p.damping_n_s_m) / A * r +
         (p.damping_n_s_m * c.k_e / A - p.mass_kg * c.k_e * c.k_e / A - p.stiffness_n_m / A + 1.0) * e;
}

double virtual_pressure_rate(const Actuator& plant, const RobustNnBackstepping& ctrl,
                             const ErrorSystemPoint& pt) noexcept {
  const auto& c = ctrl.config();
  const auto [e, e_dot, r] = errors(c, pt);
  (void)e;
  StateDerivative dx{};
  plant.derivatives(pt.x, pt.u_m, dx);
  const double r_dot = (pt.ref.ddy_m_s2 - dx.dv_m_s2) + c.k_e * e_dot;  // d/dt of (12)
  return ctrl.virtual_pressure_slope(r) * r_dot;  // ∂p_Ld/∂r of (18)
}

double lumped_f_z(const Actuator& plant, const RobustNnBackstepping& ctrl, const ErrorSystemPoint& pt) noexcept {
  const auto& p = plant.params();
  const auto& c = ctrl.config();
  const auto [e, e_dot, r] = errors(c, pt);
  (void)e_dot;
  const double p_Ld = ctrl.virtual_pressure(r);  // (18)
  const double z = pt.x.p_L_pa - p_Ld;           // (16)
  return -theta_z2(p) * pt.ref.dy_m_s - theta_z1(p) * virtual_pressure_rate(plant, ctrl, pt) -
         theta_z2(p) * c.k_e * e + (theta_z2(p) - 1.0) * r - theta_z3(p) * (z + p_Ld);
}

double lumped_f_z_as_printed(const Actuator& plant, const RobustNnBackstepping& ctrl,
                             const ErrorSystemPoint& pt) noexcept {
  const auto& p = plant.params();
  const auto& c = ctrl.config();
  const auto [e, e_dot, r] = errors(c, pt);
  (void)e_dot;
  const double z = pt.x.p_L_pa - ctrl.virtual_pressure(r);
  // (21) as printed
  return -theta_z2(p) * pt.ref.dy_m_s - theta_z1(p) * virtual_pressure_rate(plant, ctrl, pt) -
         theta_z2(p) * c.k_e * e + (theta_z2(p) - theta_z3(p) * c.k_r - 1.0) * r - theta_z3(p) * z;
}

}  // namespace ehs
