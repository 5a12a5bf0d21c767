#include "ehs/core/control/pid.hpp"

#include <cmath>

namespace ehs {




Pid::Pid(const PidConfig& config, const SpoolLimits& spool, Prevalidated) noexcept : c_(config), spool_(spool) {
  reset();
}

double Pid::integrator_rate(double e_m, double v_m) const noexcept {
  const double excess = v_m - sat(v_m, spool_);  // δ of eq. (8) for this controller's output
  switch (c_.anti_windup) {
    case AntiWindup::back_calculation: return c_.k_i * e_m - excess / c_.tracking_time_s;
    case AntiWindup::clamping: return excess * e_m > 0.0 ? 0.0 : c_.k_i * e_m;
    case AntiWindup::none: break;
  }
  return c_.k_i * e_m;
}

void Pid::evaluate(const Measurement& m, const ReferenceSample& ref, const StateVector& xc,
                   StateVector& dxc, ControlSignals& out) const noexcept {
  out = ControlSignals{};
  if (!is_finite(m) || !is_finite(ref) || !std::isfinite(xc[0]) || !std::isfinite(xc[1])) {
    out.measurement_ok = false;
    dxc = {0.0, 0.0};
    return;
  }
  const double e = ref.y_m - m.y_m;
  const double filtered_rate = c_.derivative_filter_rad_s * (e - xc[1]);  // dx_f/dt
  const double p_term = c_.k_p * e;
  const double d_term = c_.k_d * filtered_rate;
  const double ff_term = c_.feedforward_s * ref.dy_m_s;
  const double v = p_term + xc[0] + d_term + ff_term;
  dxc[0] = integrator_rate(e, v);
  dxc[1] = filtered_rate;
  out.u_m = v;
  out.e_m = e;
  out.r_m_s = ref.dy_m_s - m.v_m_s;
  out.own = {p_term, xc[0], d_term, ff_term};  // kSignals' order
}

}  // namespace ehs
