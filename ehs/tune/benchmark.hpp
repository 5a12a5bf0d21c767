#pragma once
/// \file `ehsctl benchmark`: every law tuned alike on every task, then scored on plants it was
/// not tuned on.
///
/// A task is a scenario (the default suite: scenarios/benchmark/). For each (task, law) cell:
///   1. the law's default gain ranges (its kTuneRanges) are searched by `tune` with the same
///      budget (max_evals), the same objective and constraints, and the same `robust` plants
///      drawn from the task's [uncertainty] (common random numbers: every law meets the same
///      plants);
///   2. the tuned gains are run on `held_out` other plants, drawn from the same [uncertainty]
///      with another seed, the same for every law, and their metrics summarised (mean and p95
///      of the RMS error, the worst max |e|, the chattering and the saturation).
/// Cells are independent: they run on the threads and MPI ranks of the batch (mpi_batch.hpp),
/// and each finished cell is kept in a checkpoint (checkpoint.hpp), so that a killed benchmark
/// resumes where it stopped. Outputs: table.md, table.csv, summary.json, tuned/TASK/LAW.toml
/// and heatmap.png/.svg (docs/benchmark.md).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/validation.hpp"

namespace ehs::tune {

/// benchmark's arguments, as each front-end spells them (max_evals, robust: tuner.hpp's).
inline constexpr Argument kLawsArgument{"laws", "--laws"};
inline constexpr Argument kHeldOutArgument{"held_out", "--held-out"};
inline constexpr Argument kTasksArgument{"tasks", "TASK"};
inline constexpr std::size_t kMaxHeldOutPlants = 10'000;

/// One task: a scenario and its name (the file's stem).
struct BenchmarkTask {
  std::string name;
  Scenario scenario;
  std::string source;  ///< Where it was read from, for the tables.
};

struct BenchmarkOptions {
  std::vector<BenchmarkTask> tasks;
  std::vector<ControllerType> laws;  ///< Empty: every registered law.
  std::size_t max_evals = 120;       ///< Candidates each cell's tuning scores.
  std::size_t robust = 4;            ///< Plants each candidate is scored on.
  std::size_t held_out = 16;         ///< Plants the tuned gains are scored on.
  std::string objective = "rms_error_m";
  std::vector<std::string> constraints = {"max(chattering_index) <= 0.05", "max(saturation_time_fraction) <= 0.2"};
  std::uint64_t seed = 1;  ///< Of the tuning's plants and searches; the held-out plants take another stream.
  unsigned threads = 0;    ///< 0: one per core.
  std::filesystem::path out_dir;
  bool resume = false;
  bool figures = true;
  /// After each cell: (done, total).
  std::function<void(std::size_t, std::size_t)> progress;
  const std::atomic<bool>* cancel = nullptr;
};

/// The held-out plants' verdict on one cell's tuned gains.
struct HeldOutScore {
  std::size_t plants = 0;
  std::size_t failed = 0;          ///< Runs that diverged, faulted or were refused.
  std::string first_failure;       ///< Why the first failed run failed.
  double rms_mean_m = 0.0;         ///< Over the runs that finished; NaN when none did.
  double rms_p95_m = 0.0;
  double max_abs_error_m = 0.0;    ///< The worst run's.
  double chattering_mean = 0.0;
  double chattering_max = 0.0;
  double saturation_mean = 0.0;    ///< Fraction of the time saturated.
  double saturation_max = 0.0;
};

/// One (task, law) cell.
struct BenchmarkCell {
  std::string task;
  std::string law;
  std::string tune_status;          ///< tune's: "improved", "made_feasible", "no_improvement" or "infeasible".
  bool feasible = false;            ///< The tuned gains keep the constraints on the tuning's plants.
  double tuned_objective = 0.0;     ///< On the tuning's plants.
  std::vector<std::string> gain_keys;
  std::vector<double> gains;        ///< Tuned.
  std::size_t evaluations = 0;
  HeldOutScore held_out;
  /// "ok" (feasible, every held-out plant ran and kept the constraints), "infeasible" (no
  /// gains in the ranges kept the constraints), "held_out_constraints" (the held-out plants
  /// broke them), "diverged" (a held-out plant's run failed).
  std::string status;
  std::string tuned_toml;           ///< The task with the tuned gains.
};

[[nodiscard]] nlohmann::json to_json(const BenchmarkCell& cell);
[[nodiscard]] BenchmarkCell cell_from_json(const nlohmann::json& j);

struct BenchmarkResult {
  std::vector<BenchmarkCell> cells;  ///< Task-major: tasks[t] × laws[l] at t·laws + l.
  std::vector<std::string> tasks;
  std::vector<std::string> laws;
  nlohmann::json summary;            ///< summary.json's document.
  std::string table_md;
  std::size_t resumed_cells = 0;
  std::size_t replaced_cells = 0;
  bool worker_rank = false;
  double wall_time_s = 0.0;
};

/// The request checked once for both front-ends; throws an ArgumentError naming the argument:
/// no task, two tasks of one name, a task without an [uncertainty] spread, a law named twice,
/// max_evals, robust or held_out out of range, an objective or constraint that does not parse.
void check_benchmark(const BenchmarkOptions& options);

/// Runs the benchmark and writes its outputs into out_dir (as one set, when every cell is
/// done). Throws as check_benchmark, io::BatchRefused for a resume that does not match,
/// io::BatchCancelled when cancelled, std::runtime_error when a file cannot be written.
[[nodiscard]] BenchmarkResult run_benchmark(const BenchmarkOptions& options);

/// The shipped suite's task files, in name order, in `dir` (scenarios/benchmark).
[[nodiscard]] std::vector<std::filesystem::path> suite_files(const std::filesystem::path& dir);

}  // namespace ehs::tune
