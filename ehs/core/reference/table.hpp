#pragma once
/// \file A reference given as samples (t_k, y_k), read from a CSV file by ehs::io, and
/// interpolated by a natural cubic spline (de Boor, "A Practical Guide to Splines", ch. IV):
/// y_d, ẏ_d and ÿ_d are continuous, y_d⁽³⁾ is constant on each interval (it steps at the
/// samples, and stays bounded, as Section III asks). Before t₀ and after the last sample y_d
/// holds the end value with zero derivatives; a table that does not start or end at rest gets
/// a velocity step there, so give it one that does.

#include <cstddef>
#include <string_view>
#include <vector>

#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

struct TableParams {
  std::vector<double> t_s;  ///< Sample times [s], finite, strictly increasing; at least 2.
  std::vector<double> y_m;  ///< Positions [m], finite; as many as t_s.
  /// The 1-based line of each sample in the file it was read from, for messages; empty (or
  /// not one per sample): the messages count rows instead.
  std::vector<std::size_t> lines;

  /// Problems are reported as `reference.file = "FILE": line 7: ...`; `file` is the path the
  /// samples were read from ("" when they were not).
  void validate(check::Problems& problems, std::string_view file = {}) const;
  void validate() const;
  /// A valid table must also cover the horizon [0, duration_s]: its first time ≤ 0 and its
  /// last ≥ duration_s, each within 1e-9 duration_s, or y_d would be held where the user
  /// gave no samples.
  void validate_horizon(check::Problems& problems, std::string_view file, double duration_s) const;
};

class TableTrajectory final : public Trajectory {
 public:
  explicit TableTrajectory(const TableParams& params);
  [[nodiscard]] ReferenceSample sample(double t_s) const noexcept override;

 private:
  TableParams p_;
  std::vector<double> m_;  // second derivatives at the samples (natural: 0 at both ends)
};

}  // namespace ehs
