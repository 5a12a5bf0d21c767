#pragma once
/// \file summary.json (docs/design.md, "Output contract"): one entry per case with its metrics,
/// plus the resolved scenario, so that a result file says how it was made.

#include <string>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/sim/run.hpp"

namespace ehs::io {

struct CaseSummary {
  std::string name;        ///< e.g. "proposed", "without_nn"
  std::string controller;  ///< e.g. "robust_nn_backstepping"
  Scenario scenario;
  RunOutcome outcome;
  std::string timeseries;  ///< Path of its timeseries.csv relative to summary.json.
  double wall_time_s = 0.0;
};

/// "ok", "diverged" or "fault".
[[nodiscard]] std::string_view to_string(SimStatus status) noexcept;

/// Why a run stopped before its horizon, in one line: "diverged at t = 1.2 s (y = …)" or
/// "fault at t = 0.5 s: u is not finite". Empty for an "ok" run.
[[nodiscard]] std::string describe_stop(const SimResult& sim);

/// "" unless the run reached its horizon with floor steps that cost y more than the tolerance
/// allows (SimResult::floor_limited); then the warning that its result is resolved only to
/// simulation.dt_s, with the numbers.
[[nodiscard]] std::string describe_floor(const SimResult& sim, const SimConfig& cfg);

/// A time for a table in s with 4 decimals ("0.1234"), or "-" for NaN (a move that never
/// rose or settled).
[[nodiscard]] std::string seconds_or_dash(double t_s);

/// The JSON text of summary.json for these cases. `extra_json`, when not empty, is a JSON
/// object whose members are added at the top level (e.g. a comparison with the paper).
/// A case's "metrics" object of summary.json, alone, as JSON text (the Python module's
/// metrics dict is this, parsed, so the two cannot drift apart).
[[nodiscard]] std::string metrics_json(const Metrics& metrics);

[[nodiscard]] std::string summary_json(const std::vector<CaseSummary>& cases,
                                       const std::string& extra_json = "");

}  // namespace ehs::io
