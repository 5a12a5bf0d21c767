#pragma once
/// \file A quantity given as samples (t_k, v_k) and interpolated between them: a csv
/// reference's y_d (reference/table.hpp) and a csv load's F_L (model/load.hpp). Three ways
/// (TableInterpolation, `reference.interpolation`, `load.interpolation`):
///  - pchip (the default): monotone piecewise cubic Hermite interpolation (Fritsch and
///    Carlson, SIAM J. Numer. Anal. 17(2), 1980) with the slopes of Fritsch and Butland
///    (SIAM J. Sci. Stat. Comput. 5(2), 1984), as MATLAB's pchip and SciPy's
///    PchipInterpolator compute them: at an interior sample the weighted harmonic mean of the
///    two neighbouring secant slopes δ, or 0 where they differ in sign or one is 0; at each end
///    the three-point one-sided formula, set to 0 where its sign is not that of δ, and to 3δ
///    where δ changes sign and it is larger. It never overshoots: between two samples v stays
///    between them, so a monotone stretch of samples gives a monotone v. v and v̇ are
///    continuous, v̈ is not: a sample's v̈ and v⁽³⁾ are those of the cubic of its interval
///    (piecewise; v̈ steps at the samples, so v⁽³⁾ is bounded only between them).
///  - cubic: the natural cubic spline (de Boor, "A Practical Guide to Splines", ch. IV):
///    v, v̇ and v̈ are continuous, v⁽³⁾ is constant on each interval (it steps at the
///    samples, and stays bounded, as Section III asks). It overshoots: samples of a 20 → 30 mm
///    move (0, 20), (1, 20), (2, 30), (3, 30) mm give v up to 31.3 mm and down to 18.7 mm.
///  - linear: straight lines between the samples; v̇ is the slope (it steps at the samples),
///    v̈ = v⁽³⁾ = 0.
/// At t₀ and at the last sample v and its derivatives are those of the end pieces; before
/// t₀ and after the last sample v holds the end value with zero derivatives. A scenario
/// refuses a table that does not cover its horizon (validate_samples_horizon), so the hold is
/// only ever sampled outside the run.

#include <cstddef>
#include <string_view>
#include <vector>

#include "ehs/core/validation.hpp"

namespace ehs {

enum class TableInterpolation { pchip, cubic, linear };

[[nodiscard]] std::string_view to_string(TableInterpolation interpolation) noexcept;
/// The inverse of to_string(); throws std::invalid_argument listing the names.
[[nodiscard]] TableInterpolation parse_table_interpolation(std::string_view name);

/// Whose samples a table holds, for its messages: a reference's (y_d, reference.file) or a
/// load's (F_L, load.file).
struct TableRole {
  std::string_view key = "reference.file";  ///< The scenario key its problems are reported under.
  std::string_view value = "y_d";           ///< The second column's name.
  std::string_view table = "a reference table";
};

/// The samples' problems, reported as `KEY = "FILE": line 7: ...` (role.key; "(samples)" in
/// place of the file when `file` is empty; "row 3" when `lines` is not one per sample): at
/// least 2 samples, as many values as times, times finite and strictly increasing, values
/// finite. None at all (and no file): "SECTION.type = "csv" needs the CSV file of t, VALUE".
void validate_samples(check::Problems& problems, const TableRole& role, std::string_view file,
                      const std::vector<double>& t_s, const std::vector<double>& values,
                      const std::vector<std::size_t>& lines);

/// Valid samples must also cover the horizon [0, duration_s]: the first time ≤ 0 and the last
/// ≥ duration_s, each within 1e-9 duration_s, or the value would be held where the user gave
/// no samples.
void validate_samples_horizon(check::Problems& problems, const TableRole& role, std::string_view file,
                              const std::vector<double>& t_s, const std::vector<std::size_t>& lines,
                              double duration_s);

/// The value and its first three derivatives with respect to time at one instant.
struct CurvePoint {
  double value = 0.0;
  double d1 = 0.0;
  double d2 = 0.0;
  double d3 = 0.0;
};

class SampledCurve {
 public:
  /// Takes valid samples (validate_samples); throws ValidationError otherwise.
  SampledCurve(std::vector<double> t_s, std::vector<double> values, TableInterpolation interpolation,
               const TableRole& role = {});
  [[nodiscard]] CurvePoint sample(double t_s) const noexcept;
  [[nodiscard]] const std::vector<double>& times() const noexcept { return t_; }
  [[nodiscard]] const std::vector<double>& values() const noexcept { return v_; }
  [[nodiscard]] TableInterpolation interpolation() const noexcept { return interpolation_; }

 private:
  std::vector<double> t_;
  std::vector<double> v_;
  TableInterpolation interpolation_;
  std::vector<double> m_;  // cubic: the second derivatives at the samples (natural: 0 at both ends)
  std::vector<double> d_;  // pchip: the first derivatives at the samples
};

}  // namespace ehs
