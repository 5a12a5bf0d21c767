#pragma once
/// \file What `ehsctl tune` leaves in its output directory, written as one set:
///   tuned.toml              the scenario with the tuned gains (`ehsctl run` takes it)
///   summary.json            gains, objective and constraints before and after, the search
///   history.csv             every candidate: gains, feasibility, objective, constraints, metrics
///   convergence.png/.svg    every feasible candidate's objective and the best so far
///   overlay.png/.svg        y, e and sat(u) over time, with the scenario's gains and the tuned ones
///   timeseries_before.csv, timeseries_after.csv   the runs the overlay draws

#include <filesystem>
#include <string>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/tune/tuner.hpp"

namespace ehs::tune {

/// The tuned gains on another scenario (--validate): the same objective and constraints,
/// with the starting gains and with the tuned ones.
struct Validation {
  std::string scenario;  ///< As the user named it.
  Evaluation before;
  Evaluation after;
  std::size_t plants = 1;
};

struct TuneReport {
  std::string scenario_source;  ///< The scenario file, or "(built-in paper scenario)".
  Scenario base;
  TuneOptions options;
  TuneResult result;
  std::vector<Validation> validations;
  unsigned threads = 1;
  bool figures = true;
};

/// Writes the files into `dir` (created if needed) as one set. Throws std::runtime_error when
/// a file or a figure cannot be written; then `dir` keeps what it had.
void write_tune_report(const TuneReport& report, const std::filesystem::path& dir);

/// The text of summary.json alone.
[[nodiscard]] std::string tune_summary_json(const TuneReport& report);

/// The tuned scenario as TOML, with a header saying how it was tuned.
[[nodiscard]] std::string tuned_toml(const TuneReport& report);

}  // namespace ehs::tune
