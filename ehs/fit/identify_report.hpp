#pragma once
/// \file What `ehsctl identify` writes into its output directory:
///  - identified.toml: the prior scenario with the fitted values, each with its 95 %
///    interval and standard error as a comment (a valid scenario: `ehsctl check` reads it);
///  - summary.json: estimates, standard errors, intervals, correlations, the noise levels and
///    residual RMS, iterations, cost and status;
///  - fit.csv: t, measured and simulated y (and p_L, y_dot where logged), residuals;
///  - figures: measured against simulated y and p_L, the residuals, the correlation heat map;
///  - with a held-out log (validation.hpp): validation.csv and its figures, and summary.json's
///    "validation" (null without one).

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ehs/fit/identify.hpp"
#include "ehs/fit/validation.hpp"

namespace ehs::fit {

/// The settings of the run, for summary.json.
struct IdentifyRun {
  std::string log_file;
  std::string prior_file;  ///< "" for the built-in scenario
  IdentifyOptions options;
  double wall_time_s = 0.0;
  /// With --models: model_selection_document() (model_selection.hpp), summary.json's
  /// "model_selection"; null for a single fit.
  nlohmann::json model_selection;
};

/// The identified scenario's name: the log file's stem (every character a scenario name does
/// not allow made '_') and "_identified"; "identified" for a log without a name.
[[nodiscard]] std::string identified_name(const std::string& log_file);
[[nodiscard]] std::string identified_toml(const IdentifyResult& r, const IdentifyRun& run);
/// The result as summary.json holds it: the one serialiser of identify's result, which
/// summary.json and the Python module's dict both are (same names, same values).
[[nodiscard]] nlohmann::json summary_document(const IdentifyResult& r, const IdentifyRun& run,
                                              const Validation* validation = nullptr);
/// summary_document(), indented, with a final newline.
[[nodiscard]] std::string summary_json(const IdentifyResult& r, const IdentifyRun& run,
                                       const Validation* validation = nullptr);
[[nodiscard]] std::string fit_csv(const MeasuredLog& log, const IdentifyResult& r);

/// The amplitude spectrum of x sampled at t_s (uniformly, at the median step): Welch's
/// average of Hann-windowed segments of L samples (the largest power of 2 up to `segment` and
/// the length of x), half overlapping, each with its mean removed, at the bins k fs/L,
/// k = 1 … L/2, scaled so that a sinusoid of amplitude a on a bin reads a (between bins, no
/// less than the window's scalloping, −1.42 dB) and the segments' powers averaged. identify
/// draws its residuals' (residual_spectrum.csv/.png): noise reads flat, what the model misses
/// stands out as peaks. Empty below 8 samples.
struct AmplitudeSpectrum {
  std::vector<double> f_hz, amplitude;
};
[[nodiscard]] AmplitudeSpectrum amplitude_spectrum(const std::vector<double>& t_s, const std::vector<double>& x,
                                                   std::size_t segment = 1024);

/// Writes the files (and, with `figures`, the figures through gnuplot) into `dir`, a
/// command's staging directory; `validation` (or null) with its log. Returns the figures' names.
std::vector<std::string> write_identify_outputs(const std::filesystem::path& dir, const MeasuredLog& log,
                                                const IdentifyResult& r, const IdentifyRun& run, bool figures,
                                                const MeasuredLog* validation_log = nullptr,
                                                const Validation* validation = nullptr);

/// A log as identify reads it: t,u_sat,y,p_L,y_dot, shortest round-trip numbers.
[[nodiscard]] std::string log_csv(const std::vector<double>& t_s, const std::vector<double>& u_sat_m,
                                  const PlantResponse& response);

}  // namespace ehs::fit
