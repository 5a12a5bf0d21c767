#include "ehs/fit/excitation.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace ehs::fit {

std::string_view to_string(ExcitationKind kind) noexcept {
  switch (kind) {
    case ExcitationKind::prbs: return "prbs";
    case ExcitationKind::steps: return "steps";
    case ExcitationKind::friction: return "friction";
    case ExcitationKind::multisine: break;
  }
  return "multisine";
}

const std::array<std::uint32_t, 3>& primitive_taps(int length) {
  // x^n + x^a (+ x^b + x^c) + 1, primitive over GF(2) (the tables of maximum-length LFSRs,
  // e.g. Xilinx XAPP052): the exponents below n, 0 where there is none. The tests run every
  // register through its whole period.
  static constexpr std::array<std::array<std::uint32_t, 3>, kMaxPrbsRegister + 1> kTaps{{
      {0, 0, 0},    {0, 0, 0},    {0, 0, 0},    {2, 0, 0},    {3, 0, 0},    {3, 0, 0},    {5, 0, 0},
      {6, 0, 0},    {6, 5, 4},    {5, 0, 0},    {7, 0, 0},    {9, 0, 0},    {6, 4, 1},    {4, 3, 1},
      {5, 3, 1},    {14, 0, 0},   {15, 13, 4},  {14, 0, 0},   {11, 0, 0},   {6, 2, 1},    {17, 0, 0},
      {19, 0, 0},   {21, 0, 0},   {18, 0, 0},   {23, 22, 17},
  }};
  if (length < kMinPrbsRegister || length > kMaxPrbsRegister) {
    throw std::invalid_argument(fmt::format("a PRBS register has {} to {} bits, not {}", kMinPrbsRegister,
                                            kMaxPrbsRegister, length));
  }
  return kTaps[static_cast<std::size_t>(length)];
}

MaximumLengthSequence::MaximumLengthSequence(int length, std::uint64_t seed) : length_(length) {
  const auto& taps = primitive_taps(length);
  mask_ = (std::uint32_t{1} << length) - 1u;
  // Bit k − 1 of the state is the term x^k: the feedback XORs the bits of x^n and of each tap.
  feedback_ = std::uint32_t{1} << (length - 1);
  for (const std::uint32_t t : taps) {
    if (t != 0) feedback_ |= std::uint32_t{1} << (t - 1);
  }
  state_ = static_cast<std::uint32_t>(seed % mask_) + 1u;  // any state but all zeros
}

bool MaximumLengthSequence::next() noexcept {
  const auto bit = static_cast<std::uint32_t>(std::popcount(state_ & feedback_) & 1);
  state_ = ((state_ << 1) | bit) & mask_;
  return bit != 0u;
}

int prbs_register_length(std::uint64_t bits) noexcept {
  int length = kMinPrbsRegister;
  while (length < kMaxPrbsRegister && (std::uint64_t{1} << (length + 1)) - 1u <= bits) ++length;
  return length;
}

ExcitationKind parse_excitation_kind(std::string_view name) {
  if (name == "multisine") return ExcitationKind::multisine;
  if (name == "prbs") return ExcitationKind::prbs;
  if (name == "steps") return ExcitationKind::steps;
  if (name == "friction") return ExcitationKind::friction;
  throw ArgumentError(kSignalArgument, fmt::format("\"{}\"", name),
                      "is not a signal; use multisine, prbs, steps or friction");
}

void ExcitationSpec::validate(const SpoolLimits& spool) const {
  const auto value = [](double v, const char* unit) { return fmt::format("{} {}", v, unit); };
  const double reach = std::min(-spool.lower_m, spool.upper_m);
  if (!(amplitude_m > 0.0 && amplitude_m <= reach)) {
    throw ArgumentError(kAmplitudeArgument, value(amplitude_m, "m"),
                        fmt::format("must be > 0 and within the spool limits [{}, {}] m, so at most {} m",
                                    spool.lower_m, spool.upper_m, reach));
  }
  validate_timing();
}

