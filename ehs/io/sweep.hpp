#pragma once
/// \file `ehsctl sweep`: a grid over any scenario keys, each case of each point run like
/// `ehsctl run`, one row per case in sweep.csv. The grid's axes come from `--vary` texts
///   KEY=V1,V2,...          the values as written (numbers, strings, booleans),
///   KEY=linspace(A,B,N)    N values evenly spaced from A to B,
///   KEY=logspace(A,B,N)    N values evenly spaced in log10 from A to B (A, B > 0: the
///                          endpoints are values, not exponents),
/// and the points are their Cartesian product, the first axis outermost. Each value is applied
/// like a `--set`, so the scenario's own checks hold for every point before anything runs.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/validation.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/summary.hpp"
#include "ehs/io/table.hpp"

namespace ehs::io {

struct SweepAxis {
  std::string key;                  ///< e.g. "controller.k_e"
  std::vector<std::string> values;  ///< As TOML value texts, in order.
  bool log_spaced = false;          ///< Made by logspace(): figures use a log axis.
};

/// Parses one `--vary` text; std::invalid_argument saying what is wrong and what is allowed.
/// Lists split at commas outside brackets and quotes, so `metrics.windows_s=[[1,2]],[[3,4]]`
/// is two values.
[[nodiscard]] SweepAxis parse_sweep_axis(const std::string& text);

/// The grid's points: for each, the index of its value on every axis, first axis outermost.
/// std::invalid_argument beyond `max_points`.
[[nodiscard]] std::vector<std::vector<std::size_t>> sweep_points(const std::vector<SweepAxis>& axes,
                                                                 std::size_t max_points = 100000);

/// What each point runs: the scenario as it is ("scenario", one case named after its
/// controller), or the paper's pair ("paper": the proposed law with and without its NN term).
enum class SweepCases { scenario, paper };
/// The cases' choice, as each front-end spells it.
inline constexpr Argument kCasesArgument{"cases", "--cases"};
/// "scenario" or "paper"; std::invalid_argument otherwise.
[[nodiscard]] SweepCases parse_sweep_cases(const std::string& text);

/// The columns of sweep.csv, fixed before anything runs: one per key, then the case, its
/// controller and status, the whole-run metrics, two per metrics window of the scenario
/// (window_K_max_abs_error_m, window_K_rms_error_m, K from 0 in the order of
/// metrics.windows_s), and, when the reference is made of moves, the step-response metrics
/// worst over the moves.
struct SweepColumns {
  std::vector<std::string> keys;
  std::vector<TimeWindow> windows;
  bool moves = false;
  /// The columns' names, in order.
  [[nodiscard]] std::vector<std::string> names() const;
  /// The numeric columns after status (t_end_s and the metrics), in order: SweepRow::fields.
  [[nodiscard]] std::vector<std::string> field_names() const;
  [[nodiscard]] std::string header() const;  ///< With its newline.
  /// The cells of one case: `values` as written on each axis (texts); metrics the run does
  /// not have (a window it did not reach, a move that never settled) are empty.
  [[nodiscard]] TableRow cells(const std::vector<std::string>& values, const CaseSummary& c) const;
  /// Those cells as sweep.csv's line (with its newline).
  [[nodiscard]] std::string row(const std::vector<std::string>& values, const CaseSummary& c) const;
};

/// What a sweep runs: each point's cases in grid order (a point's cases together), and the
/// columns of its rows. Made once by plan_sweep, then each case runs independently (threads,
/// MPI ranks) and row() makes its line of sweep.csv.
struct SweepPlan {
  SweepColumns columns;
  std::vector<Scenario> scenarios;                   ///< One per case.
  std::vector<std::string> case_names;               ///< "pid", or "proposed" and "without_nn".
  std::vector<std::vector<std::string>> point_values;  ///< One per point: each key's value text.
  std::size_t cases_per_point = 1;
  /// The cells of case i, run to `outcome`.
  [[nodiscard]] TableRow cells(std::size_t i, const RunOutcome& outcome) const;
  /// Its sweep.csv line.
  [[nodiscard]] std::string row(std::size_t i, const RunOutcome& outcome) const;
};

/// The plan of a grid: `resolve` makes a point's scenario from its overrides (each
/// `KEY=VALUE`, named "ORIGIN KEY=VALUE" in messages: "--vary" on the command line), throwing
/// as the caller's resolver does when the values do not make a valid scenario. Throws
/// std::invalid_argument for the paper's pair (SweepCases::paper) of another law than the
/// paper's. The columns hold the windows of the point with the most, and the step-response
/// columns when any point's reference is made of moves.
[[nodiscard]] SweepPlan plan_sweep(const std::vector<SweepAxis>& axes, SweepCases cases,
                                   const std::function<Scenario(const std::vector<Override>&)>& resolve,
                                   const std::string& origin);

/// The metric's choice, as each front-end spells it.
inline constexpr Argument kMetricArgument{"metric", "--metric"};
/// The column a sweep is judged by (`--metric`): the table's first metric, the figures, and
/// summary.json's "best", the smallest (every metric column is an error, a time, a fraction or
/// a count that a better law makes smaller).
struct SweepMetric {
  std::string column;     ///< Its sweep.csv column, e.g. "window_0_max_abs_error_m".
  std::size_t field = 0;  ///< Its index in SweepColumns::field_names() (SweepRow::fields).
  std::string label;      ///< In words, e.g. "max |e| over [22, 23] s".
  std::string unit;       ///< Of the shown value, e.g. "mm"; empty for a pure number.
  double scale = 1.0;     ///< Shown value = SI value * scale.
  /// The label with its unit: "max |e| over [22, 23] s [mm]".
  [[nodiscard]] std::string axis_label() const;
  /// An SI value as shown (in `unit`), "-" when it is not finite.
  [[nodiscard]] std::string shown(double si) const;
};
/// The metric named `column` among `columns`' metric columns (every column after status but
/// t_end_s); empty: max |e| over the first metrics window, or over the whole run without one.
/// std::invalid_argument naming the columns this sweep has.
[[nodiscard]] SweepMetric sweep_metric(const SweepColumns& columns, const std::string& column = "");

/// A sweep.csv row read back (rows travel between MPI ranks and through checkpoints as text).
struct SweepRow {
  std::vector<std::string> values;  ///< One per key.
  std::string case_name;
  std::string controller;
  std::string status;
  double t_end_s = 0.0;
  double max_abs_error_m = 0.0;
  double rms_error_m = 0.0;
  double saturation_time_fraction = 0.0;
  WorstMove moves;
  std::vector<double> fields;  ///< Every numeric column after status, as field_names(); NaN: empty.
  /// The metric's value (SI); NaN for a run that did not finish or a cell that is empty.
  [[nodiscard]] double value(const SweepMetric& metric) const;
};
[[nodiscard]] SweepRow parse_sweep_row(const SweepColumns& columns, const std::string& line);

/// sweep.md (the table ehsctl prints): for "scenario", a row per case with the metric, then
/// max |e|, RMS e, the time saturated (and the step response); for "paper", a row per point with
/// the metric with and without the NN term and the improvement (its relative decrease).
[[nodiscard]] std::string sweep_markdown(const SweepColumns& columns, const SweepMetric& metric,
                                         const std::vector<SweepRow>& rows, SweepCases cases);

/// The row of each case with the smallest finite value of the metric, the first of equal ones
/// in grid order, in the order the cases first appear; a case with none is left out.
[[nodiscard]] std::vector<const SweepRow*> best_rows(const SweepMetric& metric, const std::vector<SweepRow>& rows);

/// summary.json: the axes, cases, windows, the metric, the number of rows by status, and the
/// best point of each case by the metric.
[[nodiscard]] std::string sweep_summary_json(const SweepColumns& columns, const SweepMetric& metric,
                                             const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows,
                                             SweepCases cases);

/// The figures of the metric into `dir`: for one axis, against its values (sweep.png, .svg; one
/// curve per case; log x when the axis is log-spaced); for two axes, a heat map per case
/// (sweep_heatmap_CASE.png, .svg). None for three or more. Returns their names;
/// std::runtime_error when gnuplot fails.
std::vector<std::string> write_sweep_figures(const std::filesystem::path& dir, const SweepMetric& metric,
                                             const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows);

}  // namespace ehs::io
