#pragma once
/// \file Theorem 1 held against a simulated run, as `ehsctl bounds` and ehsctl.bounds()
/// report it: the run's sup |e| beside the ultimate bound and beside (48) at the run's end,
/// and the lumped uncertainties f_r (15) and f_z (22) measured at every integration step
/// beside the ρ_r, ρ_z the design assumes (analysis/lumped_uncertainty.hpp).

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <string_view>

#include "ehs/core/analysis/stability.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/sim/sim_result.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

/// bounds' arguments, the theorem's assumed bounds, as each front-end spells them.
inline constexpr Argument kWBarArgument{"w_bar", "--w-bar"};
inline constexpr Argument kEpsBarArgument{"eps_bar", "--eps-bar"};
inline constexpr Argument kKnArgument{"k_n", "--k-n"};
inline constexpr Argument kKappaZArgument{"kappa_z", "--kappa-z"};
/// What kappa_z may be, for a front-end that cannot read the value it was given.
inline constexpr std::string_view kKappaZForms = "must be a number > 0 or \"max\"";

/// The theorem's numbers for the scenario's proposed-law gains and plant. With
/// `kappa_z_max`, bounds.kappa_z is first set to the largest κ_z that (29) allows for the
/// configured k_z (and the numbers computed with it). Throws an ArgumentError (naming w_bar,
/// eps_bar, k_n or kappa_z) for a bound that is not finite and > 0, or, with `kappa_z_max`,
/// when k_z leaves no positive κ_z; a ValidationError for the scenario's gains or plant.
[[nodiscard]] TheoremNumbers theorem1_numbers_for(const Scenario& scenario, TheoremBounds& bounds,
                                                  bool kappa_z_max = false);

struct TheoremRun {
  SimResult sim;                      ///< The run's status and end (t_end_s).
  double sup_abs_error_m = 0.0;       ///< sup |e| over the run [m].
  double sup_abs_error_tail_m = 0.0;  ///< sup |e| over its second half [m], after transients.
  /// V(0) of (30) with the worst weight error the assumptions allow, |w̃(0)| ≤ w̄ + |ŵ(0)|.
  double v0 = 0.0;
  double v_at_end = 0.0;              ///< (48) at t_end from v0.
  double e_bound_at_end_m = 0.0;      ///< √(2 v_at_end) [m], from ½e² ≤ V.
  double sup_f_r_pa = 0.0;            ///< sup |f_r| [Pa] (15), at t_sup_f_r_s.
  double t_sup_f_r_s = 0.0;
  double sup_f_z = 0.0;               ///< sup |f_z| [m·√Pa] (22), at t_sup_f_z_s.
  double t_sup_f_z_s = 0.0;
  double sup_f_z_as_printed = 0.0;    ///< sup |f_z| of (21) as printed (without p_Ld's robust part).
  double f_r_over_rho_fraction = 0.0; ///< Share of the steps with |f_r| > ρ_r.
  double f_z_over_rho_fraction = 0.0; ///< Share of the steps with |f_z| > ρ_z.
  std::size_t steps = 0;              ///< Integration steps seen.

  [[nodiscard]] bool finished() const noexcept { return sim.status == SimStatus::ok; }
  /// The run respects the ultimate bound / (48) at its end (sup |e| over the second half ≤
  /// the bound); meaningless for a run that did not finish.
  [[nodiscard]] bool respects_ultimate(const TheoremNumbers& n) const;
  [[nodiscard]] bool respects_bound_at_end() const;
};

/// run_against_theorem1() stopped because its `cancel` flag was set.
class TheoremRunCancelled : public std::runtime_error {
 public:
  TheoremRunCancelled() : std::runtime_error("the run was cancelled") {}
};

/// Runs the scenario with the proposed law (its [controller] gains; the output interval set
/// to the integration step so that every step is seen) and measures what TheoremRun holds.
/// `numbers` and `bounds` as theorem1_numbers_for() returned and left them. When `cancel` is
/// given and becomes true, the run stops within 4096 steps with TheoremRunCancelled.
[[nodiscard]] TheoremRun run_against_theorem1(const Scenario& scenario, const TheoremNumbers& numbers,
                                              const TheoremBounds& bounds,
                                              const std::atomic<bool>* cancel = nullptr);

}  // namespace ehs
