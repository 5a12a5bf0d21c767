#pragma once
/// \file Desired trajectories y_d(t). The paper needs y_d bounded up to its third derivative
/// (Section III), so every trajectory gives all four.

#include <concepts>

namespace ehs {

/// y_d and its first three time derivatives at one instant.
struct ReferenceSample {
  double y_m = 0.0;       ///< y_d [m]
  double dy_m_s = 0.0;    ///< ẏ_d [m/s]
  double ddy_m_s2 = 0.0;  ///< ÿ_d [m/s²]
  double dddy_m_s3 = 0.0; ///< y_d⁽³⁾ [m/s³]
};

/// One point-to-point move of a trajectory made of moves (step, scurve): it starts at
/// t_start_s, from from_m, and is commanded to end at to_m. The step-response metrics
/// (ehs/core/analysis/step_metrics.hpp) are taken per move.
struct Move {
  double t_start_s = 0.0;  ///< When the move starts [s].
  double from_m = 0.0;     ///< Position before it [m].
  double to_m = 0.0;       ///< Position it commands [m].
};

/// A desired position trajectory: `sample(t)`, y_d(t) with its derivatives, noexcept and
/// allocation-free (it runs at every integrator stage). Implementations are immutable after
/// construction, so one trajectory may be shared by many simulations running at once. The
/// loops take the concrete type (a template parameter), so the call inlines.
template <class T>
concept Trajectory = requires(const T& r, double t_s) {
  { r.sample(t_s) } noexcept -> std::same_as<ReferenceSample>;
};

}  // namespace ehs
