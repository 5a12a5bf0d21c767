#pragma once
/// \file Running cases and writing their results: one case (`ehsctl run`), the paper's two
/// cases side by side (`ehsctl reproduce`), and a batch of cases on several threads. Each
/// case's timeseries.csv and the summary.json become visible together, or not at all.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/io/csv_writer.hpp"
#include "ehs/io/summary.hpp"

namespace ehs::io {

/// One case to run: a validated scenario, the case's name, and where its timeseries.csv goes
/// (none: metrics only).
struct CaseSpec {
  std::string name;
  Scenario scenario;
  std::optional<std::filesystem::path> timeseries;  ///< Absolute or relative to the cwd.
  std::string timeseries_in_summary;                ///< Path as summary.json gives it.
  /// Called with (t, duration) at output samples, at most every ~0.1 s of wall time; none: silent.
  std::function<void(double, double)> progress;
  /// The CSV's columns (select_columns), in order; empty: every column.
  std::vector<std::size_t> columns;
  /// timeseries.csv, or the same samples as timeseries.npy (csv_writer.hpp).
  TimeseriesEncoding encoding = TimeseriesEncoding::csv;
  /// The law in float (single_precision.hpp), in the sampled loop; false: in double.
  bool single_precision = false;
};

/// A finished case whose CSV (if any) is complete under its temporary name.
struct CaseRun {
  CaseSummary summary;
  std::unique_ptr<TimeseriesCsvWriter> csv;  ///< Commit it to make the CSV visible.
};

/// Runs one case. Throws std::invalid_argument for an invalid scenario, std::runtime_error
/// when its CSV cannot be written.
[[nodiscard]] CaseRun run_case(const CaseSpec& spec);

/// Runs the cases on up to `threads` threads (0: one per core), in any order, and returns
/// them in the order given. The first exception of any case is rethrown after all finish.
[[nodiscard]] std::vector<CaseRun> run_cases(const std::vector<CaseSpec>& specs, unsigned threads = 0);

/// Writes `summary_path` with every case, then commits every CSV: all files appear
/// together, after everything has been written.
void commit_cases(std::vector<CaseRun>& runs, const std::filesystem::path& summary_path,
                  const std::string& extra_json = "");

/// The paper's two cases of Section V made from `base`: "proposed" (NN term on) and
/// "without_nn" (off), everything else as `base`.
[[nodiscard]] std::vector<Scenario> paper_cases(const Scenario& base);

/// Max |e| over the paper's window [22, 23] s of a case [m], if the scenario has that window
/// and the run reached it.
[[nodiscard]] std::optional<double> paper_window_error(const CaseSummary& c);

/// Relative improvement of the window error from the NN term, (without − with)/without.
[[nodiscard]] double improvement(double with_nn_m, double without_nn_m) noexcept;

}  // namespace ehs::io
