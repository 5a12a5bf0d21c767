#pragma once
/// \file The closed loop: plant + controller + reference, in the two modes of sim_config.hpp.
///
/// Continuous mode (the paper's): the augmented system (augmented_system.hpp) integrated by a
/// method of the integrator registry (integrator_registry.hpp): rk4 at a fixed dt
/// (fixed_step_loop.hpp, the reference), or an embedded method with error control
/// (embedded_loop.hpp): dopri5 and bs3 (explicit_pairs.hpp) and ros34pw2 (rosenbrock_step.hpp,
/// with bs3 at the floor step: floor_fallback.hpp), the fast paths. Sampled-data mode:
/// sampled_loop.hpp. Every loop calls `observer(const Sample&)` at every step and allocates
/// nothing.
///
/// A new method is its file (the step and its registry entry, as explicit_pairs.hpp) and one
/// line in integrator_registry.hpp; run.cpp dispatches on the registry. The functions below
/// name the registered methods for the tests and benchmarks that call one directly.

#include <utility>

#include "ehs/core/sim/integrator_registry.hpp"
#include "ehs/core/sim/sampled_loop.hpp"

namespace ehs {

/// Continuous mode, dopri5 (explicit_pairs.hpp, Dopri5Integrator).
template <class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
SimResult simulate_continuous_dopri5(const Plant& plant, const Controller& controller, const Traj& reference,
                                     const SimConfig& cfg, Observer&& observer) {
  return Dopri5Integrator::simulate(plant, controller, reference, cfg, std::forward<Observer>(observer));
}

/// Continuous mode, bs3 (explicit_pairs.hpp, Bs3Integrator).
template <class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
SimResult simulate_continuous_bs3(const Plant& plant, const Controller& controller, const Traj& reference,
                                  const SimConfig& cfg, Observer&& observer) {
  return Bs3Integrator::simulate(plant, controller, reference, cfg, std::forward<Observer>(observer));
}

/// Continuous mode, ros34pw2 (rosenbrock_step.hpp, Ros34pw2Integrator).
template <class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
SimResult simulate_continuous_ros34pw2(const Plant& plant, const Controller& controller, const Traj& reference,
                                       const SimConfig& cfg, Observer&& observer) {
  return Ros34pw2Integrator::simulate(plant, controller, reference, cfg, std::forward<Observer>(observer));
}

}  // namespace ehs
