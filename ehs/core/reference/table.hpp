#pragma once
/// \file A reference given as samples (t_k, y_k), read from a CSV file by ehs::io, and
/// interpolated as `reference.interpolation` says: pchip (the default, monotone, never past
/// the samples; ẏ_d continuous, ÿ_d stepping at the samples), cubic (the natural spline: ÿ_d
/// continuous, but samples of a 20 → 30 mm move (0, 20), (1, 20), (2, 30), (3, 30) mm give y_d
/// up to 31.3 mm and down to 18.7 mm) or linear (ẏ_d the slope, ÿ_d = y_d⁽³⁾ = 0); the
/// interpolants, their sources and their ends are math/sampled_curve.hpp's. Before t₀ and
/// after the last sample y_d holds the end value with zero derivatives. A scenario refuses a
/// table that does not cover its horizon (validate_horizon), so the hold is only ever sampled
/// outside the run.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/core/math/sampled_curve.hpp"
#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

struct TableParams {
  /// The CSV file as the scenario gives it (ehs::io resolves it and reads the samples);
  /// "" when the samples were not read from a file.
  std::string file;
  std::vector<double> t_s;  ///< Sample times [s], finite, strictly increasing; at least 2.
  std::vector<double> y_m;  ///< Positions [m], finite; as many as t_s.
  TableInterpolation interpolation = TableInterpolation::pchip;
  /// The 1-based line of each sample in the file it was read from, for messages; empty (or
  /// not one per sample): the messages count rows instead.
  std::vector<std::size_t> lines;
  /// Not a key: whose samples these are, for the messages.
  TableRole role{};

  /// The scenario keys, parameters.hpp. The samples are not keys: ehs::io reads them from `file`.
  template <class V>
  static void describe(V& v) {
    using P = TableParams;
    v.section("reference");
    v.text("file", "a CSV file of t [s], y_d [m] rows (csv)",
           "csv: the samples, relative to the scenario file (docs/scenarios.md, CSV references); they must cover "
           "[0, simulation.duration_s]; interpolation says how y_d runs between them.",
           &P::file);
    v.choice("interpolation",
             "csv: y_d between the samples. \"pchip\": monotone piecewise cubic Hermite (MATLAB's pchip), never past "
             "the samples, ẏ_d continuous, ÿ_d stepping at the samples; \"cubic\": natural cubic spline, ÿ_d "
             "continuous but it overshoots (a 20 → 30 mm move reaches 31.3 mm); \"linear\": straight lines, ẏ_d "
             "stepping at the samples, ÿ_d = 0.",
             {"pchip", "cubic", "linear"}, &P::interpolation, parse_table_interpolation);
  }

  /// Problems are reported as `reference.file = "FILE": line 7: ...` (with `file`; role.key
  /// in place of reference.file).
  void validate(check::Problems& problems) const;
  void validate() const;
  /// A valid table must also cover the horizon [0, duration_s]: its first time ≤ 0 and its
  /// last ≥ duration_s, each within 1e-9 duration_s, or y_d would be held where the user
  /// gave no samples.
  void validate_horizon(check::Problems& problems, double duration_s) const;
};

class TableTrajectory {
 public:
  static constexpr std::string_view kName = "csv";  ///< reference.type (registry.hpp)
  static constexpr std::string_view kDescription = "samples read from file";
  using Params = TableParams;

  explicit TableTrajectory(const TableParams& params);
  [[nodiscard]] ReferenceSample sample(double t_s) const noexcept {
    const CurvePoint c = curve_.sample(t_s);
    return {c.value, c.d1, c.d2, c.d3};
  }
  /// None: a table has no cycle of its own (0).
  [[nodiscard]] double cycle_s() const noexcept { return 0.0; }

 private:
  SampledCurve curve_;
};

}  // namespace ehs
