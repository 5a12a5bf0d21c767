#pragma once
/// \file `ehsctl compare`: several controllers on one scenario, side by side. Each controller
/// runs the same plant, reference, load, sensor and simulation settings with its own gains
/// from the scenario; the results are DIR/<controller>/timeseries.csv, one summary.json with
/// a case per controller, table.md and table.csv, and overlay figures of y_d and every y, of
/// e and of u (compare_tracking, compare_error, compare_control; PNG and SVG).

#include <filesystem>
#include <string>
#include <vector>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/io/mat_file.hpp"
#include "ehs/io/summary.hpp"

namespace ehs::io {

/// One case of a comparison of scenario files: its label and its scenario (its own law, gains
/// and everything else).
struct NamedScenario {
  std::string label;
  Scenario scenario;
};

struct CompareOptions {
  std::filesystem::path out_dir = "results/compare";
  std::vector<ControllerType> controllers{kAllControllers.begin(), kAllControllers.end()};
  /// When not empty, the cases are these scenarios side by side (each with its own law and
  /// gains, e.g. the tuned.toml of several tunings), and `controllers` is not used.
  std::vector<NamedScenario> scenarios;
  bool figures = true;
  unsigned threads = 2;
  TableFormat format = TableFormat::csv;  ///< CSV and/or MAT-file tables (mat_file.hpp).
};

struct Comparison {
  std::vector<CaseSummary> cases;  ///< In the order of CompareOptions::controllers
  std::string table_markdown;
  std::vector<std::string> figures;  ///< Files written (relative to out_dir)
  /// Set when the figures failed; then nothing is written (out_dir keeps what it had).
  std::string figure_error;
  bool written = false;              ///< The files are in out_dir.
};

/// Parses "a,b,c" into controller types; throws std::invalid_argument naming a bad or
/// repeated name and listing the valid ones.
[[nodiscard]] std::vector<ControllerType> parse_controller_list(const std::string& list);

/// Labels for scenario files, one each: the file's stem, and where two stems agree the name of
/// the directory above it too ("tune_pid/tuned"), then a number.
[[nodiscard]] std::vector<std::string> scenario_labels(const std::vector<std::filesystem::path>& files);

/// The sections of the scenario file (plant, reference, simulation, ...) in which `a` and `b`
/// differ, their controllers' and [uncertainty] apart: where two cases of a comparison of
/// scenario files are not the same experiment. Empty when they are.
[[nodiscard]] std::vector<std::string> experiment_differences(const Scenario& a, const Scenario& b);

/// Runs the comparison and writes its files (data atomically, together). Throws
/// std::runtime_error when a file cannot be written.
[[nodiscard]] Comparison compare(const Scenario& base, const CompareOptions& options);

/// The table of the comparison, one row per case: max |e|, RMS e, IAE, e_F, ∫u² dt,
/// saturation time, chattering index, status. As Markdown, or as CSV in SI units.
[[nodiscard]] std::string comparison_markdown(const std::vector<CaseSummary>& cases);
[[nodiscard]] std::string comparison_csv(const std::vector<CaseSummary>& cases);

}  // namespace ehs::io
