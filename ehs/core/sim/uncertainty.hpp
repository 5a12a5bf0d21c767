#pragma once
/// \file Parameter uncertainty for Monte Carlo studies: how each true plant parameter is
/// drawn around its nominal value, and a counter-based random stream per run.
///
/// Run i of a study with seed S draws from its own stream, seeded by SplitMix64 from (S, i),
/// so its parameters do not depend on which thread runs it, or on how many runs come before
/// it: a batch split by index (threads here, MPI ranks later) gives the same rows. The
/// controller keeps its nominal gains and its nominal p_s.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

/// How one parameter is drawn around its nominal value p0.
struct Spread {
  enum class Kind { none, uniform, normal } kind = Kind::none;
  double amount = 0.0;    ///< Half-width (uniform) or standard deviation (normal), ≥ 0.
  bool relative = true;   ///< amount is a fraction of p0 (given in % in files); else absolute, SI.

  /// "none", "uniform 20%", "normal 5%", "uniform 50" (absolute, in the parameter's SI unit).
  [[nodiscard]] std::string to_string() const;
  friend bool operator==(const Spread&, const Spread&) = default;
};

/// Parses the text of Spread::to_string(); throws std::invalid_argument saying what is allowed.
[[nodiscard]] Spread parse_spread(std::string_view text);

/// One parameter a study may spread: its key (the same in [plant]/[valve] and in
/// [uncertainty], and the column of runs.csv), unit, doc, the plant parameter it draws, and
/// whether the draw must stay positive (else ≥ 0, or any sign for F_L). Each is a number of
/// ActuatorParams::describe with a `draw` tag (parameters.hpp): declared there, once.
struct UncertainParameter {
  std::string_view key;
  std::string_view unit;
  std::string_view doc;
  double ActuatorParams::*parameter = nullptr;
  enum class Sign { positive, non_negative, any } sign = Sign::any;
};

namespace detail {
// Walks ActuatorParams::describe for the numbers tagged with a draw, at compile time.
template <std::size_t N>
struct DrawCollector : NullFieldVisitor<ActuatorParams> {
  using NullFieldVisitor<ActuatorParams>::number;
  std::array<UncertainParameter, N> table{};
  std::array<bool, N> filled{};
  std::size_t count = 0;
  template <class... Path>
  constexpr void number(std::string_view key, std::string_view unit, std::string_view allowed,
                        std::string_view, ParameterTags tags, Path... path) {
    if (tags.draw == ParameterTags::kNoDraw) return;
    ++count;
    if constexpr (N > 0 && sizeof...(Path) == 1) {
      if (tags.draw >= N || filled[tags.draw]) throw "the draws must be numbered 0, 1, ... each once";
      filled[tags.draw] = true;
      // The bound of the value is the bound of its draws; a bound on another key (F_S ≥ F_C,
      // both ≥ 0) keeps the draw ≥ 0.
      const ValueBound bound = value_bound(allowed);
      table[tags.draw] = {key, unit, tags.spread_doc, path...,
                          bound == ValueBound::positive  ? UncertainParameter::Sign::positive
                          : bound == ValueBound::finite ? UncertainParameter::Sign::any
                                                        : UncertainParameter::Sign::non_negative};
    }
  }
};
constexpr std::size_t count_draws() {
  DrawCollector<0> c;
  ActuatorParams::describe(c);
  return c.count;
}
template <std::size_t N>
constexpr std::array<UncertainParameter, N> uncertain_table() {
  DrawCollector<N> c;
  ActuatorParams::describe(c);
  return c.table;
}
}  // namespace detail

/// How many parameters a study may spread.
inline constexpr std::size_t kNumUncertainParameters = detail::count_draws();

/// Every parameter a study may spread, in the order of the draws and of runs.csv's columns
/// (their `draw` tags): derived from ActuatorParams::describe at compile time.
inline constexpr std::array<UncertainParameter, kNumUncertainParameters> kUncertainParameters =
    detail::uncertain_table<kNumUncertainParameters>();

/// The parameters a Monte Carlo study may spread, each with its spread (none by default).
struct UncertaintySpec {
  /// By kUncertainParameters' order: spreads[i] is the spread of kUncertainParameters[i].
  std::array<Spread, kNumUncertainParameters> spreads{};

  /// The spread of the parameter `key` ("mass_kg"); throws std::out_of_range for another key.
  [[nodiscard]] Spread& at(std::string_view key);
  [[nodiscard]] const Spread& at(std::string_view key) const;

  void validate(check::Problems& problems) const;
  [[nodiscard]] bool any() const noexcept;
  friend bool operator==(const UncertaintySpec&, const UncertaintySpec&) = default;
};

/// What a random stream is for. Each purpose of each run has its own stream, so that a run's
/// sensor noise is independent of its plant draw even when both use the same seed.
enum class StreamPurpose : std::uint64_t {
  plant = 0,         ///< The true plant of a Monte Carlo run (draw_plant).
  sensor_noise = 1,  ///< The sensor noise of sampled mode (Sensor).
};

/// SplitMix64 (Steele, Lea & Flood 2014): a small, fast, well-mixed 64-bit generator, seeded
/// from (seed, run, purpose).
class RunStream {
 public:
  RunStream(std::uint64_t seed, std::uint64_t run, StreamPurpose purpose = StreamPurpose::plant) noexcept;
  std::uint64_t next() noexcept;
  double uniform01() noexcept;       ///< In [0, 1), 53 random bits.
  double standard_normal() noexcept; ///< Box-Muller, one value per two uniforms.

 private:
  std::uint64_t state_;
};

/// The true plant of one run: each parameter drawn by its spread. A draw that would make a
/// parameter that must be positive non-positive (a wide normal) is drawn again, so every
/// drawn plant validates.
[[nodiscard]] ActuatorParams draw_plant(const ActuatorParams& nominal, const UncertaintySpec& spec,
                                        RunStream& stream);

}  // namespace ehs
