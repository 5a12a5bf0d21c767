#pragma once
/// \file Desired trajectories y_d(t). The paper needs y_d bounded up to its third derivative
/// (Section III), so every trajectory gives all four.

namespace ehs {

/// y_d and its first three time derivatives at one instant.
struct ReferenceSample {
  double y_m = 0.0;       ///< y_d [m]
  double dy_m_s = 0.0;    ///< ẏ_d [m/s]
  double ddy_m_s2 = 0.0;  ///< ÿ_d [m/s²]
  double dddy_m_s3 = 0.0; ///< y_d⁽³⁾ [m/s³]
};

/// A desired position trajectory. Implementations are immutable after construction, so one
/// trajectory may be shared by many simulations running at once.
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// y_d(t) with its derivatives. Must be noexcept and allocation-free: it runs per stage.
  [[nodiscard]] virtual ReferenceSample sample(double t_s) const noexcept = 0;

 protected:
  Trajectory() = default;
  Trajectory(const Trajectory&) = default;
  Trajectory& operator=(const Trajectory&) = default;
};

}  // namespace ehs
