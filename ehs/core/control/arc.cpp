#include "ehs/core/control/arc.hpp"

#include <algorithm>
#include <cmath>


namespace ehs {


Arc::Arc(const ArcConfig& config, const CommandFilterConfig& filter, const ActuatorParams& nominal,
         Prevalidated) noexcept
    : c_(config), step_(filter, nominal, kPrevalidated), through_spool_(config.spool_step && !nominal.valve_dynamics.is<DirectSpool<>>()),
      spool_(nominal.spool), law_(nominal.valve_law), area_m2_(nominal.piston_area_m2),
      pressure_gain_(4.0 * nominal.bulk_modulus_pa / nominal.half_volume_m3), leakage_(nominal.leakage_m3_s_pa),
      flow_gain_(nominal.discharge_coeff * nominal.area_gradient_m / std::sqrt(nominal.oil_density_kg_m3)),
      supply_pressure_pa_(nominal.supply_pressure_pa) {
  if (nominal.cylinder.is<TwoChamberCylinder<>>()) {
    two_chamber_ = true;
    cylinder_ = TwoChamberCylinder<>(nominal);
  }
  // θ̂(0) and its bounds: the nominal plant's m, b, Coulomb force and d = −F_L.
  const double coulomb = nominal.friction.is<StribeckFriction<>>() ? nominal.coulomb_friction_n : 0.0;
  theta0_ = {nominal.mass_kg, nominal.damping_n_s_m, coulomb, -nominal.load_force_n, 0.0, 0.0, 0.0, 0.0};
  lo_ = {nominal.mass_kg / c_.mass_bound_scale, 0.0, 0.0, -nominal.load_force_n - c_.disturbance_max_n};
  hi_ = {nominal.mass_kg * c_.mass_bound_scale, nominal.damping_n_s_m * c_.damping_bound_scale + 1000.0,
         c_.coulomb_max_n, -nominal.load_force_n + c_.disturbance_max_n};
  for (std::size_t i = 0; i < 4; ++i) theta0_[i] = std::min(std::max(theta0_[i], lo_[i]), hi_[i]);
  reset();
}

Arc::StateVector Arc::project(const StateVector& xc) const noexcept {
  StateVector out = xc;
  for (std::size_t i = 0; i < 4; ++i) out[i] = std::min(std::max(out[i], lo_[i]), hi_[i]);
  return out;
}

void Arc::evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& th, StateVector& dth,
                   ControlSignals& out) const noexcept {
  out = ControlSignals{};
  bool finite = is_finite(m) && is_finite(ref);
  for (const double t : th) finite = finite && std::isfinite(t);
  if (!finite) {
    out.measurement_ok = false;
    dth = {};
    return;
  }
  const double k1 = c_.k1_per_s;
  const double k2 = c_.k2_n_s_m;
  const double v = m.v_m_s;
  // The motion step (Yao 11-16).
  const double z1 = m.y_m - ref.y_m;
  const double z1_dot = v - ref.dy_m_s;
  const double x2eq_dot = ref.dy_m_s - k1 * z1;
  const double z2 = v - x2eq_dot;
  const double x2eq_ddot = ref.ddy_m_s2 - k1 * z1_dot;
  const double s = std::tanh(v / c_.friction_velocity_m_s);
  const double s_slope = (1.0 - s * s) / c_.friction_velocity_m_s;
  const double force = area_m2_ * m.p_L_pa;
  const std::array<double, 4> phi{x2eq_ddot, v, s, -1.0};
  const double f_a = th[0] * phi[0] + th[1] * phi[1] + th[2] * phi[2] + th[3] * phi[3];
  const double f_s = -k2 * z2;
  const double f_ld = f_a + f_s;
  const double z3 = force - f_ld;
  // The adaptation (Yao 9): θ̂̇ = Proj(−Γ φ z_2), stopped at a bound it would cross.
  const std::array<double, 4> gamma{c_.gamma_mass, c_.gamma_damping, c_.gamma_coulomb, c_.gamma_disturbance};
  for (std::size_t i = 0; i < 4; ++i) {
    const double rate = -gamma[i] * phi[i] * z2;
    dth[i] = (th[i] >= hi_[i] && rate > 0.0) || (th[i] <= lo_[i] && rate < 0.0) ? 0.0 : rate;
  }
  // The pressure step (Yao 17-22): Ḟ_Ld's computable part, ÿ by the model's estimate.
  const double y_ddot = (force - th[1] * v - th[2] * s + th[3]) / th[0];
  const double x2eq_dddot = ref.dddy_m_s3 - k1 * (y_ddot - ref.ddy_m_s2);
  const double z2_dot = y_ddot - x2eq_ddot;
  double f_ld_dot = th[0] * x2eq_dddot + th[1] * y_ddot + th[2] * s_slope * y_ddot - k2 * z2_dot;
  for (std::size_t i = 0; i < 4; ++i) f_ld_dot += dth[i] * phi[i];
  // The robust gain of the force loop (Yao 20-21): ÿ̂ carries the estimates' errors into Ḟ_Ldc with
  // the gain ∂F_Ld/∂ẏ / θ̂_m, which the loop must outrun, so k_3 is raised by that much times
  // the margin.
  const double dfld_dv = th[1] + th[2] * s_slope - k2 - th[0] * k1;
  const double k3 = c_.k3_per_s + c_.robust_margin * std::abs(dfld_dv) / th[0];
  const double kappa = k1 * k2;
  // Through the spool (spool_step.hpp): the force step sees the filtered x_c1 where it asked for
  // x_vd, G (x_c1 − x_vd) more force rate, which ξ integrates as the loop would (Farrell 11) and
  // the loop's feedback leaves out: z̄_3 = z_3 − ξ.
  const bool compensate = through_spool_ && step_.config().compensation;
  const double xi = compensate ? th[7] : 0.0;
  double root = 0.0;
  double gain = 0.0;
  const double x_vd = spool_for_force_rate(m, f_ld_dot - k3 * (z3 - xi) - kappa * z2, root, gain);
  if (through_spool_) {
    out.u_m = step_.command(x_vd, &th[4], &dth[4]);
    dth[7] = compensate ? -k3 * th[7] + gain * (th[4] - x_vd) : 0.0;
  } else {
    out.u_m = x_vd;
    for (std::size_t i = 4; i < 8; ++i) dth[i] = 0.0;
  }
  out.e_m = ref.y_m - m.y_m;
  out.r_m_s = ref.dy_m_s - v;
  out.p_Ld_pa = f_ld / area_m2_;
  out.z_pa = z3 / area_m2_;
  out.theta_z0 = root;
  out.own = {f_a, f_s, z3, x_vd, xi};  // kSignals' order
}

