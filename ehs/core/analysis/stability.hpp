#pragma once
/// \file Theorem 1 in numbers: the gain condition and the ultimate bounds of the paper's
/// Section IV, eqs. (29)-(48), for given gains, plant and assumed NN bounds.
///
///   k_z ≥ κ_z + k_n ε̄² + k_n k_w² w̄⁴/16                        (29)  ("=" in the paper)
///   V = ½e² + (m/2A_p) r² + (θ_z1/2) z² + w̃²/(2γ_w)             (30)
///   b1‖q‖² ≤ V ≤ b2‖q‖² + b3,  q = [e, r, z]ᵀ                    (31)
///   b1 = ½ min{1, m/A_p, θ_z1}                                   (32)
///   b2 = ½ max{1, m/A_p, θ_z1}                                   (33)
///   b3 = w̃̄²/(2γ_w),  w̃̄ ≥ |w̃(t)|                               (34)
///   ε_n = ε_r + ε_z + 1/(2k_n)                                   (42)
///   κ_q = min{k_e, k_r, κ_z}                                     (44)
///   b4 = κ_q/b2,  b5 = κ_q b3/b2 + ε_n                           (46), (47)
///   V(t) ≤ V(0) e^(−b4 t) + (b5/b4)(1 − e^(−b4 t))               (48)
///   V → b5/b4,  |e| → √(2 b5/(b1 b4)) (as printed after (48))
///
/// Checked against the proof line by line; where it is loose or ambiguous, what is computed:
///  - (29) is printed with "=". Any k_z ≥ the right-hand side makes the z² coefficient of (41)
///    at least κ_z, which is all (43) needs, so "met" means k_z ≥ k_z_required (up to a
///    relative rounding allowance kCondition29RelTol).
///  - (34) writes w̄ ≥ |w̃|, but w̄ is Property 1's bound on the ideal weight |w| (used so in
///    (39)). A projection |ŵ| ≤ ŵ̄ bounds the error only by |w̃| ≤ |w| + |ŵ| ≤ w̄ + ŵ̄; that is
///    the default (WeightErrorBound::triangle). The printed reading, w̃̄ = w̄, is an option.
///  - (34) needs |w̃| bounded, and nothing in (27) alone bounds it: the σ-modification term is
///    discarded in (39)-(40). The paper calls for a projection; the paper preset has it off
///    (RobustNnConfig::weight_bound = inf). Then the numbers assume the projection the proof
///    asks for, ŵ̄ = w̄, and theorem_applies is false. The projection must also contain the
///    ideal weight (weight_bound ≥ w̄), or the projection's extra term in V̇ is not ≤ 0.
///  - (43) replaces the z² coefficient of (41) by κ_z. When k_z exceeds (29), the coefficient
///    is kappa_z_max = k_z − k_n ε̄² − k_n k_w² w̄⁴/16 > κ_z. The numbers follow the paper and
///    use the κ_z given; pass kappa_z_max as κ_z to get the tightest bound the proof allows
///    (and the only way k_z enters the bounds).
///  - The |e| bound: (31) gives b1 e² ≤ V, so |e| ≤ √(b5/(b1 b4)); the printed √(2b5/(b1 b4))
///    is √2 looser (still true). (30) itself gives ½e² ≤ V, so |e| ≤ √(2 b5/b4), tighter
///    because b1 ≤ ½. Both are reported: e_ultimate_bound_m (printed) and
///    e_ultimate_bound_tight_m.
///  - (35) has −εz where (38) bounds +εz; the bound is the same since |ε| ≤ ε̄.
///  - Units: (13) adds e [m] to pressures and (28) adds r [m/s] to a flow term, with implicit
///    unit coefficients, so V, b1…b5, κ_q and the min/max in (32)-(33) mix units. The numbers
///    hold in SI only (another unit system gives other bounds).
///  - Not checkable here, and assumed: |f_r| ≤ ρ_r (15), |f_z| ≤ ρ_z (22) along the run, and
///    δ̄ = wσ + ε with |w| ≤ w̄, |ε| ≤ ε̄ (23). docs/design.md notes that (15) fails with the
///    paper's ρ_r. ξ does not enter: (36) only uses |r|_ξ ≤ |r|.
///
/// The ultimate bound is approached at rate b4 = κ_q/b2. With the paper's plant b2 ≈ 7.5e3
/// and κ_q ≤ k_z = 1.5e-4, so 1/b4 ≥ 5e7 s (1.6 years): a 40 s run never reaches its "tail".
/// For a finite run use lyapunov_bound_at (48).

