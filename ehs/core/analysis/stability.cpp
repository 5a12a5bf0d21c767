#include "ehs/core/analysis/stability.hpp"

#include <algorithm>
#include <cmath>

namespace ehs {

void TheoremBounds::validate(check::Problems& problems) const {
  problems.positive("theorem.w_bar", w_bar);
  problems.positive("theorem.eps_bar", eps_bar);
  problems.positive("theorem.k_n", k_n);
  problems.positive("theorem.kappa_z", kappa_z);
  if (w_tilde_rule != WeightErrorBound::triangle && w_tilde_rule != WeightErrorBound::as_printed) {
    problems.add("theorem.w_tilde_rule", static_cast<double>(static_cast<int>(w_tilde_rule)),
                 "must be triangle or as_printed");
  }
}

void TheoremBounds::validate() const { check::throw_if_invalid(*this); }

TheoremNumbers theorem1_numbers(const RobustNnConfig& config, const ActuatorParams& plant,
                                const TheoremBounds& bounds) {
  check::Problems problems;
  config.validate(problems);
  plant.validate(problems);
  bounds.validate(problems);
  problems.throw_if_any();

  const double w_bar = bounds.w_bar;
  const double eps_bar = bounds.eps_bar;
  const double k_n = bounds.k_n;
  TheoremNumbers n;

  // (29): k_z = κ_z + k_n ε̄² + (1/16) k_n k_w² w̄⁴, read as k_z ≥ … (see the header).
  // The two Young's-inequality terms come from (38) and (40).
  const double w_bar2 = w_bar * w_bar;
  const double young_terms =
      k_n * eps_bar * eps_bar + k_n * config.k_w * config.k_w * w_bar2 * w_bar2 / 16.0;
  n.k_z_required = bounds.kappa_z + young_terms;
  n.k_z_margin = config.k_z - n.k_z_required;
  // ≥ up to rounding: k_z = k_z_required, or κ_z = kappa_z_max, as computed here, counts as met.
  n.condition_29_met = config.k_z >= n.k_z_required * (1.0 - kCondition29RelTol);
  n.kappa_z_max = config.k_z - young_terms;  // z² coefficient of (41)

  // Bound on |w̃| behind (34). With the projection off the proof has no bound on |ŵ|; the
  // numbers assume the projection it asks for (|ŵ| ≤ w̄) and theorem_applies is false.
  n.projection_on = std::isfinite(config.weight_bound);
  n.w_hat_bar = n.projection_on ? config.weight_bound : w_bar;
  n.w_tilde_bar = bounds.w_tilde_rule == WeightErrorBound::triangle ? w_bar + n.w_hat_bar  // |w|+|ŵ|
                                                                    : w_bar;  // (34) as printed
  const bool projection_contains_w = n.projection_on && config.weight_bound >= w_bar;
  n.theorem_applies = n.condition_29_met && config.nn_enabled && projection_contains_w;

  // Coefficients of V (30).
  n.mass_over_area_kg_m2 = plant.mass_kg / plant.piston_area_m2;
  n.theta_z1 = ehs::theta_z1(plant);  // (4)

  n.b1 = 0.5 * std::min({1.0, n.mass_over_area_kg_m2, n.theta_z1});    // (32)
  n.b2 = 0.5 * std::max({1.0, n.mass_over_area_kg_m2, n.theta_z1});    // (33)
  n.b3 = n.w_tilde_bar * n.w_tilde_bar / (2.0 * config.gamma_w);       // (34)
  // (42): ε_r from (36), ε_z from (37), 1/(4k_n) each from (38) and (40).
  n.eps_n = config.eps_r + config.eps_z + 1.0 / (2.0 * k_n);
  n.kappa_q = std::min({config.k_e, config.k_r, bounds.kappa_z});     // (44)
  // (45) from (44) and (31): ‖q‖² ≥ (V − b3)/b2, so V̇ ≤ −(κ_q/b2) V + κ_q b3/b2 + ε_n.
  n.b4_per_s = n.kappa_q / n.b2;                                       // (46)
  n.b5 = n.kappa_q * n.b3 / n.b2 + n.eps_n;                            // (47)
  n.time_constant_s = 1.0 / n.b4_per_s;

  // Ultimate bounds, t → ∞ in (48). b5/b4 is evaluated as b3 + ε_n b2/κ_q (the same number;
  // no b4 of 1e-9 in a denominator).
  n.v_ultimate = n.b3 + n.eps_n * n.b2 / n.kappa_q;
  n.e_ultimate_bound_m = std::sqrt(2.0 * n.v_ultimate / n.b1);  // √(2b5/(b1 b4)), as printed
  n.e_ultimate_bound_tight_m = std::sqrt(2.0 * n.v_ultimate);   // ½e² ≤ V (30)
  return n;
}

double lyapunov_value(const RobustNnConfig& config, const ActuatorParams& plant, double e_m,
                      double r_m_s, double z_pa, double w_tilde) noexcept {
  // (30): V = ½e² + (m/2A_p) r² + (θ_z1/2) z² + w̃²/(2γ_w)
  return 0.5 * e_m * e_m + 0.5 * (plant.mass_kg / plant.piston_area_m2) * r_m_s * r_m_s +
         0.5 * ehs::theta_z1(plant) * z_pa * z_pa + w_tilde * w_tilde / (2.0 * config.gamma_w);
}

double lyapunov_bound_at(const TheoremNumbers& numbers, double v0, double t_s) {
  check::Problems problems;
  problems.non_negative("v0", v0);
  problems.non_negative("t_s", t_s);
  problems.throw_if_any();
  // (48): V0 e^(−b4 t) + V∞ (1 − e^(−b4 t)) = V0 + (V∞ − V0)(1 − e^(−b4 t))
  const double grown = -std::expm1(-numbers.b4_per_s * t_s);  // 1 − e^(−b4 t)
  return v0 + (numbers.v_ultimate - v0) * grown;
}

bool respects_bound(double tail_sup_abs_error_m, double bound_m) {
  check::Problems problems;
  problems.non_negative("tail_sup_abs_error_m", tail_sup_abs_error_m);
  if (std::isnan(bound_m) || !(bound_m > 0.0)) {
    problems.add("bound_m", bound_m, "must be > 0 (inf allowed)");
  }
  problems.throw_if_any();
  return tail_sup_abs_error_m <= bound_m;
}

}  // namespace ehs