double Arc::spool_for_force_rate(const Measurement& m, double force_rate_n_s, double& root,
                                 double& gain) const noexcept {
  if (!two_chamber_) {
    // Eq. (2): A_p ṗ_L = Ḟ_d for the flow Q_Ld = A_p ẏ + C_tl p_L + Ḟ_d/(4β_e/V_t · A_p) (Yao 22
    // on the lumped chamber), through the valve at the measured p_L.
    const double q_ld = area_m2_ * m.v_m_s + leakage_ * m.p_L_pa + force_rate_n_s / (pressure_gain_ * area_m2_);
    root = floored_pressure_drop_root(supply_pressure_pa_, m.p_L_pa, sgn(q_ld), law_, c_.theta_floor_pa);
    gain = area_m2_ * pressure_gain_ * flow_gain_ * root;
    return q_ld / (flow_gain_ * root);
  }
  // The two chambers (two_chamber.hpp; Yao 17-22 with their own P_1, P_2):
  //   Ḟ = A_A ṗ_A − A_B ṗ_B = −β_e(A_A²/V_A + A_B²/V_B) ẏ + leakage + β_e k x_v (A_A R_A/V_A + A_B R_B/V_B)
  // with V_A = V_A0 + A_A y, V_B = V_B0 + A_B(L − y) at the measured y, R the metering edges'
  // roots for the sign of x_v, and p_A, p_B the pressures p_L splits into at rest
  // (chamber_pressures_at_rest): the law reads p_L as the paper's laws do.
  const TwoChamberConstants<double>& k = cylinder_.constants();
  const double p_s = k.supply_pressure_pa;
  const double p_t = k.tank_pressure_pa;
  const ChamberPressures pc = chamber_pressures_at_rest(m.p_L_pa, cylinder_.area_ratio(), p_s, p_t);
  const TwoChamberCylinder<>::Volumes vol = cylinder_.volumes(m.y_m);
  const double v_a = vol.a_m3;
  const double v_b = vol.b_m3;
  const double q_int = k.internal_leakage_m3_s_pa * (pc.p_A_pa - pc.p_B_pa);
  const double free_rate =
      k.bulk_modulus_pa * (k.area_a_m2 / v_a * (-k.area_a_m2 * m.v_m_s - q_int - k.external_leakage_m3_s_pa * pc.p_A_pa) -
                           k.area_b_m2 / v_b * (k.area_b_m2 * m.v_m_s + q_int - k.external_leakage_m3_s_pa * pc.p_B_pa));
  const double need = force_rate_n_s - free_rate;
  const double floor = c_.theta_floor_pa;
  const bool extend = need >= 0.0;
  const double r_a = std::sqrt(std::max(extend ? p_s - pc.p_A_pa : pc.p_A_pa - p_t, floor));
  const double r_b = std::sqrt(std::max(extend ? pc.p_B_pa - p_t : p_s - pc.p_B_pa, floor));
  root = r_a;
  gain = k.bulk_modulus_pa * k.edge_gain * (k.area_a_m2 * r_a / v_a + k.area_b_m2 * r_b / v_b);
  return need / gain;
}

}  // namespace ehs
