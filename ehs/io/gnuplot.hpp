#pragma once
/// \file Figures through gnuplot (Debian gnuplot-nox: pngcairo and svg terminals). A script
/// is run in a working directory; the script writes each figure under a temporary name, and
/// only when gnuplot succeeds are they renamed onto their targets, so a failed run leaves no
/// figure that looks complete.

#include <filesystem>
#include <string>
#include <vector>

namespace ehs::io {

/// Whether `gnuplot` can be run (found on PATH).
[[nodiscard]] bool gnuplot_available();

/// Quotes a path or text for a gnuplot single-quoted string ('' stands for ').
[[nodiscard]] std::string gnuplot_quote(const std::string& text);

/// The temporary name under which a script must write `figure` (same directory).
[[nodiscard]] std::string pending_name(const std::string& figure);

/// What is wrong with a figure file gnuplot wrote ("" when nothing): missing, empty, or a
/// PNG or SVG cut short (no IEND chunk, no closing </svg>), as a full disk leaves it while
/// gnuplot still exits 0. The type is taken from the extension (".png", ".svg", or the same
/// before ".part").
[[nodiscard]] std::string figure_problem(const std::filesystem::path& file);

/// Writes `script` to `dir/script_name`, runs gnuplot on it with `dir` as working directory,
/// and renames each of `figures` (relative to dir) from its pending_name() onto its name.
/// Throws std::runtime_error with gnuplot's exit status and its stderr when it fails, when a
/// figure is missing, empty or cut short afterwards (figure_problem), or when gnuplot's stderr
/// reports an error although it exited 0.
void run_gnuplot(const std::filesystem::path& dir, const std::string& script_name,
                 const std::string& script, const std::vector<std::string>& figures);

}  // namespace ehs::io
