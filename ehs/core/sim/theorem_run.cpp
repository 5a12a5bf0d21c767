#include "ehs/core/sim/theorem_run.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "ehs/core/analysis/lumped_uncertainty.hpp"
#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/reference/reference.hpp"
#include "ehs/core/sim/run.hpp"

namespace ehs {

namespace {

// Along a run, at every integration step: sup |e| (whole run and second half), sup |f_r|,
// sup |f_z| and how often they exceed ρ_r, ρ_z.
struct TermsSink {
  const Actuator& plant;
  const RobustNnBackstepping& ctrl;
  double half_time_s;
  TheoremRun& out;
  const std::atomic<bool>* cancel;
  std::size_t over_rho_r = 0, over_rho_z = 0;

  void operator()(const Sample& s) {
    if (cancel != nullptr && out.steps % 4096 == 0 && cancel->load()) throw TheoremRunCancelled();
    const ErrorSystemPoint pt{s.x, s.ref, s.signals.u_m};
    const double e = std::abs(s.ref.y_m - s.x.y_m);
    const double f_r = std::abs(lumped_f_r(plant.params(), ctrl.config(), pt));
    const double f_z = std::abs(lumped_f_z(plant, ctrl, pt));
    out.sup_abs_error_m = std::max(out.sup_abs_error_m, e);
    if (s.t_s >= half_time_s) out.sup_abs_error_tail_m = std::max(out.sup_abs_error_tail_m, e);
    if (f_r > out.sup_f_r_pa) {
      out.sup_f_r_pa = f_r;
      out.t_sup_f_r_s = s.t_s;
    }
    if (f_z > out.sup_f_z) {
      out.sup_f_z = f_z;
      out.t_sup_f_z_s = s.t_s;
    }
    out.sup_f_z_as_printed = std::max(out.sup_f_z_as_printed, std::abs(lumped_f_z_as_printed(plant, ctrl, pt)));
    ++out.steps;
    if (f_r > ctrl.config().rho_r) ++over_rho_r;
    if (f_z > ctrl.config().rho_z) ++over_rho_z;
  }
};

}  // namespace

TheoremNumbers theorem1_numbers_for(const Scenario& scenario, TheoremBounds& bounds, bool kappa_z_max) {
  const std::pair<Argument, double> assumed[] = {{kWBarArgument, bounds.w_bar},
                                                 {kEpsBarArgument, bounds.eps_bar},
                                                 {kKnArgument, bounds.k_n},
                                                 {kKappaZArgument, bounds.kappa_z}};
  for (const auto& [argument, value] : assumed) {
    if (kappa_z_max && argument.keyword == kKappaZArgument.keyword) continue;  // computed below
    if (!(std::isfinite(value) && value > 0.0)) {
      throw ArgumentError(argument, check::format_value(value), "must be finite and > 0");
    }
  }
  const RobustNnConfig& c = scenario.config<RobustNnConfig>();
  TheoremNumbers n = theorem1_numbers(c, scenario.plant, bounds);
  if (!kappa_z_max) return n;
  if (!(n.kappa_z_max > 0.0)) {
    std::string text("k_z = ");
    text.append(check::format_value(c.k_z)).append(" leaves no positive kappa_z (k_z - k_n eps_bar^2 - ");
    text.append("k_n k_w^2 w_bar^4/16 = ").append(check::format_value(n.kappa_z_max)).append(")");
    throw ArgumentError(kKappaZArgument, "max", text);
  }
  bounds.kappa_z = n.kappa_z_max;
  return theorem1_numbers(c, scenario.plant, bounds);
}

bool TheoremRun::respects_ultimate(const TheoremNumbers& n) const {
  return respects_bound(sup_abs_error_tail_m, n.e_ultimate_bound_m);
}

bool TheoremRun::respects_bound_at_end() const { return respects_bound(sup_abs_error_tail_m, e_bound_at_end_m); }

TheoremRun run_against_theorem1(const Scenario& scenario, const TheoremNumbers& numbers,
                                const TheoremBounds& bounds, const std::atomic<bool>* cancel) {
  Scenario r = scenario;
  r.sim.output_interval_s = r.sim.dt_s;
  const RobustNnConfig& c = r.config<RobustNnConfig>();
  const Actuator plant(r.plant);
  const RobustNnBackstepping ctrl(c, r.nominal());
  TheoremRun out;
  TermsSink sink{plant, ctrl, 0.5 * r.sim.duration_s, out, cancel};
  out.sim = run_scenario(r, sink).sim;
  // V(0) with the worst weight error the assumptions allow, |w̃(0)| ≤ w̄ + |ŵ(0)|; e(0) and
  // r(0) from the scenario's own reference, whatever its kind (eqs. 11-12).
  const auto& x0 = r.sim.initial_state;
  const ReferenceSample yd0 = Reference(r.reference).sample(0.0);
  const double e0 = yd0.y_m - x0.y_m;
  const double r0 = yd0.dy_m_s - x0.v_m_s + c.k_e * e0;
  const double z0 = x0.p_L_pa - ctrl.virtual_pressure(r0);
  out.v0 = lyapunov_value(c, r.plant, e0, r0, z0, bounds.w_bar + std::abs(c.w_hat_initial));
  out.v_at_end = lyapunov_bound_at(numbers, out.v0, out.sim.t_end_s);
  out.e_bound_at_end_m = std::sqrt(2.0 * out.v_at_end);
  const double steps = static_cast<double>(std::max<std::size_t>(out.steps, 1));
  out.f_r_over_rho_fraction = static_cast<double>(sink.over_rho_r) / steps;
  out.f_z_over_rho_fraction = static_cast<double>(sink.over_rho_z) / steps;
  return out;
}

}  // namespace ehs