void ExcitationSpec::validate_closed_loop(double stroke_m) const {
  if (kind != ExcitationKind::multisine) {
    throw ArgumentError(kSignalArgument, fmt::format("\"{}\"", to_string(kind)),
                        "cannot excite the loop: a closed-loop experiment's reference is a multisine, whose "
                        "derivatives the laws take (a prbs, steps or friction command is played open loop)");
  }
  if (!(amplitude_m > 0.0 && amplitude_m <= 0.5 * stroke_m)) {
    throw ArgumentError(kAmplitudeArgument, fmt::format("{} m", amplitude_m),
                        fmt::format("is the reference's peak excursion in closed loop: it must be > 0 and at most half "
                                    "the stroke plant.stroke_m = {} m, so at most {} m",
                                    stroke_m, 0.5 * stroke_m));
  }
  validate_timing();
  // The reference's harmonics are k/duration inside the band: there must be one.
  if (std::floor(f_max_hz * duration_s + 1e-9) < std::ceil(f_min_hz * duration_s - 1e-9)) {
    throw ArgumentError({{kExciteFMinArgument, fmt::format("{} Hz", f_min_hz)},
                         {kExciteFMaxArgument, fmt::format("{} Hz", f_max_hz)},
                         {kDurationArgument, fmt::format("{} s", duration_s)}},
                        fmt::format("hold no harmonic of 1/duration = {} Hz, of which the closed-loop reference is made; "
                                    "widen the band or lengthen --duration",
                                    1.0 / duration_s));
  }
}

void ExcitationSpec::validate_timing() const {
  const auto value = [](double v, const char* unit) { return fmt::format("{} {}", v, unit); };
  if (!(duration_s > 0.0 && std::isfinite(duration_s) && duration_s <= 3600.0)) {
    throw ArgumentError(kDurationArgument, value(duration_s, "s"), "must be > 0 and at most 3600 s");
  }
  if (!(sample_rate_hz > 0.0 && std::isfinite(sample_rate_hz) && sample_rate_hz <= 1e6)) {
    throw ArgumentError(kRateArgument, value(sample_rate_hz, "Hz"), "must be > 0 and at most 1e6 Hz");
  }
  const std::vector<ArgumentError::Given> rows = {{kDurationArgument, value(duration_s, "s")},
                                                  {kRateArgument, value(sample_rate_hz, "Hz")}};
  if (duration_s * sample_rate_hz + 1.0 < 100.0) {
    throw ArgumentError(rows, "give fewer than the 100 rows a log needs for identification");
  }
  if (duration_s * sample_rate_hz > 1e8) throw ArgumentError(rows, "give more than 1e8 rows");
  if (kind == ExcitationKind::friction) {
    const double hold_rows = duration_s * sample_rate_hz / (2.0 * kFrictionLevels);
    if (hold_rows < kMinHoldRows) {
      throw ArgumentError(rows, fmt::format("give each of the friction experiment's {} holds {:.3g} rows; it needs at "
                                            "least {} (a longer --duration or a higher --rate)",
                                            2 * kFrictionLevels, hold_rows, kMinHoldRows));
    }
    return;  // f_min and f_max do not enter it
  }
  if (!(f_max_hz > 0.0 && f_max_hz <= 0.5 * sample_rate_hz)) {
    throw ArgumentError(kExciteFMaxArgument, value(f_max_hz, "Hz"),
                        fmt::format("must be > 0 and at most half the rate ({} Hz)", 0.5 * sample_rate_hz));
  }
  if (kind == ExcitationKind::multisine && !(f_min_hz > 0.0 && f_min_hz < f_max_hz)) {
    throw ArgumentError({{kExciteFMinArgument, value(f_min_hz, "Hz")}, {kExciteFMaxArgument, value(f_max_hz, "Hz")}},
                        "the lowest frequency must be > 0 and below the highest");
  }
  if (kind == ExcitationKind::multisine && f_min_hz < 1.0 / duration_s * (1.0 - 1e-9)) {
    throw ArgumentError({{kExciteFMinArgument, value(f_min_hz, "Hz")}, {kDurationArgument, value(duration_s, "s")}},
                        fmt::format("the lowest frequency is below 1/duration = {} Hz, the lowest a {} s signal can "
                                    "hold",
                                    1.0 / duration_s, duration_s));
  }
}

