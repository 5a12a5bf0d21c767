#pragma once
/// \file Parameter uncertainty for Monte Carlo studies: how each true plant parameter is
/// drawn around its nominal value, and a counter-based random stream per run.
///
/// Run i of a study with seed S draws from its own stream, seeded by SplitMix64 from (S, i),
/// so its parameters do not depend on which thread runs it, or on how many runs come before
/// it: a batch split by index (threads here, MPI ranks later) gives the same rows. The
/// controller keeps its nominal gains and its nominal p_s.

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

/// The parameters issue #5 names, each with its spread (none by default).
struct UncertaintySpec {
  Spread mass;             ///< m
  Spread damping;          ///< b
  Spread bulk_modulus;     ///< β_e
  Spread leakage;          ///< C_tl
  Spread valve_gain;       ///< C_d·ω (drawn as a factor on C_d)
  Spread half_volume;      ///< V_t
  Spread supply_pressure;  ///< p_s of the plant (the controller keeps its nominal p_s)
  Spread load_force;       ///< F_L (nominal 0 in the paper: give it absolute, in N)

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
