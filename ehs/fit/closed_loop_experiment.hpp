#pragma once
/// \file A closed-loop experiment (`ehsctl excite --closed-loop`), for a rig that may not run
/// open loop: the scenario's controller tracks a multisine reference about where the piston
/// starts, sampled at the experiment's rate, and the log is what the loop did: the held
/// command u_sat, y, ẏ, p_L (and p_A, p_B, x_v where the plant has them) at every period.
///
/// The reference: the harmonics k/duration in [f_min, f_max], all of them when there are at
/// most kMaxClosedLoopHarmonics, else that many log-spaced (the reference is a MultiSine,
/// which holds up to 16); equal amplitudes, Schroeder's phases φ_j = −π j(j−1)/K so that the
/// crest factor is low, scaled to a peak excursion of `amplitude_m`, offset so that y_d(0) is
/// the initial y where the excursion then stays inside the stroke [0, L], and moved the least
/// into it where not. The laws take y_d's derivatives to the third, which the multisine has
/// in closed form; a PRBS, steps or a staircase have none, so they are refused.
///
/// Checks, as the open-loop dry run's (dry_run.hpp): a run that stops (diverges) throws
/// DryRunDiverged; a travel beyond the stroke cannot happen (y_d stays in it, and a piston
/// that leaves it by more than the end stops allow is the run's divergence); |p_L| above 90 %
/// of p_s and a spool saturated in more than kSaturatedWarningFraction of the periods are
/// warnings (the valve passes little flow, or the loop stops following the reference: the
/// log then excites less than asked).

#include <cstddef>
#include <string>
#include <vector>

#include "ehs/core/reference/multisine.hpp"
#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/fit/dry_run.hpp"
#include "ehs/fit/excitation.hpp"
#include "ehs/fit/plant_response.hpp"

namespace ehs::fit {

/// The most harmonics a closed-loop experiment's reference holds (MultiSine's limit).
inline constexpr std::size_t kMaxClosedLoopHarmonics = 16;
/// Above this fraction of saturated periods the experiment warns.
inline constexpr double kSaturatedWarningFraction = 0.05;

/// The reference of a closed-loop experiment `spec` (validated by validate_closed_loop) for a
/// piston starting at `y0_m` in a stroke of `stroke_m`.
[[nodiscard]] MultiSineParams closed_loop_reference(const ExcitationSpec& spec, double y0_m, double stroke_m);

struct ClosedLoopExperiment {
  std::vector<double> t_s;
  std::vector<ReferenceSample> reference;  ///< y_d and its derivatives at each row
  std::vector<double> u_sat_m;             ///< the held command, within the spool limits
  PlantResponse response;
  double y_min_m = 0.0;
  double y_max_m = 0.0;
  double p_L_abs_max_pa = 0.0;
  double saturated_fraction = 0.0;  ///< of the rows where the controller's u left the spool limits
  double max_abs_error_m = 0.0;     ///< max |y_d − y|
  std::vector<std::string> warnings;
};

/// Runs `spec` through `s`'s plant and controller in sampled mode at the experiment's rate
/// (T_s = 1/rate, the rows the controller's periods). Throws std::invalid_argument when the
/// scenario cannot run so (its message names the setting), DryRunDiverged when the loop
/// stopped before the end.
[[nodiscard]] ClosedLoopExperiment closed_loop_experiment(const Scenario& s, const ExcitationSpec& spec);

/// The reference rows as a CSV for the rig's controller (and `ehsctl replay`):
/// t,y_d,dy_d,ddy_d,dddy_d in s, m, m/s, m/s², m/s³.
[[nodiscard]] std::string reference_csv(const ClosedLoopExperiment& e);

}  // namespace ehs::fit
