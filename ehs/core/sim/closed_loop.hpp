#pragma once
/// \file The closed loop: plant + controller + reference, in the two modes of sim_config.hpp.
///
/// Continuous mode (the paper's). The augmented state X = [y, ẏ, p_L, x_c] (x_c: the
/// controller's states, ŵ for the paper's controller) obeys
///   Ẋ = [ plant(x, u(x, x_c, t)),  ẋ_c(x, x_c, t) ],
/// which is integrated by Boost.Odeint's classical RK4 with fixed dt; the controller is
/// evaluated at every stage. The first stage k1 = f(X_n, t_n) is computed by the loop and
/// also gives the sample reported for t_n, so recording costs no extra evaluation. After
/// each step the controller's projection is applied to x_c.
///
/// Sampled-data mode. At t_k = k·T_s the controller's update() reads x(t_k) and returns u_k,
/// held constant (ZOH) while the plant alone is integrated by RK4 sub-steps of dt over
/// [t_k, t_k + T_s). Samples between updates carry the held u and the controller's last
/// internal signals, with e and y_d evaluated at the sample's own time.
///
/// Both loops call `observer(const Sample&)` at every step n = 0 … N and allocate nothing.

#include <array>
#include <cmath>
#include <cstddef>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/sim/recorder.hpp"
#include "ehs/core/sim/sim_config.hpp"

namespace ehs {

enum class SimStatus {
  ok,        ///< Reached the horizon.
  diverged,  ///< A state became non-finite or |y| exceeded the divergence limit.
};

struct SimResult {
  SimStatus status = SimStatus::ok;
  double t_end_s = 0.0;         ///< Time of the last reported sample [s].
  std::size_t steps = 0;        ///< Integration steps taken.
  State final_state{};          ///< State at t_end (for a diverged run: the offending state).
};

namespace detail {

inline bool state_ok(const State& x, double y_limit_m) noexcept {
  return std::isfinite(x.y_m) && std::isfinite(x.v_m_s) && std::isfinite(x.p_L_pa) &&
         std::abs(x.y_m) <= y_limit_m;
}

/// Starts the sample of step n at t = n·dt (t is never accumulated, so it carries no
/// round-off drift). Returns false, with `res` marked diverged at this step, when the
/// state is unusable.
inline bool begin_step(Sample& smp, SimResult& res, std::size_t n, double dt, const State& x,
                       const SimConfig& cfg) noexcept {
  smp.step = n;
  smp.t_s = static_cast<double>(n) * dt;
  smp.x = x;
  if (state_ok(x, cfg.divergence_position_m)) return true;
  res.status = SimStatus::diverged;
  res.t_end_s = smp.t_s;
  res.final_state = x;
  return false;
}

/// Closes a run that reached the horizon: its end is the last sample reported.
inline SimResult& end_run(SimResult& res, const Sample& last) noexcept {
  res.t_end_s = last.t_s;
  res.final_state = last.x;
  return res;
}

/// Fills the saturation fields of a sample from its commanded u.
inline void finish_sample(Sample& smp, const SpoolLimits& lim) noexcept {
  smp.u_sat_m = sat(smp.signals.u_m, lim);
  smp.saturated = smp.u_sat_m != smp.signals.u_m;
}

/// Right-hand side of the augmented continuous-time system.
template <class Controller, class Traj>
struct AugmentedSystem {
  static constexpr std::size_t kN = 3 + Controller::kNumStates;
  using X = std::array<double, kN>;

  const Actuator* plant;
  const Controller* controller;
  const Traj* reference;

  /// Ẋ = f(X, t); also fills the signals and reference used (for stage 1's sample).
  void eval(const X& x, X& dxdt, double t, ControlSignals& sig, ReferenceSample& ref) const noexcept {
    const State s{x[0], x[1], x[2]};
    typename Controller::StateVector xc;
    for (std::size_t i = 0; i < Controller::kNumStates; ++i) xc[i] = x[3 + i];
    typename Controller::StateVector dxc{};
    ref = reference->sample(t);
    controller->evaluate(measure(s), ref, xc, dxc, sig);
    StateDerivative d;
    plant->derivatives(s, sig.u_m, d);
    dxdt[0] = d.dy_m_s;
    dxdt[1] = d.dv_m_s2;
    dxdt[2] = d.dp_L_pa_s;
    for (std::size_t i = 0; i < Controller::kNumStates; ++i) dxdt[3 + i] = dxc[i];
  }