#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

/// Relative rounding allowance in the test k_z ≥ k_z_required of (29).
inline constexpr double kCondition29RelTol = 1e-12;

/// Which bound on the weight error |w̃| = |w − ŵ| enters b3 (eq. 34).
enum class WeightErrorBound {
  triangle,    ///< w̃̄ = w̄ + ŵ̄ (|w| ≤ w̄, |ŵ| ≤ ŵ̄ by projection). Default; sound.
  as_printed,  ///< w̃̄ = w̄, eq. (34) as printed.
};

/// The constants Theorem 1 assumes or leaves to the designer. The paper gives none of them;
/// the defaults are ours (see each field) and satisfy (29) with the paper's k_z = 1.5e-4 and
/// k_w = 0.1: 5e-5 + 1e-5·1² + 1e-5·0.1²·10⁴/16 = 1.225e-4 ≤ 1.5e-4.
struct TheoremBounds {
  /// w̄ ≥ |w|, bound on the ideal NN weight of (23) [√Pa·m], > 0. Default 10: the order of
  /// the paper run's ŵ (peak |ŵ| ≈ 8.3) and of δ̄ = θ_z0(u − sat u) (peak ≈ 28).
  double w_bar = 10.0;
  /// ε̄ ≥ |ε(t)|, bound on the NN reconstruction error of (23) [√Pa·m], > 0. Default 1: a guess.
  double eps_bar = 1.0;
  /// k_n, the damping gain of Young's inequality in (38), (40), > 0. Default 1e-5: large
  /// enough k_n violates (29) when w̄ = 10 (k_n < 0.24/w̄⁴ is needed), small k_n inflates ε_n.
  double k_n = 1e-5;
  /// κ_z of (29), the z² coefficient left in (43), > 0. Default 5e-5 (a third of k_z).
  double kappa_z = 5e-5;
  WeightErrorBound w_tilde_rule = WeightErrorBound::triangle;  ///< Bound used in b3.

  /// Records every problem (field, value, allowed range) in `problems`.
  void validate(check::Problems& problems) const;
  /// Throws ValidationError (a std::invalid_argument) listing every problem.
  void validate() const;
};

/// Every quantity of Theorem 1's proof, in SI (see the \file note on units).
struct TheoremNumbers {
  // ---- condition (29)
  double k_z_required = 0.0;   ///< κ_z + k_n ε̄² + k_n k_w² w̄⁴/16, eq. (29).
  double k_z_margin = 0.0;     ///< k_z − k_z_required (≥ 0 when met).
  /// k_z ≥ k_z_required·(1 − kCondition29RelTol): the paper's "=" read as "≥", up to rounding
  /// (so k_z = k_z_required, or κ_z = kappa_z_max, fed back in counts as met).
  bool condition_29_met = false;
  /// (29) solved for κ_z: k_z − k_n ε̄² − k_n k_w² w̄⁴/16, the z² coefficient of (41).
  double kappa_z_max = 0.0;

