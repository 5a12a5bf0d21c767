#pragma once
/// \file The quick look of `ehsctl run --plot`: run.png and run.svg beside timeseries.csv,
/// four panels over the run: y and y_d, the error e, the applied spool sat(u) with its limits
/// (and the metering spool x_v of a rig with valve dynamics), and the load pressure p_L.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/core/sim/scenario.hpp"

namespace ehs::io {

/// The columns the figure reads, in the names of timeseries.csv.
inline constexpr std::string_view kRunFigureColumns[] = {"t", "y", "y_d", "e", "u_sat", "p_L"};

/// The gnuplot script for `csv` (a path relative to the directory it runs in), whose header
/// line is `header`; std::invalid_argument naming a column the figure needs that the CSV lacks.
[[nodiscard]] std::string run_figure_script(const Scenario& scenario, const std::string& csv, const std::string& header);

/// Draws run.png and run.svg in `dir` from dir/timeseries.csv (run_gnuplot: all or nothing;
/// std::runtime_error when gnuplot fails). Returns the figures' names.
std::vector<std::string> write_run_figure(const std::filesystem::path& dir, const Scenario& scenario);

}  // namespace ehs::io