  /// The signature Boost.Odeint expects of a system.
  void operator()(const X& x, X& dxdt, double t) const noexcept {
    ControlSignals sig;
    ReferenceSample ref;
    eval(x, dxdt, t, sig, ref);
  }
};

}  // namespace detail

/// Continuous ("paper") mode. `reference` is any type with
/// `ReferenceSample sample(double) const noexcept`; pass the concrete type so the call inlines.
template <ContinuousController Controller, class Traj, class Observer>
SimResult simulate_continuous(const Actuator& plant, const Controller& controller,
                              const Traj& reference, const SimConfig& cfg, Observer&& observer) {
  using Sys = detail::AugmentedSystem<Controller, Traj>;
  using X = typename Sys::X;
  const Sys sys{&plant, &controller, &reference};
  boost::numeric::odeint::runge_kutta4<X> stepper;

  X x{};
  x[0] = cfg.initial_state.y_m;
  x[1] = cfg.initial_state.v_m_s;
  x[2] = cfg.initial_state.p_L_pa;
  const auto xc0 = controller.initial_state();
  for (std::size_t i = 0; i < Controller::kNumStates; ++i) x[3 + i] = xc0[i];

  const std::size_t n_steps = cfg.num_steps();
  const double dt = cfg.dt_s;
  const auto& lim = plant.params().spool;
  SimResult res;
  X k1{};
  Sample smp;
  for (std::size_t n = 0;; ++n) {
    if (!detail::begin_step(smp, res, n, dt, State{x[0], x[1], x[2]}, cfg)) return res;
    const double t = smp.t_s;
    sys.eval(x, k1, t, smp.signals, smp.ref);
    detail::finish_sample(smp, lim);
    smp.w_hat = Controller::kNumStates > 0 ? x[3] : 0.0;
    observer(static_cast<const Sample&>(smp));
    if (n == n_steps) break;
    stepper.do_step(sys, x, k1, t, dt);
    typename Controller::StateVector xc;
    for (std::size_t i = 0; i < Controller::kNumStates; ++i) xc[i] = x[3 + i];
    xc = controller.project(xc);
    for (std::size_t i = 0; i < Controller::kNumStates; ++i) x[3 + i] = xc[i];
    ++res.steps;
  }
  return detail::end_run(res, smp);
}

/// Sampled-data mode. `controller` is stateful (its update() runs every T_s); it is reset
/// first. Works with any controller offering update(), reset(), signals() and w_hat().
template <class Controller, class Traj, class Observer>
SimResult simulate_sampled(const Actuator& plant, Controller& controller, const Traj& reference,
                           const SimConfig& cfg, Observer&& observer) {
  using X = std::array<double, 3>;
  controller.reset();
  double u_held = 0.0;
  const auto rhs = [&plant, &u_held](const X& x, X& dxdt, double /*t*/) noexcept {
    StateDerivative d;
    plant.derivatives(State{x[0], x[1], x[2]}, u_held, d);
    dxdt = {d.dy_m_s, d.dv_m_s2, d.dp_L_pa_s};
  };
  boost::numeric::odeint::runge_kutta4<X> stepper;

  X x{cfg.initial_state.y_m, cfg.initial_state.v_m_s, cfg.initial_state.p_L_pa};
  const std::size_t n_steps = cfg.num_steps();
  const std::size_t m = cfg.substeps();
  const double dt = cfg.dt_s;
  const double ts = static_cast<double>(m) * dt;
  const auto& lim = plant.params().spool;
  SimResult res;
  Sample smp;
  for (std::size_t n = 0;; ++n) {
    if (!detail::begin_step(smp, res, n, dt, State{x[0], x[1], x[2]}, cfg)) return res;
    const double t = smp.t_s;
    smp.ref = reference.sample(t);
    if (n % m == 0) {
      smp.w_hat = controller.w_hat();  // ŵ(t_k) used by this update
      u_held = controller.update(measure(smp.x), smp.ref, ts);
      smp.signals = controller.signals();
    }
    smp.signals.e_m = smp.ref.y_m - smp.x.y_m;
    smp.signals.u_m = u_held;
    detail::finish_sample(smp, lim);
    observer(static_cast<const Sample&>(smp));
    if (n == n_steps) break;
    stepper.do_step(rhs, x, t, dt);
    ++res.steps;
  }
  return detail::end_run(res, smp);
}

}  // namespace ehs
