#pragma once
/// \file An experiment to identify from: a spool command for the user to play on the rig
/// (`ehsctl excite`), sampled at a fixed rate, within the spool limits.
///  - multisine: harmonics of 1/duration from f_min to f_max, equal amplitudes, Schroeder's
///    phases φ_k = −π k(k−1)/K (a low crest factor), scaled to the peak amplitude;
///  - prbs: a maximum-length pseudo-random binary sequence of ±amplitude, one bit every
///    1/(2 f_max), so that its power is flat to about f_max.
/// Both are zero-mean; the position drifts with them (the cylinder integrates the flow), so
/// the amplitude and length decide the stroke they need.

#include <cstdint>
#include <string_view>
#include <vector>

#include "ehs/core/model/valve.hpp"

namespace ehs::fit {

enum class ExcitationKind { multisine, prbs };

[[nodiscard]] std::string_view to_string(ExcitationKind kind) noexcept;
/// "multisine" or "prbs"; throws std::invalid_argument naming both.
[[nodiscard]] ExcitationKind parse_excitation_kind(std::string_view name);

struct ExcitationSpec {
  ExcitationKind kind = ExcitationKind::multisine;
  double amplitude_m = 2e-3;     ///< peak spool position [m], > 0, within the spool limits
  double f_min_hz = 1.0;         ///< lowest frequency [Hz], > 0 (multisine)
  double f_max_hz = 200.0;       ///< highest frequency [Hz], > f_min, ≤ half the sample rate
  double duration_s = 10.0;      ///< length [s], > 0
  double sample_rate_hz = 1000.0;///< rows per second, > 0
  std::uint64_t seed = 1;        ///< prbs: the register's start

  /// Throws std::invalid_argument naming the first setting that cannot be used, with what
  /// is allowed (the amplitude against `spool`).
  void validate(const SpoolLimits& spool) const;
};

/// The sample times 0, 1/rate, ..., duration and the spool command at each.
struct Excitation {
  std::vector<double> t_s;
  std::vector<double> u_m;
};
[[nodiscard]] Excitation make_excitation(const ExcitationSpec& spec);

/// Adds white Gaussian noise of standard deviation sigma to every sample of x (a sensor's
/// noise on a simulated log), from a generator seeded with `seed`.
void add_white_noise(std::vector<double>& x, double sigma, std::uint64_t seed);

}  // namespace ehs::fit
