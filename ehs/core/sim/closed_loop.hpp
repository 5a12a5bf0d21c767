#pragma once
/// \file The closed loop: plant + controller + reference, in the two modes of sim_config.hpp.
///
/// Continuous mode (the paper's). The augmented state X = [y, ẏ, p_L, x_c] (x_c: the
/// controller's states, ŵ for the paper's controller) obeys
///   Ẋ = [ plant(x, u(x, x_c, t)),  ẋ_c(x, x_c, t) ],
/// which is integrated by Boost.Odeint's classical RK4 with fixed dt (the reference), or by
/// an embedded pair with error control (dopri5, bs3, ros34pw2: the fast paths); the controller is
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
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string_view>
#include <utility>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/sim/explicit_pairs.hpp"
#include "ehs/core/sim/recorder.hpp"
#include "ehs/core/sim/rosenbrock_step.hpp"
#include "ehs/core/sim/sensor.hpp"
#include "ehs/core/sim/sim_config.hpp"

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
  std::size_t rejected_steps = 0;  ///< dopri5: steps rejected by the error control.
  State final_state{};          ///< State at t_end (for a diverged run: the offending state).
  /// fault: the signal that was not finite ("u", "y_d", "dy_d/dt", "w_hat", ...); else null.
  const char* fault_signal = nullptr;
};

namespace detail {

inline bool state_ok(const State& x, double y_limit_m) noexcept {
  return std::isfinite(x.y_m) && std::isfinite(x.v_m_s) && std::isfinite(x.p_L_pa) &&
         std::abs(x.y_m) <= y_limit_m;
}

/// The first signal of a sample, reference included, that is not finite (nullptr: none).
/// A law that saw non-finite inputs says so by measurement_ok; with a finite state that can
/// only be the reference or the controller's own states.
inline const char* non_finite_signal(const Sample& smp) noexcept {
  const ReferenceSample& r = smp.ref;
  if (!std::isfinite(r.y_m)) return "y_d";
  if (!std::isfinite(r.dy_m_s)) return "dy_d/dt";
  if (!std::isfinite(r.ddy_m_s2)) return "d2y_d/dt2";
  if (!std::isfinite(r.dddy_m_s3)) return "d3y_d/dt3";
  const ControlSignals& c = smp.signals;
  if (!c.measurement_ok) return "the controller's states";
  if (!std::isfinite(c.u_m)) return "u";
  if (!std::isfinite(c.e_m)) return "e";
  if (!std::isfinite(c.r_m_s)) return "r";
  if (!std::isfinite(c.p_Ld_pa)) return "p_Ld";
  if (!std::isfinite(c.z_pa)) return "z";
  if (!std::isfinite(c.v)) return "v";
  if (!std::isfinite(c.theta_z0)) return "theta_z0";
  if (!std::isfinite(c.sigma)) return "sigma";
  if (!std::isfinite(c.delta_hat)) return "delta_hat";
  if (!std::isfinite(c.w_hat)) return "w_hat";
  return nullptr;
}

/// Marks `res` as a fault at the sample's time when one of its signals is not finite.
inline bool signals_ok(const Sample& smp, SimResult& res) noexcept {
  const char* bad = non_finite_signal(smp);
  if (bad == nullptr) return true;
  res.status = SimStatus::fault;
  res.fault_signal = bad;
  res.t_end_s = smp.t_s;
  res.final_state = smp.x;
  return false;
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
    ref = reference->sample(t);
    eval_with(x, dxdt, t, ref, sig);
  }

  /// Ẋ = f(X, t) with the reference sample at t already taken (stages that share a time).
  void eval_with(const X& x, X& dxdt, double t, const ReferenceSample& ref, ControlSignals& sig) const noexcept {
    const State s{x[0], x[1], x[2]};
    typename Controller::StateVector xc;
    for (std::size_t i = 0; i < Controller::kNumStates; ++i) xc[i] = x[3 + i];
    typename Controller::StateVector dxc{};
    controller->evaluate(measure(s), ref, xc, dxc, sig);
    StateDerivative d;
    plant->derivatives(t, s, sig.u_m, d);
    dxdt[0] = d.dy_m_s;
    dxdt[1] = d.dv_m_s2;
    dxdt[2] = d.dp_L_pa_s;
    for (std::size_t i = 0; i < Controller::kNumStates; ++i) dxdt[3 + i] = dxc[i];
  }

