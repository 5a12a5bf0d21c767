#pragma once
/// \file `ehsctl tune`'s search: NLopt's global stage, then a local polish, over the gains of
/// a GainRange list, scoring each candidate on the nominal plant or on N plants drawn from
/// the scenario's [uncertainty] (the same N plants for every candidate: common random numbers,
/// so two candidates are compared on the same plants).
///
/// Parallel and deterministic: the global stage runs `starts` independent searches (CRS2 and
/// ISRES from their own seeds, DIRECT each on its own slab of the first gain's interval), and
/// the local stage polishes the best points of the best searches, one search per thread.
/// Every search is sequential inside, so its evaluations, and the result, depend on the seed
/// and never on the number of threads.
///
/// Constraints: ISRES takes them as NLopt inequality constraints; CRS2, DIRECT, BOBYQA and
/// Sbplx have none, and minimise the objective plus a penalty 1000·|f₀|·Σ max(0, gᵢ/scaleᵢ),
/// f₀ the objective of the starting gains. A candidate whose run diverges, faults or is
/// refused by validation is infeasible, with a merit above every feasible one.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ehs/core/analysis/metrics.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/validation.hpp"
#include "ehs/tune/gain_space.hpp"
#include "ehs/tune/metric_expression.hpp"

namespace ehs::tune {

enum class GlobalAlgorithm { crs2, isres, direct, none };
enum class LocalAlgorithm { bobyqa, sbplx, none };

[[nodiscard]] std::string_view to_string(GlobalAlgorithm a) noexcept;
[[nodiscard]] std::string_view to_string(LocalAlgorithm a) noexcept;
/// "crs2", "isres", "direct", "none"; throws std::invalid_argument listing them.
[[nodiscard]] GlobalAlgorithm parse_global_algorithm(const std::string& name);
/// "bobyqa", "sbplx", "none"; throws std::invalid_argument listing them.
[[nodiscard]] LocalAlgorithm parse_local_algorithm(const std::string& name);

/// tune's arguments, as each front-end spells them.
inline constexpr Argument kGainsArgument{"gains", "--gains"};
inline constexpr Argument kObjectiveArgument{"objective", "--objective"};
inline constexpr Argument kConstraintArgument{"constraints", "--constraint"};
inline constexpr Argument kLoopAtArgument{"loop_at", "--loop-at"};
inline constexpr Argument kRobustArgument{"robust", "--robust"};
inline constexpr Argument kAlgorithmArgument{"algorithm", "--algorithm"};
inline constexpr Argument kMaxEvalsArgument{"max_evals", "--max-evals"};
inline constexpr Argument kStartsArgument{"starts", "--starts"};
inline constexpr std::size_t kMaxRobustPlants = 100'000;

struct TuneOptions {
  std::vector<GainRange> gains;
  std::string objective = "rms_error_m";
  std::vector<std::string> constraints;
  /// Where the loop metrics (gain_margin_db, ...) linearise each candidate, as `ehsctl
  /// linearize --at` takes it; "": at the reference's start, y = y_d(0), at rest.
  std::string loop_at;
  std::size_t robust = 0;  ///< Plants per candidate drawn from [uncertainty]; 0: the nominal plant.
  GlobalAlgorithm global = GlobalAlgorithm::crs2;
  LocalAlgorithm local = LocalAlgorithm::bobyqa;
  std::size_t max_evals = 400;   ///< Candidates scored, both stages together.
  std::size_t starts = 2;        ///< Independent global searches.
  double global_share = 0.7;     ///< Of max_evals, for the global stage (when there is a local one).
  unsigned threads = 0;          ///< 0: one per core.
  std::uint64_t seed = 1;
  /// Run the searches across MPI ranks when launched across them; false: on this process's
  /// threads only (a tuning that is itself one item of a batch across ranks, as a benchmark's
  /// cell is).
  bool across_ranks = true;
  /// After each candidate: (done, max_evals, best feasible objective so far or NaN); from one
  /// thread at a time.
  std::function<void(std::size_t, std::size_t, double)> progress;
};

/// One scored candidate.
struct Evaluation {
  std::string stage;          ///< "start", "global" or "local"
  std::size_t search = 0;     ///< Which search of its stage.
  std::vector<double> gains;  ///< Gain values, in TuneOptions::gains order.
  bool ran = false;           ///< Every plant's run finished ("ok").
  bool feasible = false;      ///< ran and every constraint holds.
  std::string failure;        ///< Why not ran: "diverged at t = 3.1 s", "invalid: ...".
  double objective = 0.0;     ///< NaN when not ran.
  std::vector<double> constraints;  ///< g of each constraint (≤ 0 holds); NaN when not ran.
  double merit = 0.0;         ///< What the penalty searches minimise.
  Metrics nominal;            ///< Metrics of the first plant (the nominal one when not robust).
  /// The first plant's loop figures, when the objective or a constraint reads them.
  std::optional<LoopFigures> nominal_loop;
};

struct TuneResult {
  std::vector<Evaluation> history;  ///< Every candidate: the start, then each search in order.
  Evaluation before;                ///< The scenario's own gains.
  Evaluation best;                  ///< The best feasible candidate (or the least infeasible).
  /// "improved" (feasible before and a lower objective now), "made_feasible" (the scenario's
  /// own gains broke a constraint and these keep them all, whatever the objective did),
  /// "no_improvement" or "infeasible".
  std::string status;
  double wall_time_s = 0.0;
  std::string loop_at;  ///< Where the loop metrics linearised; "" when no expression reads them.
};

/// The gains of `gains` that `values` leaves on (within 1e-3 of the interval, on its search
/// scale) a bound of their interval: where the search stopped because it could go no further.
struct GainOnBound {
  std::size_t index = 0;
  bool upper = false;  ///< on the upper bound, else the lower
};
[[nodiscard]] std::vector<GainOnBound> gains_on_bounds(const std::vector<GainRange>& gains,
                                                       const std::vector<double>& values);

/// A reusable scorer: one scenario, one list of gains, objective and constraints. Thread-safe.
class CandidateScorer {
 public:
  /// Throws ExpressionError for a malformed objective or constraint, std::invalid_argument for
  /// a robust request on a scenario whose [uncertainty] spreads nothing.
  CandidateScorer(const Scenario& base, const TuneOptions& options);
  /// Scores gain values (TuneOptions::gains order); `merit_scale` weighs the penalty.
  [[nodiscard]] Evaluation score(const std::vector<double>& gains, double merit_scale) const;
  /// The scenario with these gains (validated by score, not here).
  [[nodiscard]] Scenario with_gains(const std::vector<double>& gains) const;
  [[nodiscard]] std::size_t constraint_count() const noexcept { return constraints_.size(); }
  [[nodiscard]] const std::vector<GainRange>& gains() const noexcept { return gains_; }
  /// Where the loop metrics linearise; "" when no expression reads them.
  [[nodiscard]] const std::string& loop_at() const noexcept { return loop_at_; }

