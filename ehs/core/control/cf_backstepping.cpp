#include "ehs/core/control/cf_backstepping.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ehs {

CfBackstepping::CfBackstepping(const RobustNnConfig& paper, const CommandFilterConfig& filter,
                               const DisturbanceObserverConfig& observer, const ActuatorParams& nominal,
                               Prevalidated) noexcept
    : paper_(paper, nominal, kPrevalidated), step_(filter, nominal, kPrevalidated),
      dob_(observer, nominal, kPrevalidated) {
  // ṗ_L = (4β_e/V_t)(… + C_d ω/√ρ · θ x_v), eq. (2).
  g_kq_ = 4.0 * nominal.bulk_modulus_pa / nominal.half_volume_m3 * nominal.discharge_coeff * nominal.area_gradient_m /
          std::sqrt(nominal.oil_density_kg_m3);
  k_xi_ = g_kq_ * paper.k_z;
  reset();
}

void CfBackstepping::evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& xc,
                              StateVector& dxc, ControlSignals& out) const noexcept {
  out = ControlSignals{};
  bool finite = is_finite(m) && is_finite(ref);
  for (const double x : xc) finite = finite && std::isfinite(x);
  if (!finite) {
    out.measurement_ok = false;
    out.w_hat = xc[0];
    dxc = {};
    return;
  }
  const RobustNnConfig& c = paper_.config();
  const double w_hat = xc[0];
  const double x_c1 = xc[1];
  const double x_v_hat = xc[3];
  const double xi = step_.config().compensation ? xc[4] : 0.0;
  // The paper's stages, (11)-(18) and (16).
  const double e = ref.y_m - m.y_m;                                // (11)
  const double r = ref.dy_m_s - m.v_m_s + c.k_e * e;               // (12)
  const double p_friction = paper_.friction_pressure(ref.dy_m_s);
  const double f_r_hat = dob_.motion.estimate(xc[5], r);           // disturbance_observer.hpp
  const double p_Ld = paper_.virtual_pressure(r) + p_friction + f_r_hat;  // (18) + feed-forwards
  const double z = m.p_L_pa - p_Ld;                                // (16)
  dxc[5] = dob_.motion.rate(f_r_hat, p_friction - e - m.p_L_pa);   // g of (13)
  const double f_z_hat = dob_.pressure.estimate(xc[6], z);
  dxc[6] = dob_.pressure.rate(f_z_hat, r + paper_.theta_z0_for(x_v_hat, m.p_L_pa) * x_v_hat);  // g of (20)
  const double z_bar = z - xi;                                     // Farrell (11)
  // (25)-(26) on the compensated error, the linear term on z itself: −k_z z = −k_z z̄ − k_z ξ.
  double sigma = 0.0;
  double delta_hat = 0.0;
  if (c.nn_enabled) {
    sigma = paper_.activation(z_bar);
    delta_hat = w_hat * sigma;                                     // (26)
    dxc[0] = paper_.weight_rate(w_hat, sigma, z_bar);              // (27)
  } else {
    dxc[0] = 0.0;
  }
  const double v = paper_.robust_term(z_bar) - c.k_z * xi + delta_hat - f_z_hat;
  const double theta = paper_.theta_z0_for(v, m.p_L_pa);
  const double x_vd = v / theta;
  // The command filter (Farrell 6) and the spool step (spool_step.hpp).
  const double u = step_.command(x_vd, &xc[1], &dxc[1]);
  // The compensating signal (Farrell 11): what the filter's x_c1 gives the pressure stage
  // beyond what it asked for.
  dxc[4] = step_.config().compensation ? -k_xi_ * xc[4] + g_kq_ * (theta * x_c1 - v) : 0.0;
  out.u_m = u;
  out.e_m = e;
  out.r_m_s = r;
  out.p_Ld_pa = p_Ld;
  out.z_pa = z;
  out.v = v;
  out.theta_z0 = theta;
  out.sigma = sigma;
  out.delta_hat = delta_hat;
  out.w_hat = w_hat;
  out.own = {x_vd, x_c1, x_v_hat, xi, f_r_hat, f_z_hat};  // kSignals' order
}

CfBackstepping::StateVector CfBackstepping::project(const StateVector& xc) const noexcept {
  const double w_bar = paper_.config().weight_bound;
  return {std::clamp(xc[0], -w_bar, w_bar), xc[1], xc[2], xc[3], xc[4], xc[5], xc[6]};
}

}  // namespace ehs
