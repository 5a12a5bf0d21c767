#pragma once
/// \file Monte Carlo uncertainty studies: N runs of one scenario, each with a true plant
/// drawn from the scenario's [uncertainty] section (uncertainty.hpp) and the controller at
/// its nominal gains, on K threads.
///
/// Deterministic: run i draws from its own stream (seed, i), and rows are written in index
/// order whatever K, so the same seed gives a byte-identical runs.csv on 1 or 2 threads. A run
/// that diverges is recorded with its status, and the batch goes on. Rows are streamed to
/// runs.csv as soon as every earlier row is written, and summary.json's statistics are
/// computed from runs.csv afterwards, exactly, in memory that does not grow with the runs
/// (streaming_stats.hpp).
///
/// Across MPI ranks (`mpirun -np N ehsctl montecarlo`, mpi_batch.hpp) rank 0 hands out the
/// runs, receives every row and writes the same files as one process.
///
/// Resumable: rows go to out_dir/.ehsctl-partial/runs.csv with a checkpoint (checkpoint.hpp),
/// so a batch killed by a signal, a node failure or a full disk continues with `resume`,
/// from its last checkpoint, into the same runs.csv an uninterrupted batch writes.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/validation.hpp"
#include "ehs/io/table.hpp"

namespace ehs::io {

/// montecarlo's number of runs, as each front-end spells it.
inline constexpr Argument kRunsArgument{"runs", "--runs"};
inline constexpr std::size_t kMaxMonteCarloRuns = 10'000'000;

struct MonteCarloOptions {
  std::size_t runs = 100;          ///< in [1, kMaxMonteCarloRuns]
  unsigned threads = 0;            ///< 0: one per core.
  std::uint64_t seed = 1;
  std::filesystem::path out_dir;   ///< runs.csv, summary.json, hist_*.png/svg go here.
  bool figures = true;
  /// Continue the unfinished batch whose checkpoint is in out_dir (same scenario, seed and
  /// runs, or std::invalid_argument saying what differs) instead of starting afresh.
  bool resume = false;
  /// Called after each finished run with (done, total), from one thread at a time.
  std::function<void(std::size_t, std::size_t)> progress;
  /// When set and true, the runs in flight stop within 256 output samples and no new one
  /// starts: run_montecarlo throws BatchCancelled, the finished runs kept in the checkpoint as
  /// a killed batch leaves them (the Python module's Ctrl-C).
  const std::atomic<bool>* cancel = nullptr;
  /// When set, called once for each run with its row of runs.csv as typed cells (the columns
  /// of montecarlo_columns()), in run order, on the calling thread, after the last run and
  /// before the files are moved into out_dir: the rows as data, for a front-end that returns
  /// them (Python's table), never as the file's text.
  std::function<void(const TableRow&)> row;
};

/// The columns of runs.csv and of MonteCarloOptions::row: run, the drawn parameters by their
/// keys, status, t_end_s, max_abs_error_m, rms_error_m, iae_m_s, saturation_time_fraction,
/// saturation_entries, window_max_abs_error_m (empty without a metrics window).
[[nodiscard]] std::vector<std::string> montecarlo_columns();

struct BatchCancelled : std::runtime_error {
  BatchCancelled() : std::runtime_error("the batch was cancelled") {}
};

/// Statistics of one metric over the runs that finished ("ok").
struct MetricStats {
  std::string name;
  std::size_t count = 0;  ///< Runs it is over; 0: no run finished, and the values mean nothing.
  double mean = 0, std = 0, p5 = 0, p50 = 0, p95 = 0, max = 0;
};

struct MonteCarloResult {
  std::size_t runs = 0;
  std::size_t failed = 0;  ///< Runs that diverged or faulted.
  std::vector<MetricStats> stats;
  std::vector<std::string> figures;
  /// Set when the histograms failed; then nothing is written (out_dir keeps what it had).
  std::string figure_error;
  bool written = false;  ///< The files are in out_dir.
  std::size_t resumed_runs = 0;   ///< Runs taken from the checkpoint of a resumed batch.
  bool worker_rank = false;       ///< An MPI rank other than 0: it computed runs and wrote nothing.
  std::size_t replaced_runs = 0;  ///< Finished runs of an unfinished batch that this one replaced.
  double wall_time_s = 0.0;
  /// summary.json's document, name for name: what the command writes and Python returns.
  nlohmann::json summary;
};

/// Refuses a scenario whose [uncertainty] section spreads no parameter (every run would be the
/// same plant), with a SpelledError that suggests one as the front-end takes it.
void check_montecarlo_scenario(const Scenario& scenario);

/// Runs the study and writes out_dir/runs.csv, out_dir/summary.json and the histograms of
/// max |e| and of the saturation time (hist_max_abs_error.png/.svg,
/// hist_saturation_time.png/.svg). Throws std::invalid_argument for an invalid scenario or
/// options (an ArgumentError for kRunsArgument), std::runtime_error when a file cannot be written.
[[nodiscard]] MonteCarloResult run_montecarlo(const Scenario& scenario, const MonteCarloOptions& options);

}  // namespace ehs::io
