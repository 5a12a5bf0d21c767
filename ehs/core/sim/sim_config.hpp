#pragma once
/// \file How a closed loop is simulated: mode, step, horizon and output interval.

#include <cstddef>
#include <string_view>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/sim/integrator.hpp"

#include "ehs/core/validation.hpp"

namespace ehs {

enum class SimMode {
  /// The paper's: the controller is evaluated at every integrator stage and its states
  /// (ŵ) are integrated with the plant by fixed-step RK4 (docs/design.md §6).
  continuous,
  /// Realistic: the controller's update() runs every T_s with a zero-order hold on u; the
  /// plant is integrated with fixed RK4 sub-steps of dt in between.
  sampled,
};

[[nodiscard]] std::string_view to_string(SimMode mode) noexcept;
/// "continuous" or "sampled"; throws std::invalid_argument listing both.
[[nodiscard]] SimMode parse_sim_mode(std::string_view name);

struct SimConfig {
  SimMode mode = SimMode::continuous;
  /// Continuous mode only: "auto" or a method of integrator_registry.hpp (sampled mode always
  /// takes fixed RK4 sub-steps of dt).
  Integrator integrator = Integrator::automatic();
  /// An adaptive method (StepPolicy): relative tolerance of the local error, > 0. The absolute tolerances are this
  /// times the typical scale of each state: 0.01 m, 0.01 m/s, 1e5 Pa, 1 (ŵ).
  double rel_tol = 1e-6;
  double dt_s = 1e-5;               ///< Integration step [s], > 0 (docs/design.md §6).
  /// Controller period T_s in sampled mode [s], a multiple of dt. 1e-4 (10 kHz): the paper's
  /// gains put closed-loop poles near 5e3-1e4 /s, and at T_s = 1 ms the loop chatters between
  /// the spool limits (≈ 90 % of the time saturated).
  double sample_time_s = 1e-4;
  double duration_s = 40.0;         ///< Horizon [s], a multiple of dt (docs/design.md §10).
  double output_interval_s = 1e-3;  ///< Recording interval [s], a multiple of dt (docs/design.md §10).
  State initial_state{};            ///< y(0), ẏ(0), p_L(0) (docs/design.md §4: all zero).
  /// A run stops as diverged when a state is non-finite or |y| exceeds this [m], > 0.
  double divergence_position_m = 10.0;

  /// Records every problem (field, value, allowed range) in `problems`.
  void validate(check::Problems& problems) const;
  /// Throws ValidationError (a std::invalid_argument) listing every problem.
  void validate() const;

  [[nodiscard]] std::size_t num_steps() const noexcept;      ///< duration / dt
  [[nodiscard]] std::size_t output_stride() const noexcept;  ///< output_interval / dt
  [[nodiscard]] std::size_t substeps() const noexcept;       ///< T_s / dt (sampled mode)

  /// The output times are k·Δ for k = 0 … ⌊T/Δ⌋ (Δ the output interval, T the horizon),
  /// then T itself when T is not a multiple of Δ: a run always reports its last sample.
  /// This is the number of output times after t = 0, so a run records output_count() + 1
  /// rows.
  [[nodiscard]] std::size_t output_count() const noexcept;
  /// The k-th output time, k = 0 … output_count() [s]: k·Δ, or T for the last one.
  [[nodiscard]] double output_time(std::size_t k) const noexcept;
};

/// SimConfig's output times, their ratios taken once: a loop asks for them at every step and
/// every row (SimConfig::output_time takes two ratios at each call). The same values.
class OutputTimes {
 public:
  explicit OutputTimes(const SimConfig& cfg) noexcept;
  /// SimConfig::output_count().
  [[nodiscard]] std::size_t count() const noexcept { return count_; }
  /// SimConfig::output_time(k).
  [[nodiscard]] double time(std::size_t k) const noexcept {
    return k <= whole_ ? static_cast<double>(k) * interval_s_ : duration_s_;
  }

 private:
  std::size_t whole_ = 0;  ///< ⌊T/Δ⌋
  std::size_t count_ = 0;
  double interval_s_ = 0.0;
  double duration_s_ = 0.0;
};

/// ⌊a/b⌋ for a, b > 0, with a/b within 1e-9·max(1, a/b) of an integer taken as that integer
/// (so 0.003·13333 is not a whole interval short of 39.999). 0 for non-positive arguments.
[[nodiscard]] std::size_t floor_ratio(double a, double b) noexcept;

/// round(a/b) when a/b is within 1e-9·max(1, a/b) of a positive integer, else 0.
[[nodiscard]] std::size_t integer_ratio(double a, double b) noexcept;

}  // namespace ehs
