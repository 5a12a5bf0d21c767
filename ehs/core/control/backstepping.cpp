#include "ehs/core/control/backstepping.hpp"

#include <algorithm>
#include <cmath>

#include "ehs/core/math/smooth_abs.hpp"

namespace ehs {


BacksteppingModel::BacksteppingModel(const BacksteppingConfig& config, const ActuatorParams& nominal,
                                     Prevalidated) noexcept
    : c_(config), p_(nominal) {
  valve_ = valve_model(p_);
  k_h_ = 4.0 * p_.bulk_modulus_pa / p_.half_volume_m3;
}

BacksteppingStages BacksteppingModel::stages(const Measurement& m, const ReferenceSample& ref) const noexcept {
  const double mass = p_.mass_kg;
  const double area = p_.piston_area_m2;
  const double b = p_.damping_n_s_m;
  const double k = p_.stiffness_n_m;
  const double c1 = c_.c1_per_s;
  const double c2 = c_.c2_per_s;
  BacksteppingStages s;
  const double acc = (area * m.p_L_pa - b * m.v_m_s - k * m.y_m - p_.load_force_n) / mass;  // a(x), eq. (1)
  s.z1_m = m.y_m - ref.y_m;
  const double dz1 = m.v_m_s - ref.dy_m_s;
  const double alpha1 = ref.dy_m_s - c1 * s.z1_m;
  const double dalpha1 = ref.ddy_m_s2 - c1 * dz1;
  const double ddalpha1 = ref.dddy_m_s3 - c1 * (acc - ref.ddy_m_s2);
  s.z2_m_s = m.v_m_s - alpha1;
  const double dz2 = acc - dalpha1;
  s.alpha2_pa = (mass / area) * (dalpha1 - c2 * s.z2_m_s - s.z1_m) +
                (b * m.v_m_s + k * m.y_m + p_.load_force_n) / area;
  s.dalpha2_pa_s = (mass / area) * (ddalpha1 - c2 * dz2 - dz1) + (b * acc + k * m.v_m_s) / area;
  s.z3_pa = m.p_L_pa - s.alpha2_pa;
  return s;
}

double BacksteppingModel::demanded_flow(const Measurement& m, const BacksteppingStages& st, double lambda_pa,
                                        double extra_pa_s) const noexcept {
  const double wanted_rate = st.dalpha2_pa_s - c_.c3_per_s * (st.z3_pa - lambda_pa) -
                             (p_.piston_area_m2 / p_.mass_kg) * st.z2_m_s + extra_pa_s;
  // ṗ_L = K_h (g u − A_p ẏ − C_tl p_L), eq. (2), solved for g u.
  return wanted_rate / k_h_ + p_.piston_area_m2 * m.v_m_s + p_.leakage_m3_s_pa * m.p_L_pa;
}

double BacksteppingModel::spool_for_flow(double q_m3_s, double p_L_pa, double& root_sqrt_pa) const noexcept {
  const double g = valve_gain(p_L_pa, sgn(q_m3_s));  // sgn(u) = sgn(q): g > 0
  root_sqrt_pa = g / valve_.flow_gain();
  return q_m3_s / g;
}

Backstepping::Backstepping(const BacksteppingConfig& config, const ActuatorParams& nominal, Prevalidated) noexcept
    : model_(config, nominal, kPrevalidated) {
  reset();
}

void Backstepping::evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& /*xc*/,
                            StateVector& /*dxc*/, ControlSignals& out) const noexcept {
  out = ControlSignals{};
  if (!is_finite(m) || !is_finite(ref)) {
    out.measurement_ok = false;
    return;
  }
  const BacksteppingStages st = model_.stages(m, ref);
  const double q = model_.demanded_flow(m, st, 0.0, 0.0);
  out.u_m = model_.spool_for_flow(q, m.p_L_pa, out.theta_z0);
  out.e_m = -st.z1_m;
  out.r_m_s = -st.z2_m_s;
  out.p_Ld_pa = st.alpha2_pa;
  out.z_pa = st.z3_pa;
}

}  // namespace ehs