  /// X(0): the plant's initial state and the controller's initial states.
  static X initial(const State& x0, const Controller& c) noexcept {
    X x{};
    x[0] = x0.y_m;
    x[1] = x0.v_m_s;
    x[2] = x0.p_L_pa;
    const auto xc0 = c.initial_state();
    for (std::size_t i = 0; i < Controller::kNumStates; ++i) x[3 + i] = xc0[i];
    return x;
  }

  /// Applies the controller's projection to the controller part of X, after a step.
  static void project(X& x, const Controller& c) noexcept {
    typename Controller::StateVector xc;
    for (std::size_t i = 0; i < Controller::kNumStates; ++i) xc[i] = x[3 + i];
    xc = c.project(xc);
    for (std::size_t i = 0; i < Controller::kNumStates; ++i) x[3 + i] = xc[i];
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

  X x = Sys::initial(cfg.initial_state, controller);

  const std::size_t n_steps = cfg.num_steps();
  const std::size_t stride = cfg.output_stride();
  const double dt = cfg.dt_s;
  const auto& lim = plant.params().spool;
  SimResult res;
  X k1{};
  Sample smp;
  for (std::size_t n = 0;; ++n) {
    if (!detail::begin_step(smp, res, n, dt, State{x[0], x[1], x[2]}, cfg)) return res;
    smp.at_output = n % stride == 0 || n == n_steps;
    const double t = smp.t_s;
    sys.eval(x, k1, t, smp.signals, smp.ref);
    if (!detail::signals_ok(smp, res)) return res;
    detail::finish_sample(smp, lim);
    smp.w_hat = smp.signals.w_hat;
    observer(static_cast<const Sample&>(smp));
    if (n == n_steps) break;
    stepper.do_step(sys, x, k1, t, dt);
    Sys::project(x, controller);
    ++res.steps;
  }
  return detail::end_run(res, smp);
}

namespace detail {

/// Continuous mode with an embedded pair `Step` (Dopri5Step, Bs3Step, Ros34pw2Step): the loop
/// that the fast paths share (error control, PI step rule, the floor, output landing).
template <template <std::size_t> class Step, ContinuousController Controller, class Traj, class Observer>
SimResult simulate_continuous_embedded(const Actuator& plant, const Controller& controller,
                                       const Traj& reference, const SimConfig& cfg, Observer&& observer) {
  using Sys = AugmentedSystem<Controller, Traj>;
  using X = typename Sys::X;
  constexpr std::size_t kN = Sys::kN;
  using Method = Step<kN>;
  const Sys sys{&plant, &controller, &reference};

  // Each state's scale: y 0.01 m, ẏ 0.01 m/s, p_L 1e5 Pa, the controller's states 1.
  X scale{};
  scale[0] = 0.01;
  scale[1] = 0.01;
  scale[2] = 1e5;
  for (std::size_t i = 3; i < kN; ++i) scale[i] = 1.0;
  X atol{};
  for (std::size_t i = 0; i < kN; ++i) atol[i] = scale[i] * cfg.rel_tol;

  X x = Sys::initial(cfg.initial_state, controller);

  const std::size_t n_out = cfg.output_count();
  const auto& lim = plant.params().spool;
  SimResult res;
  Sample smp;
  Method method;
  method.start(scale);
  X k1{}, k_new{}, xn{}, err_vec{};
  double t = 0.0;
  const double h_floor = cfg.dt_s;
  double h = cfg.dt_s;
  std::size_t out_index = 0;  // the last output time reached is out_index·Δ
  bool at_output = true;
  // PI step control (Hairer, Nørsett & Wanner, Sec. II.4, and their DOPRI5 code): the
  // previous error damps the step's swings, and no step grows right after a rejection.
  // Against the plain h·err^(−1/5) rule it cut dopri5's rejected steps on the paper run from
  // 142 022 to about 46 000 and its stage evaluations by 12 %.
  constexpr double kPiBeta = Method::kPiBeta;
  constexpr double kPiAlpha = 1.0 / Method::kErrorOrder - 0.75 * kPiBeta;
  double log_err_prev = std::log(1e-4);
  bool rejected_last = false;
  sys.eval(x, k1, t, smp.signals, smp.ref);
  for (std::size_t n = 0;; ++n) {
    // Report the state at t (its signals were computed as k1, or as the FSAL stage).
    smp.step = n;
    smp.t_s = t;
    smp.x = State{x[0], x[1], x[2]};
    if (!state_ok(smp.x, cfg.divergence_position_m)) {
      res.status = SimStatus::diverged;
      res.t_end_s = t;
      res.final_state = smp.x;
      return res;
    }
    smp.at_output = at_output;
    if (!signals_ok(smp, res)) return res;
    finish_sample(smp, lim);
    smp.w_hat = smp.signals.w_hat;
    observer(static_cast<const Sample&>(smp));
    if (at_output && out_index == n_out) break;

    // One accepted step from t, landing on the next output time at the latest.
    const double t_next_out = cfg.output_time(out_index + 1);
    for (;;) {
      bool lands = false;
      const double h_wanted = h;
      if (t + h >= t_next_out * (1.0 - 1e-13)) {
        h = t_next_out - t;
        lands = true;
      }
      const double t_new = lands ? t_next_out : t + h;
      method.attempt(sys, controller, x, k1, t, h, t_new, xn, k_new, smp.signals, smp.ref, err_vec);
      double err = 0.0;
      for (std::size_t i = 0; i < kN; ++i) {
        const double sc = atol[i] + cfg.rel_tol * std::max(std::abs(x[i]), std::abs(xn[i]));
        err = std::max(err, std::abs(err_vec[i]) / sc);
      }
      if (!std::isfinite(err)) err = 1e10;  // a non-finite stage: shrink the step
      // At the floor dt the step is taken whatever the estimate says: in the sliding phases
      // of the robust terms (z held at 0 by ρ_z z/(ρ_z|z| + ε_z), ε_z = 1e-6) no step meets
      // the tolerance, and the fixed-step path shows dt converged there.
      if (err <= 1.0 || h_wanted <= h_floor) {  // h_wanted: before landing shortened it
        method.accepted(err > 1.0);
        // err^(−α)·err_prev^β as one exp of logs: two pow calls were 8 % of the run.
        const double log_err = std::log(std::max(err, 1e-4));
        double grow = 0.9 * std::exp(kPiBeta * log_err_prev - kPiAlpha * log_err);
        grow = std::min(rejected_last ? 1.0 : 5.0, std::max(0.2, grow));
        log_err_prev = log_err;
        rejected_last = false;
        h = std::max(h_floor, h * grow);
        x = xn;
        k1 = k_new;
        t = t_new;
        if (lands) {
          ++out_index;
          // A step shortened to land on the output time says little about the next one:
          // keep the step the control wanted before shortening it.
          h = std::max(h, h_wanted);
        }
        at_output = lands;
        ++res.steps;
        break;
      }
      ++res.rejected_steps;
      rejected_last = true;
      method.rejected();
      h = std::max(h_floor, h * std::max(0.2, 0.9 * std::pow(err, -kPiAlpha)));
    }
  }
  return end_run(res, smp);
}

}  // namespace detail

/// Continuous mode, integrated by Dormand-Prince 5(4) with error control.
///
/// The local error of each step is held to rel_tol times each state's scale (y: 0.01 m,
/// ẏ: 0.01 m/s, p_L: 1e5 Pa, controller states: 1) plus rel_tol times its magnitude, in the
/// max norm; the step then grows or shrinks by the PI rule 0.9·err^(−α)·err_prev^(β)
/// (α = 1/5 − 0.75β, β = 0.04), within [0.2, 5] (within [0.2, 1] right after a rejection).
/// Steps never cross an output time: each output time k·Δ is reached exactly, and the FSAL
/// stage there gives its sample (so the CSV rows are at the same times as with rk4, with no
/// interpolation). The observer sees every accepted step (at_output marks the output times).
/// dt is the first and the smallest step: where the error cannot be met at dt, the step of
/// dt is accepted (see the loop). No allocation.
template <ContinuousController Controller, class Traj, class Observer>
SimResult simulate_continuous_dopri5(const Actuator& plant, const Controller& controller,
                                     const Traj& reference, const SimConfig& cfg, Observer&& observer) {
  return detail::simulate_continuous_embedded<detail::Dopri5Step>(plant, controller, reference, cfg,
                                                                  std::forward<Observer>(observer));
}

/// Continuous mode, integrated by Bogacki-Shampine 3(2) with error control: the fastest path.
///
/// The same loop as simulate_continuous_dopri5 (tolerances, floor, output landing), with the
/// PI rule's α = 1/3 − 0.75β, β = 0.15. It takes 3 evaluations per step against dopri5's 6.
/// Where the paper run spends its steps, near the floor and limited by the stability of the
/// loop's fast poles rather than by accuracy (docs/performance.md), a cheaper step of about
/// the same size is what pays.
template <ContinuousController Controller, class Traj, class Observer>
SimResult simulate_continuous_bs3(const Actuator& plant, const Controller& controller,
                                  const Traj& reference, const SimConfig& cfg, Observer&& observer) {
  return detail::simulate_continuous_embedded<detail::Bs3Step>(plant, controller, reference, cfg,
                                                               std::forward<Observer>(observer));
}

/// Continuous mode, integrated by the Rosenbrock-W method ROS34PW2 (rosenbrock_step.hpp) with
/// error control: the fastest path on the paper's stiff loop.
///
/// The same loop as simulate_continuous_dopri5 (tolerances, floor, output landing), with the
/// PI rule's α = 1/3 − 0.75β, β = 0.04. Each step costs N + 1 evaluations for the Jacobian and
/// the time derivative, 3 for the stages and 1 at the new point (9 for the paper's loop), but
/// it is not held to the fast poles' few 1e-5 s. After the first of a stretch of forced steps
/// at the floor dt, they are bs3's, but for a Rosenbrock probe every 21st.
template <ContinuousController Controller, class Traj, class Observer>
SimResult simulate_continuous_ros34pw2(const Actuator& plant, const Controller& controller,
                                       const Traj& reference, const SimConfig& cfg, Observer&& observer) {
  return detail::simulate_continuous_embedded<detail::Ros34pw2Step>(plant, controller, reference, cfg,
                                                                    std::forward<Observer>(observer));
}

/// Sampled-data mode. `controller` is stateful (its update() runs every T_s); it is reset
/// first. Works with any controller offering update(), reset() and signals(). With a
/// `sensor`, the controller reads sensor->read(true measurement) instead of the truth.
template <class Controller, class Traj, class Observer>
SimResult simulate_sampled(const Actuator& plant, Controller& controller, const Traj& reference,
                           const SimConfig& cfg, Observer&& observer, Sensor* sensor = nullptr) {
  using X = std::array<double, 3>;
  controller.reset();
  double u_held = 0.0;
  const auto rhs = [&plant, &u_held](const X& x, X& dxdt, double t) noexcept {
    StateDerivative d;
    plant.derivatives(t, State{x[0], x[1], x[2]}, u_held, d);
    dxdt = {d.dy_m_s, d.dv_m_s2, d.dp_L_pa_s};
  };
  boost::numeric::odeint::runge_kutta4<X> stepper;

  X x{cfg.initial_state.y_m, cfg.initial_state.v_m_s, cfg.initial_state.p_L_pa};
  const std::size_t n_steps = cfg.num_steps();
  const std::size_t stride = cfg.output_stride();
  const std::size_t m = cfg.substeps();
  const double dt = cfg.dt_s;
  const double ts = static_cast<double>(m) * dt;
  const auto& lim = plant.params().spool;
  SimResult res;
  Sample smp;
  for (std::size_t n = 0;; ++n) {
    if (!detail::begin_step(smp, res, n, dt, State{x[0], x[1], x[2]}, cfg)) return res;
    smp.at_output = n % stride == 0 || n == n_steps;
    const double t = smp.t_s;
    smp.ref = reference.sample(t);
    if (n % m == 0) {
      const Measurement truth = measure(smp.x);
      u_held = controller.update(sensor != nullptr ? sensor->read(truth) : truth, smp.ref, ts);
      smp.signals = controller.signals();
      smp.w_hat = smp.signals.w_hat;  // ŵ(t_k) used by this update
      if (controller.fault()) smp.signals.measurement_ok = false;  // signals_ok names it below
    }
    smp.signals.e_m = smp.ref.y_m - smp.x.y_m;
    smp.signals.u_m = u_held;
    if (!detail::signals_ok(smp, res)) {
      if (res.fault_signal == std::string_view("the controller's states")) res.fault_signal = "u";
      return res;
    }
    detail::finish_sample(smp, lim);
    observer(static_cast<const Sample&>(smp));
    if (n == n_steps) break;
    stepper.do_step(rhs, x, t, dt);
    ++res.steps;
  }
  return detail::end_run(res, smp);
}

}  // namespace ehs
