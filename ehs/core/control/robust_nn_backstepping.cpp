#include "ehs/core/control/robust_nn_backstepping.hpp"

#include <algorithm>
#include <cmath>

#include "ehs/core/math/smooth_abs.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

void RobustNnConfig::validate(check::Problems& problems) const {
  problems.positive("controller.k_e", k_e);
  problems.positive("controller.k_r", k_r);
  problems.positive("controller.k_z", k_z);
  problems.positive("controller.gamma_w", gamma_w);
  problems.positive("controller.k_w", k_w);
  problems.positive("controller.rho_r", rho_r);
  problems.positive("controller.rho_z", rho_z);
  problems.positive("controller.eps_r", eps_r);
  problems.positive("controller.eps_z", eps_z);
  problems.positive("controller.xi", xi);
  problems.positive("controller.sigma_input_scale_per_pa", sigma_input_scale_per_pa);
  const bool bound_ok = !std::isnan(weight_bound) && weight_bound > 0.0;
  if (!bound_ok) {
    problems.add("controller.weight_bound", weight_bound, "must be > 0 (inf disables the projection)");
  }
  if (problems.finite("controller.w_hat_initial", w_hat_initial) && bound_ok &&
      std::abs(w_hat_initial) > weight_bound) {
    problems.add("controller.w_hat_initial", w_hat_initial,
                 "must satisfy |w_hat_initial| <= controller.weight_bound = " +
                     check::format_value(weight_bound));
  }
  problems.positive("controller.theta_floor_pa", theta_floor_pa);
  problems.positive("controller.supply_pressure_pa", supply_pressure_pa);
}

void RobustNnConfig::validate() const { check::throw_if_invalid(*this); }

RobustNnBackstepping::RobustNnBackstepping(const RobustNnConfig& config) : c_(config) {
  c_.validate();
  sqrt_xi_ = std::sqrt(c_.xi);
  rho_r2_ = c_.rho_r * c_.rho_r;
  rho_z2_ = c_.rho_z * c_.rho_z;
  sqrt_p_s_ = theta_z0_for(0.0, 0.0);
  reset();
}

double RobustNnBackstepping::virtual_pressure(double r_m_s) const noexcept {
  // (18): p_Ld = k_r r + ρ_r² r / (ρ_r |r|_ξ + ε_r). With |r|_ξ = r²/q, q = √(r² + ξ) + √ξ
  // (smooth_abs.hpp), the robust part is ρ_r² r q / (ρ_r r² + ε_r q): one division, not two.
  const double r2 = r_m_s * r_m_s;
  if (r2 > 1e300) {  // r² would overflow: |r|_ξ = |r| − √ξ to every digit
    return c_.k_r * r_m_s + rho_r2_ * r_m_s / (c_.rho_r * smooth_abs(r_m_s, c_.xi) + c_.eps_r);
  }
  const double q = std::sqrt(r2 + c_.xi) + sqrt_xi_;
  return c_.k_r * r_m_s + rho_r2_ * r_m_s * q / (c_.rho_r * r2 + c_.eps_r * q);
}

double RobustNnBackstepping::robust_term(double z_pa) const noexcept {
  // (25) without δ̂: −k_z z − ρ_z² z / (ρ_z |z| + ε_z)
  return -c_.k_z * z_pa - rho_z2_ * z_pa / (c_.rho_z * std::abs(z_pa) + c_.eps_z);
}

double RobustNnBackstepping::activation(double z_pa) const noexcept {
  // tanh(x) = 1 − 2/(e^{2x} + 1): one exp instead of glibc's expm1-based tanh, which was a
  // fifth of a closed-loop step's time. Its error is absolute, ≤ 2e-16 (relative error grows
  // as |x| → 0, where σ ≈ x is tiny anyway); e^{2x} = inf gives 1 and 0 gives −1, so no NaN
  // for finite z.
  const double x = c_.sigma_input_scale_per_pa * z_pa;
  return 1.0 - 2.0 / (std::exp(2.0 * x) + 1.0);
}