 private:
  Scenario base_;
  std::vector<GainRange> gains_;
  std::uint64_t seed_ = 1;        // of the plants' runs (sensor noise), as montecarlo's
  std::vector<Scenario> plants_;  // the candidate's scenarios, gains not yet set
  std::string loop_at_;           // "" when no expression reads the loop
  MetricExpression objective_;
  std::vector<MetricConstraint> constraints_;
};

/// "GLOBAL+LOCAL" or "GLOBAL" (then the local stage is bobyqa) into options.global and
/// options.local; throws an ArgumentError (kAlgorithmArgument) naming the stage it cannot read.
void parse_algorithm(const std::string& text, TuneOptions& options);

/// The request checked against the scenario tuned, once for both front-ends; throws an
/// ArgumentError naming the argument: no gains, a gain named twice, an objective or a
/// constraint that does not parse (or asks for a window `base` lacks, or a step metric of a
/// reference without moves), a loop_at that does not parse or has no equilibrium, robust above
/// kMaxRobustPlants or without a spread parameter to draw plants from, max_evals below
/// 2·(number of gains + 1) or above 1e6, starts outside [1, 64], no stage at all.
void check_options(const Scenario& base, const TuneOptions& options);

/// What a tuning of `base` may name in its expressions.
[[nodiscard]] MetricScope metric_scope(const Scenario& base);

/// The point the loop metrics linearise at: `loop_at`, or y = y_d(0) at rest when it is "".
[[nodiscard]] std::string loop_point(const Scenario& base, const std::string& loop_at);

/// The loop's figures of `s` at `at` (LoopFigures' conventions). Throws std::invalid_argument
/// (ArgumentError for the point) when it cannot be linearised there.
[[nodiscard]] LoopFigures loop_figures(const Scenario& s, const std::string& at);

/// Runs the search. Throws as check_options and CandidateScorer do.
[[nodiscard]] TuneResult tune(const Scenario& base, const TuneOptions& options);

}  // namespace ehs::tune