  // ---- weight bounds behind b3
  bool projection_on = false;  ///< RobustNnConfig::weight_bound is finite.
  double w_hat_bar = 0.0;      ///< ŵ̄ ≥ |ŵ|: weight_bound, or w̄ assumed when the projection is off.
  double w_tilde_bar = 0.0;    ///< w̃̄ ≥ |w̃| used in b3 (w_tilde_rule).
  /// The hypotheses that can be checked here hold: (29) met, the NN on, and a projection
  /// that contains the ideal weight (weight_bound ≥ w̄). (15), (22), (23) are assumed.
  bool theorem_applies = false;

  // ---- plant groups in V (30)
  double mass_over_area_kg_m2 = 0.0;  ///< m/A_p [kg/m²].
  double theta_z1 = 0.0;              ///< θ_z1 = V_t √ρ/(4β_e C_d ω), eq. (4).

  // ---- the proof's constants
  double b1 = 0.0;         ///< ½ min{1, m/A_p, θ_z1}, eq. (32).
  double b2 = 0.0;         ///< ½ max{1, m/A_p, θ_z1}, eq. (33).
  double b3 = 0.0;         ///< w̃̄²/(2γ_w), eq. (34).
  double eps_n = 0.0;      ///< ε_r + ε_z + 1/(2k_n), eq. (42).
  double kappa_q = 0.0;    ///< min{k_e, k_r, κ_z}, eq. (44).
  double b4_per_s = 0.0;   ///< κ_q/b2 [1/s], eq. (46): V̇ ≤ −b4 V + b5 (45).
  double b5 = 0.0;         ///< κ_q b3/b2 + ε_n, eq. (47).
  double time_constant_s = 0.0;  ///< 1/b4 [s]: how fast (48) approaches its ultimate bound.

  // ---- ultimate bounds
  double v_ultimate = 0.0;            ///< b5/b4 = b3 + ε_n b2/κ_q, after (48).
  double e_ultimate_bound_m = 0.0;    ///< √(2 b5/(b1 b4)) [m], as printed after (48).
  double e_ultimate_bound_tight_m = 0.0;  ///< √(2 b5/b4) [m], from ½e² ≤ V (30).
};

/// The numbers of Theorem 1 for `config`, `plant` and `bounds`. Validates all three first and
/// throws ValidationError (a std::invalid_argument) listing every problem. Of the plant only
/// m, A_p and θ_z1's V_t, ρ, β_e, C_d, ω enter; of the controller k_e, k_r, k_z, γ_w, k_w,
/// ε_r, ε_z, weight_bound and nn_enabled (ρ_r, ρ_z, ξ cancel in (36)-(37)).
[[nodiscard]] TheoremNumbers theorem1_numbers(const RobustNnConfig& config,
                                              const ActuatorParams& plant,
                                              const TheoremBounds& bounds);

/// V of eq. (30) for e [m], r [m/s], z [Pa] and w̃ = w − ŵ. Expects validated inputs.
[[nodiscard]] double lyapunov_value(const RobustNnConfig& config, const ActuatorParams& plant,
                                    double e_m, double r_m_s, double z_pa,
                                    double w_tilde) noexcept;

/// Right-hand side of (48): V(0) e^(−b4 t) + (b5/b4)(1 − e^(−b4 t)), computed with expm1 so
/// that b4 t ~ 1e-8 keeps its digits. Throws std::invalid_argument unless v0 and t_s are
/// finite and ≥ 0.
[[nodiscard]] double lyapunov_bound_at(const TheoremNumbers& numbers, double v0, double t_s);

/// Whether a run respects a bound on |e|: true when `tail_sup_abs_error_m`, the measured
/// sup |e| over the run's tail (after transients) [m], is ≤ `bound_m` [m] (e.g.
/// e_ultimate_bound_m, or √(2·lyapunov_bound_at(…)) for a finite run). It says nothing about
/// whether the theorem applies: check TheoremNumbers::theorem_applies too. Throws
/// std::invalid_argument unless the sup is finite and ≥ 0 and the bound is > 0 (inf allowed).
[[nodiscard]] bool respects_bound(double tail_sup_abs_error_m, double bound_m);

}  // namespace ehs