double RobustNnBackstepping::weight_rate(double w_hat, double sigma, double z_pa) const noexcept {
  // (27): dŵ/dt = −γ_w σ z − k_w γ_w |z| ŵ
  const double rate = -c_.gamma_w * sigma * z_pa - c_.k_w * c_.gamma_w * std::abs(z_pa) * w_hat;
  // Projection: at the boundary |ŵ| = w̄, drop the outward component.
  if (std::abs(w_hat) >= c_.weight_bound && w_hat * rate > 0.0) return 0.0;
  return rate;
}

double RobustNnBackstepping::theta_z0_for(double v, double p_L_pa) const noexcept {
  const double s = c_.valve_law == ValveLaw::signed_load_pressure ? sgn(v) : 1.0;
  return std::sqrt(std::max(c_.supply_pressure_pa - s * p_L_pa, c_.theta_floor_pa));
}

void RobustNnBackstepping::evaluate(const Measurement& m, const ReferenceSample& ref,
                                    const StateVector& xc, StateVector& dxc,
                                    ControlSignals& out) const noexcept {
  if (!is_finite(m) || !is_finite(ref) || !std::isfinite(xc[0])) {
    out = ControlSignals{};
    out.measurement_ok = false;
    out.w_hat = xc[0];
    dxc[0] = 0.0;
    return;
  }
  const double w_hat = xc[0];
  const double e = ref.y_m - m.y_m;                      // (11)
  const double e_dot = ref.dy_m_s - m.v_m_s;
  const double r = e_dot + c_.k_e * e;                   // (12)
  const double p_Ld = virtual_pressure(r);               // (18)
  const double z = m.p_L_pa - p_Ld;                      // (16)
  double sigma = 0.0;
  double delta_hat = 0.0;
  if (c_.nn_enabled) {
    sigma = activation(z);
    delta_hat = w_hat * sigma;                           // (26)
    dxc[0] = weight_rate(w_hat, sigma, z);               // (27)
  } else {
    dxc[0] = 0.0;
  }
  // Bracket of (25), v = −k_z z − ρ_z² z/D + δ̂ with D = ρ_z|z| + ε_z > 0, kept as N/D:
  // N carries v's sign (for θ_z0), and u = N/(D θ_z0) takes one division, not two. Where
  // N could overflow (|z| > 1e100 Pa, far outside any plant) the two-division form is used.
  double v, th0;
  if (std::abs(z) < 1e100) {
    // θ_z0 for v > 0 and for v < 0 (DESIGN.md §2) depend on p_L alone: both roots are taken
    // while v is being computed, so neither waits for sgn v. They are theta_z0_for(±1, p_L)
    // written out: g++ 12 -O2 keeps those calls, and evaluate() then took 28.8-29.0 ns
    // against 23.0-24.9 ns (BM_ControllerEvaluate, alternated).
    const bool signed_law = c_.valve_law == ValveLaw::signed_load_pressure;
    const double s_neg = signed_law ? -1.0 : 1.0;
    const double th_pos = std::sqrt(std::max(c_.supply_pressure_pa - m.p_L_pa, c_.theta_floor_pa));
    const double th_neg = std::sqrt(std::max(c_.supply_pressure_pa - s_neg * m.p_L_pa, c_.theta_floor_pa));
    const double D = c_.rho_z * std::abs(z) + c_.eps_z;
    const double N = (delta_hat - c_.k_z * z) * D - rho_z2_ * z;  // sgn v = sgn N
    th0 = N < 0.0 ? th_neg : (N > 0.0 || !signed_law ? th_pos : sqrt_p_s_);
    out.u_m = N / (D * th0);                             // (25)
    v = out.u_m * th0;
  } else {
    v = robust_term(z) + delta_hat;
    th0 = theta_z0_for(v, m.p_L_pa);
    out.u_m = v / th0;                                   // (25)
  }
  out.e_m = e;
  out.r_m_s = r;
  out.p_Ld_pa = p_Ld;
  out.z_pa = z;
  out.v = v;
  out.theta_z0 = th0;
  out.sigma = sigma;
  out.delta_hat = delta_hat;
  out.w_hat = w_hat;
  out.measurement_ok = true;
}

RobustNnBackstepping::StateVector RobustNnBackstepping::project(
    const StateVector& xc) const noexcept {
  return {std::clamp(xc[0], -c_.weight_bound, c_.weight_bound)};
}

}  // namespace ehs