Excitation make_excitation(const ExcitationSpec& spec) {
  Excitation e;
  const auto n = static_cast<std::size_t>(std::floor(spec.duration_s * spec.sample_rate_hz + 1e-9)) + 1;
  e.t_s.resize(n);
  e.u_m.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) e.t_s[i] = static_cast<double>(i) / spec.sample_rate_hz;
  if (spec.kind == ExcitationKind::multisine) {
    // Harmonics k·f0 of f0 = 1/duration in [f_min, f_max], at most 400 of them, evenly spread.
    const double f0 = 1.0 / spec.duration_s;
    const auto k_lo = static_cast<std::size_t>(std::ceil(spec.f_min_hz / f0 - 1e-9));
    const auto k_hi = static_cast<std::size_t>(std::floor(spec.f_max_hz / f0 + 1e-9));
    const std::size_t stride = std::max<std::size_t>(1, (k_hi - k_lo + 1 + 399) / 400);
    std::vector<double> freqs;
    for (std::size_t k = k_lo; k <= k_hi; k += stride) freqs.push_back(static_cast<double>(k) * f0);
    const double count = static_cast<double>(freqs.size());
    for (std::size_t j = 0; j < freqs.size(); ++j) {
      const double kk = static_cast<double>(j + 1);
      const double phase = -std::numbers::pi * kk * (kk - 1.0) / count;  // Schroeder
      for (std::size_t i = 0; i < n; ++i) e.u_m[i] += std::cos(2.0 * std::numbers::pi * freqs[j] * e.t_s[i] + phase);
    }
    double peak = 0.0;
    for (const double u : e.u_m) peak = std::max(peak, std::abs(u));
    for (double& u : e.u_m) u *= peak > 0.0 ? spec.amplitude_m / peak : 0.0;
  } else if (spec.kind == ExcitationKind::steps) {
    // A square wave: +amplitude for 1/(2 f_max), then −amplitude as long, and so on.
    const double step_s = 1.0 / (2.0 * spec.f_max_hz);
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::uint64_t>(std::floor(e.t_s[i] / step_s + 1e-9));
      e.u_m[i] = k % 2 == 0 ? spec.amplitude_m : -spec.amplitude_m;
    }
  } else if (spec.kind == ExcitationKind::friction) {
    // Hold h (of 2 N, each duration/(2 N) long) opens the spool to level h/2 of N, geometric
    // from amplitude/100 to amplitude, + on even holds and − on odd ones; the last row belongs
    // to the last hold.
    constexpr int levels = kFrictionLevels;
    const double hold_s = spec.duration_s / (2.0 * levels);
    for (std::size_t i = 0; i < n; ++i) {
      const int h = std::min(2 * levels - 1, static_cast<int>(std::floor(e.t_s[i] / hold_s + 1e-9)));
      const double level = spec.amplitude_m * std::pow(100.0, static_cast<double>(h / 2 - (levels - 1)) / (levels - 1));
      e.u_m[i] = h % 2 == 0 ? level : -level;
    }
  } else {
    // One bit every 1/(2 f_max); the longest maximum-length register whose period fits in the
    // signal's bits, repeated, so that the signal holds whole periods (and a last part).
    const double bit_s = 1.0 / (2.0 * spec.f_max_hz);
    const auto bits_available = static_cast<std::uint64_t>(std::floor(spec.duration_s / bit_s + 1e-9)) + 1;
    const int length = prbs_register_length(bits_available);
    MaximumLengthSequence mls(length, spec.seed);
    std::uint64_t bit_index = 0;
    double level = mls.next() ? spec.amplitude_m : -spec.amplitude_m;
    for (std::size_t i = 0; i < n; ++i) {
      const auto b = static_cast<std::uint64_t>(std::floor(e.t_s[i] / bit_s + 1e-9));
      while (bit_index < b) {
        level = mls.next() ? spec.amplitude_m : -spec.amplitude_m;
        ++bit_index;
      }
      e.u_m[i] = level;
    }
  }
  return e;
}

void add_white_noise(std::vector<double>& x, double sigma, std::uint64_t seed) {
  if (!(sigma > 0.0)) return;
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  for (double& v : x) v += noise(gen);
}

}  // namespace ehs::fit
