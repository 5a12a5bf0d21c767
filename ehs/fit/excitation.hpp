#pragma once
/// \file An experiment to identify from: a spool command for the user to play on the rig
/// (`ehsctl excite`), sampled at a fixed rate, within the spool limits.
///  - multisine: harmonics of 1/duration from f_min to f_max, equal amplitudes, Schroeder's
///    phases φ_k = −π k(k−1)/K (a low crest factor), scaled to the peak amplitude;
///  - prbs: a maximum-length pseudo-random binary sequence of ±amplitude, one bit every
///    1/(2 f_max), so that its power is flat to about f_max: the longest register (3 to 24
///    bits) whose period 2^n − 1 fits in the signal's bits, repeated, so that the signal holds
///    whole periods (each with one more +amplitude bit than −amplitude) and a last part.
///  - steps (a valve experiment): a square wave of ±amplitude, one step every 1/(2 f_max): the
///    spool's step response again and again while the piston barely moves; a small amplitude
///    and an f_max below the valve's bandwidth let each step settle;
///  - friction (a friction experiment): kFrictionLevels spool openings from amplitude/100 to
///    amplitude, geometrically spaced, each held for duration/(2 kFrictionLevels) one way and as
///    long the other: slow steady motion both ways at velocities two decades apart, through the
///    Stribeck bump to the viscous slope, and back where it started.
/// All are zero-mean; the position drifts with them (the cylinder integrates the flow), so
/// the amplitude and length decide the stroke they need.

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "ehs/core/model/valve.hpp"
#include "ehs/core/validation.hpp"

namespace ehs::fit {

/// The registers a PRBS may use: periods 7 to 16 777 215 bits.
inline constexpr int kMinPrbsRegister = 3;
inline constexpr int kMaxPrbsRegister = 24;

/// The exponents a, b, c (0: none) of a primitive polynomial x^n + x^a + x^b + x^c + 1 of
/// degree n = `length`. Throws std::invalid_argument outside [kMinPrbsRegister, kMaxPrbsRegister].
[[nodiscard]] const std::array<std::uint32_t, 3>& primitive_taps(int length);

/// A Fibonacci linear-feedback shift register on a primitive polynomial: a maximum-length
/// sequence, period 2^length − 1, with 2^(length−1) ones in each period.
class MaximumLengthSequence {
 public:
  /// The register starts at seed mod (2^length − 1) + 1 (never the all-zero state).
  MaximumLengthSequence(int length, std::uint64_t seed);
  /// The next bit.
  bool next() noexcept;
  [[nodiscard]] std::uint32_t state() const noexcept { return state_; }
  [[nodiscard]] std::uint64_t period() const noexcept { return (std::uint64_t{1} << length_) - 1u; }

 private:
  int length_;
  std::uint32_t mask_ = 0;
  std::uint32_t feedback_ = 0;
  std::uint32_t state_ = 1;
};

/// The register for a signal of `bits` bits: the longest whose period fits in them, at least
/// kMinPrbsRegister, at most kMaxPrbsRegister (then the signal repeats it).
[[nodiscard]] int prbs_register_length(std::uint64_t bits) noexcept;

enum class ExcitationKind { multisine, prbs, steps, friction };

/// The friction experiment's number of spool openings (each held both ways).
inline constexpr int kFrictionLevels = 8;
/// The fewest rows a friction experiment's hold may have.
inline constexpr double kMinHoldRows = 10.0;

[[nodiscard]] std::string_view to_string(ExcitationKind kind) noexcept;
/// excite's arguments, as each front-end spells them.
inline constexpr Argument kSignalArgument{"signal", "--signal"};
inline constexpr Argument kAmplitudeArgument{"amplitude_m", "--amplitude"};
inline constexpr Argument kDurationArgument{"duration_s", "--duration"};
inline constexpr Argument kRateArgument{"sample_rate_hz", "--rate"};
inline constexpr Argument kExciteFMinArgument{"f_min_hz", "--f-min"};
inline constexpr Argument kExciteFMaxArgument{"f_max_hz", "--f-max"};

/// "multisine", "prbs", "steps" or "friction"; throws an ArgumentError (kSignalArgument)
/// naming them.
[[nodiscard]] ExcitationKind parse_excitation_kind(std::string_view name);

struct ExcitationSpec {
  ExcitationKind kind = ExcitationKind::multisine;
  double amplitude_m = 2e-3;     ///< peak spool position [m], > 0, within the spool limits
  double f_min_hz = 1.0;         ///< lowest frequency [Hz], > 0 (multisine)
  double f_max_hz = 200.0;       ///< highest frequency [Hz], > f_min, ≤ half the sample rate (steps: the square wave's steps every 1/(2 f_max); friction: unused)
  double duration_s = 10.0;      ///< length [s], > 0
  double sample_rate_hz = 1000.0;///< rows per second, > 0
  std::uint64_t seed = 1;        ///< prbs: the register's start

  /// Throws an ArgumentError naming the first setting that cannot be used (or the pair that
  /// cannot be used together), with what is allowed (the amplitude against `spool`).
  void validate(const SpoolLimits& spool) const;
  /// The same for a closed-loop experiment (closed_loop_experiment.hpp), where the signal is
  /// the reference's excursion: a multisine whose amplitude_m is at most half of `stroke_m`.
  void validate_closed_loop(double stroke_m) const;

 private:
  /// Everything but the amplitude: the length, the rate and the band.
  void validate_timing() const;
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
