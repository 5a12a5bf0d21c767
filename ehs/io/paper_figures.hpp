#pragma once
/// \file The paper's Figures 1-7 from the two cases' timeseries.csv, as PNG (pngcairo) and
/// SVG, drawn by gnuplot. Axes are in the units an engineer reads (s, mm); the data stay in
/// SI in the CSVs, and the script converts. The script is kept beside the figures
/// (figures.gp), so a user can restyle them and run `gnuplot figures.gp` again.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ehs/core/analysis/metrics.hpp"
#include "ehs/core/model/valve.hpp"

namespace ehs::io {

struct PaperFigureInputs {
  std::string proposed_csv = "proposed/timeseries.csv";      ///< Relative to the output dir.
  std::string without_nn_csv = "without_nn/timeseries.csv";  ///< Relative to the output dir.
  SpoolLimits spool{};             ///< Drawn as the saturation limits [m].
  double paper_proposed_m = 0.0;   ///< The paper's max |e| over [22, 23] s, drawn in Figure 6 (0: none).
  double paper_without_nn_m = 0.0;
  double duration_s = 40.0;        ///< Horizon of the runs [s].
  /// The window Figure 6 zooms on and Figure 7's lower panel surrounds: the scenario's first
  /// metrics window ([22, 23] s for the paper's). None: Figure 6 shows the whole run only, and
  /// Figure 7's lower panel the last quarter of it.
  std::optional<TimeWindow> zoom = TimeWindow{22.0, 23.0};
};

/// The gnuplot script that draws fig1 ... fig7 (.png and .svg) in the current directory.
[[nodiscard]] std::string paper_figures_script(const PaperFigureInputs& in);

/// The figure files the script writes, in order: fig1.png, fig1.svg, ..., fig7.svg.
[[nodiscard]] std::vector<std::string> paper_figure_files();

/// Writes dir/figures.gp and runs it (see run_gnuplot). Returns the figure files written.
std::vector<std::string> render_paper_figures(const std::filesystem::path& dir, const PaperFigureInputs& in);

}  // namespace ehs::io
