// ehsctl.bounds(): Theorem 1 in numbers for the scenario's gains and the assumed NN bounds,
// and beside them what a run of the scenario measures.
#include <atomic>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

#include "bindings.hpp"
#include "ehs/core/analysis/stability.hpp"
#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/sim/theorem_run.hpp"
#include "ehs/io/summary.hpp"

namespace ehs::bindings {

py::dict bounds(py::handle scenario_obj, py::handle overrides, double w_bar, double eps_bar, double k_n,
                py::handle kappa_z, bool printed_w_tilde, bool run) {
  const Scenario s = to_scenario(scenario_obj, overrides).scenario();
  TheoremBounds b;
  b.w_bar = w_bar;
  b.eps_bar = eps_bar;
  b.k_n = k_n;
  b.w_tilde_rule = printed_w_tilde ? WeightErrorBound::as_printed : WeightErrorBound::triangle;
  bool kappa_max = false;
  const auto refused_kappa_z = [&kappa_z]() -> std::string {
    return ArgumentError(kKappaZArgument, py::repr(kappa_z).cast<std::string>(), std::string(kKappaZForms)).what();
  };
  if (py::isinstance<py::str>(kappa_z)) {
    if (kappa_z.cast<std::string>() != "max") raise(PyExc_ValueError, refused_kappa_z());
    kappa_max = true;
  } else {
    try {
      b.kappa_z = kappa_z.cast<double>();
    } catch (const py::cast_error&) {
      raise(PyExc_TypeError, refused_kappa_z());
    }
  }
  TheoremNumbers n;
  std::optional<TheoremRun> measured;
  try {
    n = theorem1_numbers_for(s, b, kappa_max);
    if (run) {  // Ctrl-C stops it (KeyboardInterrupt)
      run_interruptibly([&](const std::atomic<bool>& cancel) { measured = run_against_theorem1(s, n, b, &cancel); });
    }
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());  // an ArgumentError's what() is Python's spelling: "w_bar=-1: ..."
  }
  py::dict out;
  py::dict assumed;
  assumed["w_bar"] = b.w_bar;
  assumed["eps_bar"] = b.eps_bar;
  assumed["k_n"] = b.k_n;
  assumed["kappa_z"] = b.kappa_z;
  assumed["w_tilde_rule"] = printed_w_tilde ? "as_printed" : "triangle";
  out["assumed"] = assumed;
  out["k_z"] = s.config<RobustNnConfig>().k_z;
  out["k_z_required"] = n.k_z_required;
  out["k_z_margin"] = n.k_z_margin;
  out["condition_29_met"] = n.condition_29_met;
  out["kappa_z_max"] = n.kappa_z_max;
  out["projection_on"] = n.projection_on;
  out["w_hat_bar"] = n.w_hat_bar;
  out["w_tilde_bar"] = n.w_tilde_bar;
  out["theorem_applies"] = n.theorem_applies;
  out["mass_over_area_kg_m2"] = n.mass_over_area_kg_m2;
  out["theta_z1"] = n.theta_z1;
  out["b1"] = n.b1;
  out["b2"] = n.b2;
  out["b3"] = n.b3;
  out["eps_n"] = n.eps_n;
  out["kappa_q"] = n.kappa_q;
  out["b4_per_s"] = n.b4_per_s;
  out["b5"] = n.b5;
  out["time_constant_s"] = n.time_constant_s;
  out["v_ultimate"] = n.v_ultimate;
  out["e_ultimate_bound_m"] = n.e_ultimate_bound_m;
  out["e_ultimate_bound_tight_m"] = n.e_ultimate_bound_tight_m;
  if (measured) {
    const TheoremRun& r = *measured;
    const auto& c = s.config<RobustNnConfig>();
    py::dict d;
    d["status"] = std::string(io::to_string(r.sim.status));
    d["t_end_s"] = r.sim.t_end_s;
    d["steps"] = r.steps;
    d["sup_abs_error_m"] = r.sup_abs_error_m;
    d["sup_abs_error_tail_m"] = r.sup_abs_error_tail_m;
    d["v0"] = r.v0;
    d["v_at_end"] = r.v_at_end;
    d["e_bound_at_end_m"] = r.e_bound_at_end_m;
    d["respects_ultimate_bound"] = r.finished() ? py::cast(r.respects_ultimate(n)) : py::none();
    d["respects_bound_at_end"] = r.finished() ? py::cast(r.respects_bound_at_end()) : py::none();
    d["sup_f_r_pa"] = r.sup_f_r_pa;
    d["t_sup_f_r_s"] = r.t_sup_f_r_s;
    d["rho_r"] = c.rho_r;
    d["f_r_over_rho_fraction"] = r.f_r_over_rho_fraction;
    d["sup_f_z"] = r.sup_f_z;
    d["t_sup_f_z_s"] = r.t_sup_f_z_s;
    d["rho_z"] = c.rho_z;
    d["f_z_over_rho_fraction"] = r.f_z_over_rho_fraction;
    d["sup_f_z_as_printed"] = r.sup_f_z_as_printed;
    out["run"] = d;
  } else {
    out["run"] = py::none();
  }
  return out;
}

}  // namespace ehs::bindings
