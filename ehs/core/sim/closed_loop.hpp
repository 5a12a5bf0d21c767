#pragma once
/// \file The closed loop: plant + controller + reference, in the two modes of sim_config.hpp.
///
/// Continuous mode (the paper's): the augmented system (augmented_system.hpp) integrated by
/// rk4 at a fixed dt (fixed_step_loop.hpp, the reference), or by an embedded method with
/// error control (embedded_loop.hpp): dopri5 and bs3 (explicit_pairs.hpp) and ros34pw2
/// (rosenbrock_step.hpp, with bs3 at the floor step: floor_fallback.hpp), the fast paths.
/// Sampled-data mode: sampled_loop.hpp. Every loop calls `observer(const Sample&)` at every
/// step and allocates nothing.
///
/// A new embedded method is one file with its step (explicit_pairs.hpp says what a step
/// offers), a line below and a name in sim_config.hpp's Integrator.

#include <cstddef>
#include <utility>

#include "ehs/core/sim/embedded_loop.hpp"
#include "ehs/core/sim/explicit_pairs.hpp"
#include "ehs/core/sim/fixed_step_loop.hpp"
#include "ehs/core/sim/floor_fallback.hpp"
#include "ehs/core/sim/rosenbrock_step.hpp"
#include "ehs/core/sim/sampled_loop.hpp"
#include "ehs/core/sim/sliding_system.hpp"

namespace ehs {

namespace detail {
/// ros34pw2 as the loop runs it: bs3 for the forced floor steps, a Rosenbrock probe every 21st.
template <std::size_t N>
using Ros34pw2Method = FloorFallback<Ros34pw2Step<N>, Bs3Step<N>, 20>;
/// ros34pw2 on a relay law's sliding system (sliding_system.hpp): the Rosenbrock step at the
/// floor too (bs3 there would chatter at the loop's fast poles: 202 044 steps against 45 541
/// on the paper run), bs3 only for a singular W.
template <std::size_t N>
using Ros34pw2SlidingMethod = FloorFallback<Ros34pw2Step<N>, Bs3Step<N>, 0>;
}  // namespace detail

/// Continuous mode, Dormand-Prince 5(4) with error control (PI rule β = 0.04): 6 evaluations
/// per step.
template <class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
SimResult simulate_continuous_dopri5(const Plant& plant, const Controller& controller, const Traj& reference,
                                     const SimConfig& cfg, Observer&& observer) {
  return detail::simulate_continuous_embedded<detail::Dopri5Step>(plant, controller, reference, cfg,
                                                                  std::forward<Observer>(observer));
}

/// Continuous mode, Bogacki-Shampine 3(2) with error control (β = 0.15): 3 evaluations per
/// step. Where the paper run spends its steps, near the floor and limited by the stability of
/// the loop's fast poles rather than by accuracy (docs/performance.md), a cheaper step of
/// about the same size is what pays.
template <class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
SimResult simulate_continuous_bs3(const Plant& plant, const Controller& controller, const Traj& reference,
                                  const SimConfig& cfg, Observer&& observer) {
  return detail::simulate_continuous_embedded<detail::Bs3Step>(plant, controller, reference, cfg,
                                                               std::forward<Observer>(observer));
}

/// Continuous mode, the Rosenbrock-W method ROS34PW2 with error control (β = 0.04): the
/// fastest path on the paper's stiff loop. Each step costs N + 1 evaluations for the Jacobian
/// and the time derivative, 3 for the stages and 1 at the new point (9 for the paper's loop),
/// but it is not held to the fast poles' few 1e-5 s, and it steps across output times (dense
/// output, embedded_loop.hpp). A relay law (eq. 25) on the paper's plant has its relay
/// integrated by its equivalent control (sliding_system.hpp); every other loop is integrated
/// as it is.
template <class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
SimResult simulate_continuous_ros34pw2(const Plant& plant, const Controller& controller, const Traj& reference,
                                       const SimConfig& cfg, Observer&& observer) {
  if constexpr (RelayLaw<Controller> && SpoolDrivesLoadPressure<Plant>) {
    return detail::simulate_continuous_embedded<detail::Ros34pw2SlidingMethod, detail::SlidingSystem>(
        plant, controller, reference, cfg, std::forward<Observer>(observer));
  } else {
    return detail::simulate_continuous_embedded<detail::Ros34pw2Method>(plant, controller, reference, cfg,
                                                                        std::forward<Observer>(observer));
  }
}

}  // namespace ehs
