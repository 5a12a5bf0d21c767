#include "ehs/core/control/aux_backstepping.hpp"

#include <cmath>

#include "ehs/core/math/smooth_abs.hpp"

namespace ehs {


AuxBackstepping::AuxBackstepping(const BacksteppingConfig& stages, const AuxBacksteppingConfig& aux,
                                 const ActuatorParams& nominal, Prevalidated) noexcept
    : model_(stages, nominal, kPrevalidated), c_(aux) {
  reset();
}

double AuxBackstepping::lambda_rate(double lambda_pa, double z3_bar_pa, double shortfall_pa_s) const noexcept {
  double rate = -c_.c_lambda_per_s * lambda_pa + shortfall_pa_s;
  if (std::abs(lambda_pa) >= c_.mu_pa) {
    const double push = std::abs(z3_bar_pa * shortfall_pa_s) +
                        0.5 * shortfall_pa_s * shortfall_pa_s / c_.c_lambda_per_s;
    rate -= push / lambda_pa;  // (…) λ/λ² = (…)/λ
  }
  return rate;
}

void AuxBackstepping::evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& xc,
                               StateVector& dxc, ControlSignals& out) const noexcept {
  out = ControlSignals{};
  dxc[0] = 0.0;
  if (!is_finite(m) || !is_finite(ref) || !std::isfinite(xc[0])) {
    out.measurement_ok = false;
    return;
  }
  const double lambda = xc[0];
  const BacksteppingStages st = model_.stages(m, ref);
  const double z3_bar = st.z3_pa - lambda;
  const double q = model_.demanded_flow(m, st, lambda, -c_.c_lambda_per_s * lambda);
  const double u = model_.spool_for_flow(q, m.p_L_pa, out.theta_z0);
  const auto& lim = model_.nominal().spool;
  const double du = sat(u, lim) - u;                                               // Δu
  const double b_u = model_.pressure_gain() * model_.valve_gain(m.p_L_pa, sgn(u));  // K_h g
  dxc[0] = lambda_rate(lambda, z3_bar, b_u * du);
  out.u_m = u;
  out.e_m = -st.z1_m;
  out.r_m_s = -st.z2_m_s;
  out.p_Ld_pa = st.alpha2_pa;
  out.z_pa = z3_bar;
}

}  // namespace ehs
