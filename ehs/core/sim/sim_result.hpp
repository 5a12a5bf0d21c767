#pragma once
/// \file How a simulation ended, as every loop reports it.

#include <cstddef>

#include "ehs/core/model/actuator.hpp"

namespace ehs {

enum class SimStatus {
  ok,        ///< Reached the horizon.
  diverged,  ///< A state became non-finite or |y| exceeded the divergence limit.
  /// A reference sample or a signal of the controller (u, or one it records) is not finite,
  /// or a sampled controller's update() faulted: the run stops there (SimResult says which).
  fault,
  /// An adaptive integrator could not meet rel_tol at its smallest step dt_s, took the steps
  /// there anyway, and the run left the finite numbers (or the divergence limit) because of
  /// them: the integrator failed, not the loop (rk4 at the same dt may run fine).
  unresolved,
};

/// The steps an adaptive method takes at its floor dt with the error estimate above the
/// tolerance may add up, in y, to this many times the tolerance in y (rel_tol × 1 cm) before the
/// run counts as resolved only to dt_s: about 0.1 µm at the default rel_tol, where the window
/// error of the paper's run is 1 µm off or less; at dt_s = 5e-5 s they add up to 1.6 µm and the
/// error is 12 µm off.
inline constexpr double kFloorErrorFactor = 10.0;

struct SimResult {
  SimStatus status = SimStatus::ok;
  double t_end_s = 0.0;         ///< Time of the last reported sample [s].
  std::size_t steps = 0;        ///< Integration steps taken (accepted).
  std::size_t rejected_steps = 0;  ///< Embedded pairs: steps rejected by the error control.
  /// Adaptive methods: steps accepted at the floor dt although their error estimate was above
  /// the tolerance (the loop takes them whatever the estimate says).
  std::size_t floor_steps = 0;
  /// The error estimates in y of those steps, added up [m]: what the floor dt may have cost y.
  double floor_error_y_m = 0.0;
  /// What they may add up to: kFloorErrorFactor × the tolerance in y [m] (0 for fixed steps).
  double floor_error_limit_y_m = 0.0;

  /// The floor steps cost y more than the tolerance allows: the run is resolved only to dt_s.
  [[nodiscard]] bool floor_limited() const noexcept {
    return floor_error_limit_y_m > 0.0 && floor_error_y_m > floor_error_limit_y_m;
  }
  State final_state{};          ///< y, ẏ, p_L at t_end (for a diverged run: the offending state).
  /// fault: the signal that was not finite ("u", "y_d", "dy_d/dt", "w_hat", ...); else null.
  const char* fault_signal = nullptr;
};

}  // namespace ehs
