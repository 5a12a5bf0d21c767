#pragma once
/// \file The files `ehsctl linearize` and `ehsctl frf` write into a staging directory
/// (io/output_dir.hpp), and the text they print.

#include <complex>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "ehs/core/analysis/linearize.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/freq/frf.hpp"
#include "ehs/freq/margins.hpp"
#include "ehs/freq/state_space.hpp"

namespace ehs::freq {

/// A linearisation with what ehs::freq computes of it.
struct LinearizationReport {
  Linearization lin;
  std::string at;                      ///< the point as given ("y=0.028,v=0")
  std::vector<Pole> closed_loop_poles, plant_poles;
  std::vector<double> f_hz;
  std::vector<std::complex<double>> closed_loop_bode, plant_bode;
  double closed_loop_bandwidth_hz = 0.0;
  /// max over the grid of |20 log10 |G_yd / G_ref|| [dB]: how far the single-input realisation
  /// (A, B, C, D of the MAT-file) is from the four-input form after rounding.
  double single_input_max_db_difference = 0.0;
  /// The loop broken at the spool command: L(jω) on f_hz, and its margins.
  std::vector<std::complex<double>> loop_bode;
  LoopMargins margins;
};

/// What `ehsctl linearize` (and ehsctl.linearize()) is asked for.
struct LinearizeRequest {
  std::string at;  ///< "t=T", "y=Y,v=0" or "y=Y" (parse_linearize_at)
  double f_min_hz = 0.01;
  double f_max_hz = 1e6;
  std::size_t per_decade = 20;
};

/// The scenario linearised as `request` asks, with its poles and Bode: what both front-ends
/// call. Validates the request first (ArgumentError: the point, Y within [0, plant.stroke_m],
/// the grid) and the scenario (std::invalid_argument). Nothing is written.
[[nodiscard]] LinearizationReport run_linearize(const Scenario& s, const LinearizeRequest& request);

/// Poles, the Bode on `f_hz` and the loop's margins for a linearisation; `sample_time_s` > 0
/// (a sampled scenario's T_s) adds what the hold's delay takes of the phase margin.
[[nodiscard]] LinearizationReport analyse(const Linearization& lin, const std::string& at,
                                          const std::vector<double>& f_hz, double sample_time_s = 0.0);

/// linearization.json (with the loop's model and margins), linearization.mat, bode.csv,
/// loop.csv and (figures) bode, loop_bode and nyquist .png/.svg; returns the figure files.
std::vector<std::string> write_linearization_outputs(const std::filesystem::path& dir, const Scenario& s,
                                                     const LinearizationReport& r, bool figures);

/// The loop's margins as the summary prints them.
[[nodiscard]] std::string margins_text(const LoopMargins& m);

/// The readable summary: the point, the notes, both eigenvalue tables, the loop's margins.
[[nodiscard]] std::string linearization_text(const Scenario& s, const LinearizationReport& r);

/// What `ehsctl frf` reports at the chosen frequency.
struct FrfReport {
  FrfResult result;
  FrfOptions options;
  double at_frequency_hz = 0.0;
  std::complex<double> closed_loop_at, plant_at;
  std::size_t samples = 0;
  double fs_hz = 0.0;
};

/// What `ehsctl frf` (and ehsctl.frf()) is asked for.
struct FrfRequest {
  std::size_t segments = 8;
  std::string window = "hann";
  double at_frequency_hz = 0.0;  ///< 0: the valid band's geometric centre
  double skip_s = 0.0;           ///< Seconds at the start left out (a transient)
  double min_coherence = 0.99;
};

/// The run stopped before its horizon: nothing to estimate from.
struct FrfRunStopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The request's arguments, as ehsctl.frf() and `ehsctl frf` spell them.
inline constexpr Argument kMinCoherenceArgument{"min_coherence", "--min-coherence"};
inline constexpr Argument kSkipArgument{"skip_s", "--skip"};
inline constexpr Argument kAtFrequencyArgument{"at_frequency_hz", "--at-frequency"};

/// Runs the scenario and estimates both responses, as `ehsctl frf` does: ArgumentError for a
/// request out of range, std::invalid_argument (saying what is allowed) for a reference that
/// is not a chirp or a multisine, too few samples per segment, no bin reaching the coherence, or a frequency outside
/// the valid band; FrfRunStopped when the run diverges or faults. `source` names the scenario in
/// messages. Nothing is written.
[[nodiscard]] FrfReport run_frf(const Scenario& s, const FrfRequest& request, const std::string& source);

/// frf.csv, summary.json and (figures) frf.png/.svg; returns the figure files.
std::vector<std::string> write_frf_outputs(const std::filesystem::path& dir, const Scenario& s, const FrfReport& r,
                                           bool figures);

[[nodiscard]] std::string frf_text(const Scenario& s, const FrfReport& r);

/// Phase in degrees, unwrapped across the finite entries (NaN stays NaN).
[[nodiscard]] std::vector<double> unwrapped_phase_deg(const std::vector<std::complex<double>>& h);

}  // namespace ehs::freq
