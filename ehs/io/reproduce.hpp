#pragma once
/// \file The paper's numerical study (Section V) end to end, for `ehsctl reproduce` and the
/// Python module: run "proposed" and "without_nn" from a base scenario, write both time
/// series, summary.json (with a paper_comparison block), table.md and Figures 1-7.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/io/mat_file.hpp"
#include "ehs/io/summary.hpp"

namespace ehs::io {

struct ReproduceOptions {
  std::filesystem::path out_dir = "results/paper";
  bool figures = true;   ///< Draw fig1-fig7 with gnuplot.
  unsigned threads = 2;  ///< Threads for the two cases.
  TableFormat format = TableFormat::csv;  ///< CSV and/or MAT-file tables (mat_file.hpp).
};

struct Reproduction {
  std::vector<CaseSummary> cases;  ///< proposed, without_nn
  std::string table_markdown;      ///< The error table (also written to table.md).
  std::vector<std::string> figures;  ///< Figure files written, relative to out_dir.
  /// Why the figures could not be drawn although asked for (gnuplot failed). Then nothing is
  /// written: the output directory keeps what it had.
  std::string figure_error;
  bool written = false;  ///< The files are in out_dir (false only with a figure_error).
};

/// Runs the study and writes its files into out_dir as one set (OutputDir). Throws
/// std::invalid_argument for an invalid scenario and std::runtime_error when a file cannot be
/// written; a failure of gnuplot is reported in Reproduction::figure_error instead.
[[nodiscard]] Reproduction reproduce(const Scenario& base, const ReproduceOptions& options);

}  // namespace ehs::io
