// ehsctl bounds: Theorem 1 in numbers (eqs. 29-48) beside what a simulated run does, and the
// bounds (15) and (22) the design assumes beside the f_r and f_z the run measures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include <fmt/core.h>

#include "commands.hpp"
#include "scenario_options.hpp"
#include "ehs/core/sim/theorem_run.hpp"
#include "ehs/io/summary.hpp"

namespace ehsctl {

namespace {

struct BoundsOptions {
  ScenarioOptions scenario;
  ehs::TheoremBounds bounds;
  std::string kappa_z = "5e-5";
  bool printed_w_tilde = false;
  bool no_run = false;
};

int bounds(BoundsOptions o) {
  const auto resolved = resolve_scenario(o.scenario, "bounds");
  if (!resolved) return kBadInput;
  ehs::Scenario s = *resolved;
  o.bounds.w_tilde_rule = o.printed_w_tilde ? ehs::WeightErrorBound::as_printed : ehs::WeightErrorBound::triangle;
  const bool kappa_max = o.kappa_z == "max";
  if (!kappa_max) {
    try {
      std::size_t used = 0;
      o.bounds.kappa_z = std::stod(o.kappa_z, &used);
      if (used != o.kappa_z.size()) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      print_bad_input("bounds", ehs::ArgumentError(ehs::kKappaZArgument, o.kappa_z, std::string(ehs::kKappaZForms)));
      return kBadInput;
    }
  }
  ehs::TheoremNumbers n;
  try {
    n = ehs::theorem1_numbers_for(s, o.bounds, kappa_max);
  } catch (const std::invalid_argument& e) {
    print_bad_input("bounds", e);
    return kBadInput;
  }
  const auto& c = s.config<ehs::RobustNnConfig>();
  const auto& b = o.bounds;
  fmt::print("Theorem 1 of the paper, in numbers (eqs. 29-48; SI units, see ehs/core/analysis/stability.hpp)\n");
  fmt::print("  gains: k_e = {}, k_r = {}, k_z = {}, gamma_w = {}, k_w = {}, eps_r = {}, eps_z = {}\n", c.k_e, c.k_r,
             c.k_z, c.gamma_w, c.k_w, c.eps_r, c.eps_z);
  fmt::print("  assumed: w_bar = {} (|w| <= w_bar), eps_bar = {} (|eps| <= eps_bar), k_n = {}, kappa_z = {}{}\n",
             b.w_bar, b.eps_bar, b.k_n, b.kappa_z, kappa_max ? " (the largest (29) allows)" : "");
  fmt::print("\ncondition (29): k_z >= kappa_z + k_n eps_bar^2 + k_n k_w^2 w_bar^4/16 = {:.6g}\n", n.k_z_required);
  fmt::print("  configured k_z = {:.6g}: {} (margin {:+.4g}); kappa_z could be at most {:.6g}\n", c.k_z,
             n.condition_29_met ? "met" : "NOT met", n.k_z_margin, n.kappa_z_max);
  fmt::print("\n  b1 = {:.6g}   (32) 1/2 min(1, m/A_p = {:.6g}, theta_z1 = {:.6g})\n", n.b1, n.mass_over_area_kg_m2,
             n.theta_z1);
  fmt::print("  b2 = {:.6g}   (33) 1/2 max(1, m/A_p, theta_z1)\n", n.b2);
  fmt::print("  b3 = {:.6g}   (34) w_tilde_bar^2/(2 gamma_w), w_tilde_bar = {:.6g} ({})\n", n.b3, n.w_tilde_bar,
             b.w_tilde_rule == ehs::WeightErrorBound::triangle ? "w_bar + w_hat_bar" : "w_bar, as printed");
  fmt::print("  eps_n = {:.6g}   (42) eps_r + eps_z + 1/(2 k_n)\n", n.eps_n);
  fmt::print("  kappa_q = {:.6g}   (44) min(k_e, k_r, kappa_z)\n", n.kappa_q);
  fmt::print("  b4 = {:.6g} 1/s   (46) kappa_q/b2: time constant 1/b4 = {:.4g} s = {:.3g} years\n", n.b4_per_s,
             n.time_constant_s, n.time_constant_s / (365.25 * 86400.0));
  fmt::print("  b5 = {:.6g}   (47) kappa_q b3/b2 + eps_n\n", n.b5);
  fmt::print("\nultimate bounds (48): V -> b5/b4 = {:.6g}\n", n.v_ultimate);
  fmt::print("  |e| -> sqrt(2 b5/(b1 b4)) = {:.6g} m   (as printed; from 1/2 e^2 <= V: sqrt(2 b5/b4) = {:.6g} m)\n",
             n.e_ultimate_bound_m, n.e_ultimate_bound_tight_m);
  fmt::print("  the theorem's checkable hypotheses hold: {}{}\n", n.theorem_applies ? "yes" : "no",
             n.theorem_applies ? ""
                               : (!n.condition_29_met       ? " ((29) is not met)"
                                  : !c.nn_enabled           ? " (the NN term is off)"
                                  : !n.projection_on        ? " (no projection bounds w_hat: controller.weight_bound = inf)"
                                                            : " (controller.weight_bound < w_bar)"));
  if (o.no_run) return kOk;

  // The run: every integration step is seen.
  const ehs::TheoremRun run = ehs::run_against_theorem1(s, n, b);
  const double T = run.sim.t_end_s;
  fmt::print("\nthe simulated run ({}, {} mode, {} s{}):\n", s.name, ehs::to_string(s.sim.mode), T,
             run.finished() ? "" : ", DIVERGED");
  fmt::print("  sup |e| = {:.4f} mm over the run, {:.4f} mm over its second half\n", run.sup_abs_error_m * 1e3,
             run.sup_abs_error_tail_m * 1e3);
  // A run that stopped early says nothing about a bound on the whole horizon.
  const bool finished = run.finished();
  const auto verdict = [finished](bool respects) {
    return !finished ? "stopped early, so it cannot be held against" : respects ? "respects" : "does NOT respect";
  };
  fmt::print("  ultimate bound {:.4g} m: the run {} it (sup |e| over the second half <= bound)\n",
             n.e_ultimate_bound_m, verdict(run.respects_ultimate(n)));
  fmt::print("  (48) at t = {} s from V(0) = {:.6g}: |e| <= sqrt(2 V) = {:.4g} m; the run {} it\n", T, run.v0,
             run.e_bound_at_end_m, verdict(run.respects_bound_at_end()));
  if (!finished) {
    fmt::print(stderr, "ehsctl bounds: the run stopped early: {}\n", ehs::io::describe_stop(run.sim));
  }
  fmt::print("  the bound is {:.3g} times the measured error: true, and far too loose to say anything at the mm scale\n",
             n.e_ultimate_bound_m / std::max(run.sup_abs_error_tail_m, 1e-300));
  fmt::print("\nthe assumed bounds along the run (every integration step):\n");
  fmt::print("  sup |f_r| = {:.6g} Pa (at t = {:.4g} s) against rho_r = {} Pa: (15) {} ({:.1f} % of the time above, "
             "peak {:.3g} x rho_r)\n",
             run.sup_f_r_pa, run.t_sup_f_r_s, c.rho_r, run.sup_f_r_pa <= c.rho_r ? "holds" : "FAILS",
             100.0 * run.f_r_over_rho_fraction, run.sup_f_r_pa / c.rho_r);
  fmt::print("  sup |f_z| = {:.6g} m.sqrt(Pa) (at t = {:.4g} s) against rho_z = {}: (22) {} ({:.1f} % of the time "
             "above, peak {:.3g} x rho_z)\n",
             run.sup_f_z, run.t_sup_f_z_s, c.rho_z, run.sup_f_z <= c.rho_z ? "holds" : "FAILS",
             100.0 * run.f_z_over_rho_fraction, run.sup_f_z / c.rho_z);
  fmt::print("  (f_z of (21) as printed, which drops the robust part of p_Ld: sup = {:.6g})\n", run.sup_f_z_as_printed);
  return finished ? kOk : kDiverged;
}

}  // namespace

Command add_bounds_command(CLI::App& app) {
  auto opts = std::make_shared<BoundsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bounds",
      "Theorem 1 in numbers: condition (29) on k_z, b1 ... b5, eps_n, kappa_q and the ultimate\n"
      "bound on |e| (48), for the scenario's gains and the assumed NN bounds; then a run of the\n"
      "scenario, its |e| beside the bound, and the measured sup |f_r|, sup |f_z| beside rho_r,\n"
      "rho_z (eqs. 15, 22). The paper gives no w_bar, eps_bar, k_n or kappa_z: the defaults\n"
      "are ehsctl's and satisfy (29) with the paper's gains.");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option("--w-bar", opts->bounds.w_bar, "w_bar >= |w|, bound on the ideal NN weight (23)")
      ->capture_default_str();
  cmd->add_option("--eps-bar", opts->bounds.eps_bar, "eps_bar >= |eps|, NN reconstruction error bound (23)")
      ->capture_default_str();
  cmd->add_option("--k-n", opts->bounds.k_n, "k_n of Young's inequality (38), (40)")->capture_default_str();
  cmd->add_option("--kappa-z", opts->kappa_z, "kappa_z of (29), or \"max\": the largest the configured k_z allows")
      ->capture_default_str();
  cmd->add_flag("--printed-w-tilde", opts->printed_w_tilde,
                "Use w_tilde_bar = w_bar in b3 as (34) is printed (default: w_bar + w_hat_bar)");
  cmd->add_flag("--no-run", opts->no_run, "Print the theorem's numbers only");
  return [opts] { return bounds(*opts); };
}

}  // namespace ehsctl
