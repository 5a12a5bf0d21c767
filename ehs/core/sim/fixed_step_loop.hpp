#pragma once
/// \file Continuous ("paper") mode with Boost.Odeint's classical RK4 at a fixed dt: the
/// reference every fast path is measured against. The first stage k1 = f(X_n, t_n) is
/// computed by the loop and also gives the sample reported for t_n, so recording costs no
/// extra evaluation. After each step the controller's projection is applied to x_c.

#include <array>
#include <cstddef>
#include <string_view>
#include <utility>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/sim/augmented_system.hpp"
#include "ehs/core/sim/integrator.hpp"
#include "ehs/core/sim/loop_checks.hpp"

namespace ehs {

/// `observer(const Sample&)` sees every step n = 0 … N; `reference` is any Trajectory (pass the
/// concrete type, so the call inlines). Allocates nothing.
template <class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
SimResult simulate_continuous(const Plant& plant, const Controller& controller, const Traj& reference,
                              const SimConfig& cfg, Observer&& observer) {
  using Sys = detail::AugmentedSystem<Plant, Controller, Traj>;
  using X = typename Sys::X;
  const Sys sys{&plant, &controller, &reference};
  boost::numeric::odeint::runge_kutta4<X> stepper;

  X x = Sys::initial(plant.initial(cfg.initial_state), controller);

  const std::size_t n_steps = cfg.num_steps();
  const std::size_t stride = cfg.output_stride();
  const double dt = cfg.dt_s;
  const auto& lim = plant.params().spool;
  SimResult res;
  X k1{};
  Sample smp;
  for (std::size_t n = 0;; ++n) {
    if (!detail::begin_step(smp, res, n, dt, plant.outputs(Sys::plant_state(x)), cfg)) return res;
    smp.at_output = n % stride == 0 || n == n_steps;
    const double t = smp.t_s;
    sys.eval(x, k1, t, smp.signals, smp.ref);
    if (!detail::signals_ok(smp, res)) return res;
    detail::finish_sample(smp, lim);
    detail::plant_extras(smp, plant, Sys::plant_state(x));
    observer(static_cast<const Sample&>(smp));
    if (n == n_steps) break;
    stepper.do_step(sys, x, k1, t, dt);
    Sys::project(x, controller);
    ++res.steps;
  }
  return detail::end_run(res, smp);
}

/// rk4 in the integrator registry (integrator_registry.hpp): the loop above, every step dt.
/// The reference path, which "auto" never picks.
struct Rk4Integrator {
  static constexpr std::string_view kName = "rk4";
  static constexpr std::string_view kDescription =
      "fixed-step classical Runge-Kutta at dt_s (docs/design.md §6, the reference)";
  static constexpr StepPolicy kPolicy{.adaptive = false, .dense_output = false};
  static constexpr std::array<PlantKind, 0> kAutoFor{};

  template <class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
  static SimResult simulate(const Plant& plant, const Controller& controller, const Traj& reference,
                            const SimConfig& cfg, Observer&& observer) {
    return simulate_continuous(plant, controller, reference, cfg, std::forward<Observer>(observer));
  }
};

}  // namespace ehs
