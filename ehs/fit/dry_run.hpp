#pragma once
/// \file The dry run of an experiment (`ehsctl excite --log`): the scenario's plant driven
/// open loop by the spool command, from its initial state, the command held from row to row
/// as a sampled-data controller holds it; and the checks that the experiment fits the rig:
///  - the travel it needs (max y − min y) within the stroke, or it cannot be played;
///  - from the initial state, y within [0, stroke] where the plant's force depends on y (a
///    spring k: a warning naming where to start);
///  - |p_L| below 90 % of p_s, where the valve's flow has fallen to a third (a warning);
///  - every logged value finite, or the run diverged (DryRunDiverged).
/// The integration is bounded: RK4 sub-steps that resolve the plant's fastest mode, at most
/// kMaxDryRunSubsteps of them over the whole signal.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/fit/excitation.hpp"
#include "ehs/fit/plant_response.hpp"

namespace ehs::fit {

/// The most RK4 sub-steps a dry run takes (a few minutes of work: an hour's experiment at the
/// loops' dt is 3.6e8).
inline constexpr std::uint64_t kMaxDryRunSubsteps = 1'000'000'000;

/// The dry run's plant left the finite numbers: what() names the row, the time and the signal.
class DryRunDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DryRun {
  std::vector<double> u_sat_m;  ///< the command within the spool limits
  PlantResponse response;
  double substep_s = 0.0;       ///< the RK4 sub-step bound used
  double y_min_m = 0.0;
  double y_max_m = 0.0;
  double p_L_abs_max_pa = 0.0;
  std::vector<std::string> warnings;

  /// The initial position that centres the run's travel in the stroke, for a run from `y0_m`.
  [[nodiscard]] double centred_start_m(double stroke_m, double y0_m) const noexcept;
};

/// The warning for an experiment whose |p_L| reached `p_L_abs_max_pa` above 90 % of the supply
/// pressure (where the valve passes little flow), `who` naming the run ("the dry run's"); ""
/// below it.
[[nodiscard]] std::string near_supply_warning(std::string_view who, double p_L_abs_max_pa, double supply_pa,
                                              std::string_view remedy);

/// A sensor's white noise on a simulated log: σ_y on y, σ_p on each logged pressure (p_L, and
/// p_A and p_B where the plant has them), each channel its own draw from `seed` on.
void add_log_noise(PlantResponse& r, double sigma_y_m, double sigma_p_pa, std::uint64_t seed);

/// Runs `e` through `s`'s plant. Throws std::invalid_argument when the experiment needs more
/// travel than the stroke or more sub-steps than kMaxDryRunSubsteps (what() says which and
/// what to change), DryRunDiverged when a value of the log is not finite.
[[nodiscard]] DryRun dry_run(const Scenario& s, const Excitation& e);

}  // namespace ehs::fit
