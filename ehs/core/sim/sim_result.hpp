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
};

struct SimResult {
  SimStatus status = SimStatus::ok;
  double t_end_s = 0.0;         ///< Time of the last reported sample [s].
  std::size_t steps = 0;        ///< Integration steps taken (accepted).
  std::size_t rejected_steps = 0;  ///< Embedded pairs: steps rejected by the error control.
  State final_state{};          ///< y, ẏ, p_L at t_end (for a diverged run: the offending state).
  /// fault: the signal that was not finite ("u", "y_d", "dy_d/dt", "w_hat", ...); else null.
  const char* fault_signal = nullptr;
};

}  // namespace ehs
