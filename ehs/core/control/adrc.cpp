#include "ehs/core/control/adrc.hpp"

#include <cmath>

namespace ehs {



double Adrc::nominal_b0(AdrcModel model, const ActuatorParams& p) noexcept {
  // The valve's flow per metre of spool at p_L = 0: C_d ω √(p_s/ρ) [m²/s].
  const double flow_per_spool = p.discharge_coeff * p.area_gradient_m * std::sqrt(p.supply_pressure_pa / p.oil_density_kg_m3);
  if (model == AdrcModel::first_order) return flow_per_spool / p.piston_area_m2;  // A_p ẏ = Q
  // y''' = (A_p/m) ṗ_L + …, ṗ_L = (4β_e/V_t) Q + … (eqs. 1-2)
  return p.piston_area_m2 / p.mass_kg * (4.0 * p.bulk_modulus_pa / p.half_volume_m3) * flow_per_spool;
}

Adrc::Adrc(const AdrcConfig& config, const ActuatorParams& nominal, Prevalidated) noexcept
    : c_(config), spool_(nominal.spool), law_(nominal.valve_law), supply_pressure_pa_(nominal.supply_pressure_pa) {
  n_ = c_.model == AdrcModel::first_order ? 1 : 3;
  b0_ = c_.b0_scale * nominal_b0(c_.model, nominal);
  sqrt_p_s_ = std::sqrt(supply_pressure_pa_);
  // Gao (11): (s + ω_o)^{n+1} = s^{n+1} + β_1 sⁿ + … + β_{n+1}, β_i = C(n+1, i) ω_o^i;
  // Gao (10): (s + ω_c)ⁿ = sⁿ + k_n s^{n−1} + … + k_1, k_i = C(n, i−1) ω_c^{n−i+1}.
  const double wo = c_.observer_bandwidth_rad_s;
  const double wc = c_.controller_bandwidth_rad_s;
  if (n_ == 1) {
    beta_ = {2.0 * wo, wo * wo, 0.0, 0.0};
    k_ = {wc, 0.0, 0.0};
  } else {
    beta_ = {4.0 * wo, 6.0 * wo * wo, 4.0 * wo * wo * wo, wo * wo * wo * wo};
    k_ = {wc * wc * wc, 3.0 * wc * wc, 3.0 * wc};
  }
  reset();
}

double Adrc::theta(double s, double p_L_pa) const noexcept {
  return floored_pressure_drop_root(supply_pressure_pa_, p_L_pa, sgn(s), law_, c_.theta_floor_pa);
}

void Adrc::evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& xc, StateVector& dxc,
                    ControlSignals& out) const noexcept {
  out = ControlSignals{};
  bool finite = is_finite(m) && is_finite(ref);
  for (const double z : xc) finite = finite && std::isfinite(z);
  if (!finite) {
    out.measurement_ok = false;
    dxc = {};
    return;
  }
  const double e = ref.y_m - m.y_m;
  // Gao (9)-(10): u0 from the estimated states and the reference's derivatives.
  double u0 = 0.0;
  double f_hat = 0.0;
  if (n_ == 1) {
    u0 = k_[0] * (ref.y_m - xc[0]) + ref.dy_m_s;
    f_hat = xc[1];
  } else {
    u0 = k_[0] * (ref.y_m - xc[0]) + k_[1] * (ref.dy_m_s - xc[1]) + k_[2] * (ref.ddy_m_s2 - xc[2]) + ref.dddy_m_s3;
    f_hat = xc[3];
  }
  const double v = (u0 - f_hat) / b0_;  // Gao (8)
  const double u = c_.flow_linearisation ? v * sqrt_p_s_ / theta(v, m.p_L_pa) : v;
  // The observer sees the spool the valve gets, and with the flow linearisation the flow that
  // spool gives at the measured p_L.
  const double u_sat = sat(u, spool_);
  const double input = c_.flow_linearisation ? b0_ * u_sat * theta(u_sat, m.p_L_pa) / sqrt_p_s_ : b0_ * u_sat;
  const double eps = m.y_m - xc[0];  // Gao (6)
  if (n_ == 1) {
    dxc = {xc[1] + beta_[0] * eps + input, beta_[1] * eps, 0.0, 0.0};
  } else {
    dxc = {xc[1] + beta_[0] * eps, xc[2] + beta_[1] * eps, xc[3] + beta_[2] * eps + input, beta_[3] * eps};
  }
  out.u_m = u;
  out.e_m = e;
  out.r_m_s = ref.dy_m_s - m.v_m_s;
  out.own = {u0 / b0_, -f_hat / b0_, eps};  // kSignals' order
}

}  // namespace ehs
