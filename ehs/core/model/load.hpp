#pragma once
/// \file The external load F_L(t) of eq. (1): the plant's constant plant.load_force_n plus a
/// profile in time, which the controllers do not know (they see F_L only as the nominal
/// constant, if at all).
///   constant:  F_L(t) = F₀
///   step:      F_L(t) = F₀ + ΔF·[t ≥ t_step]
///   sinusoid:  F_L(t) = F₀ + F_a sin(2π f t)
///   csv:       F_L(t) = F₀ + ΔF(t), ΔF interpolated between samples (t_k, ΔF_k) as a csv
///              reference's y_d is (math/sampled_curve.hpp: pchip, cubic or linear), and
///              held at the end values outside them; a scenario's samples must cover its
///              horizon.

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/core/math/sampled_curve.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

enum class LoadType { constant, step, sinusoid, csv };

[[nodiscard]] std::string_view to_string(LoadType type) noexcept;
/// "constant", "step", "sinusoid" or "csv"; throws std::invalid_argument listing them.
[[nodiscard]] LoadType parse_load_type(std::string_view name);

/// The messages of a load table's samples name load.file and F_L.
inline constexpr TableRole kLoadTableRole{"load.file", "F_L", "a load table"};

struct LoadProfile {
  LoadType type = LoadType::constant;
  double step_n = 0.0;         ///< ΔF [N], finite (step).
  double step_time_s = 0.0;    ///< t_step [s], ≥ 0 (step).
  double amplitude_n = 0.0;    ///< F_a [N], finite (sinusoid).
  double frequency_hz = 0.0;   ///< f [Hz], ≥ 0 (sinusoid).
  /// csv: the CSV file of t [s], ΔF [N] rows as the scenario gives it (ehs::io resolves it and
  /// reads it into `table`); "" when the samples were given as arrays.
  std::string file{};
  /// csv: how ΔF runs between the samples.
  TableInterpolation interpolation = TableInterpolation::pchip;
  /// csv: the samples ΔF(t_k) [N] with their interpolant, built by set_table(); shared, so
  /// that copies of a scenario (one per Monte Carlo run) share one table.
  struct Table {
    SampledCurve curve;
    std::vector<std::size_t> lines;  ///< The 1-based line of each sample in `file`, for messages.
  };
  std::shared_ptr<const Table> table{};

  /// Makes this a csv load of the samples (t_s [s], force_n [N]), interpolated as this
  /// profile's `interpolation` says; `lines`: their lines in `file`, or empty. Throws
  /// check::ValidationError (a std::invalid_argument) with their problems, under load.file.
  void set_table(std::vector<double> t_s, std::vector<double> force_n, std::vector<std::size_t> lines = {});

  /// F_L(t) for the constant part F₀ [N].
  [[nodiscard]] double force_n(double t_s, double constant_n) const noexcept {
    switch (type) {
      case LoadType::constant: return constant_n;
      case LoadType::step: return t_s >= step_time_s ? constant_n + step_n : constant_n;
      case LoadType::sinusoid:
        return constant_n + amplitude_n * std::sin(2.0 * std::numbers::pi * frequency_hz * t_s);
      case LoadType::csv: return table ? constant_n + table->curve.sample(t_s).value : constant_n;
    }
    return constant_n;
  }

  /// The values; a csv load also needs its table, built with this profile's interpolation.
  void validate(check::Problems& problems) const;
  void validate() const;
  /// A csv load's samples must cover [0, duration_s], as a csv reference's must.
  void validate_horizon(check::Problems& problems, double duration_s) const;
};

}  // namespace ehs
