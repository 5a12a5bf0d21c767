#pragma once
/// \file The explicit embedded Runge-Kutta pairs of the fast paths, one attempted step each:
/// Dormand-Prince 5(4) and Bogacki-Shampine 3(2). The loop that drives them (error control,
/// step rule, output landing) is embedded_loop.hpp.
///
/// A step type offers attempt() (below) and three notices from the loop, which the explicit
/// pairs ignore (StepNotices): start(scale), once, with each state's scale; accepted(forced)
/// after each accepted step, forced when it was taken at the floor dt without meeting the
/// tolerance; rejected() after each rejected attempt. The Rosenbrock-W step
/// (rosenbrock_step.hpp) uses them.
///
/// Below the steps, their entries in the integrator registry (integrator_registry.hpp).

#include <array>
#include <cstddef>
#include <string_view>
#include <utility>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/sim/embedded_loop.hpp"
#include "ehs/core/sim/integrator.hpp"

namespace ehs::detail {

/// The loop's notices to a step, as no-ops: an explicit pair keeps no state between steps.
template <std::size_t N>
struct StepNotices {
  static constexpr std::size_t kStates = N;
  void start(const std::array<double, N>& /*scale*/) noexcept {}
  void accepted(bool /*forced*/) noexcept {}
  void rejected() noexcept {}
};

/// One attempted step of Dormand-Prince 5(4) (Dormand & Prince 1980; Hairer, Nørsett &
/// Wanner, Table II.5.2): 7 stages, FSAL, so 6 new evaluations per step.
template <std::size_t N>
struct Dopri5Step : StepNotices<N> {
  using X = std::array<double, N>;
  static constexpr double kErrorOrder = 5.0;  ///< The estimate behaves as h^5.
  static constexpr double kPiBeta = 0.04;     ///< β of the PI rule (as in HNW's DOPRI5 code).
  static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  static constexpr double a21 = 1.0 / 5;
  static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                          a54 = -212.0 / 729;
  static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                          a64 = 49.0 / 176, a65 = -5103.0 / 18656;
  // 5th-order weights (also the last row of a: the method is FSAL).
  static constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192,
                          b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  // b − b̂ (5th minus embedded 4th order): the local error estimate.
  static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                          e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;

  X k2{}, k3{}, k4{}, k5{}, k6{}, xs{};
  ControlSignals sig{};
  ReferenceSample ref{};

  /// From x (with k1 = f(x, t)) over h to t_new = t + h: xn, its projected controller states,
  /// k_new = f(xn, t_new) with its signals and reference (the next step's k1, and the sample
  /// at t_new), and the local error estimate err.
  template <class Sys, class Controller>
  void attempt(const Sys& sys, const Controller& controller, const X& x, const X& k1, double t, double h,
               double t_new, X& xn, X& k_new, ControlSignals& sig_new, ReferenceSample& ref_new,
               X& err) noexcept {
    for (std::size_t i = 0; i < N; ++i) xs[i] = x[i] + h * a21 * k1[i];
    sys.eval(xs, k2, t + c2 * h, sig, ref);
    for (std::size_t i = 0; i < N; ++i) xs[i] = x[i] + h * (a31 * k1[i] + a32 * k2[i]);
    sys.eval(xs, k3, t + c3 * h, sig, ref);
    for (std::size_t i = 0; i < N; ++i) xs[i] = x[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    sys.eval(xs, k4, t + c4 * h, sig, ref);
    for (std::size_t i = 0; i < N; ++i) {
      xs[i] = x[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    }
    sys.eval(xs, k5, t + c5 * h, sig, ref);
    for (std::size_t i = 0; i < N; ++i) {
      xs[i] = x[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    }
    // Stages 6 and 7 (FSAL) share the time t + h (t_new, the output time itself when the
    // step lands, which t + h meets to an ulp): the reference is sampled once for both.
    ref_new = sys.reference->sample(t_new);
    sys.eval_with(xs, k6, t_new, ref_new, sig);
    for (std::size_t i = 0; i < N; ++i) {
      xn[i] = x[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
    }
    Sys::project(xn, controller);
    sys.eval_with(xn, k_new, t_new, ref_new, sig_new);
    for (std::size_t i = 0; i < N; ++i) {
      err[i] = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k_new[i]);
    }
  }
};

/// One attempted step of Bogacki-Shampine 3(2) (Bogacki & Shampine 1989; the pair of MATLAB's
/// ode23): 4 stages, FSAL, so 3 new evaluations per step.
template <std::size_t N>
struct Bs3Step : StepNotices<N> {
  using X = std::array<double, N>;
  static constexpr double kErrorOrder = 3.0;  ///< The estimate behaves as h^3.
  /// β of the PI rule. Gustafsson's 0.4/k for k = 3 is 0.13; on the paper run β = 0.12, 0.15
  /// and 0.17 rejected 91 464, 45 551 and 55 669 steps (docs/performance.md).
  static constexpr double kPiBeta = 0.15;
  static constexpr double c2 = 1.0 / 2, c3 = 3.0 / 4;
  static constexpr double a21 = 1.0 / 2, a32 = 3.0 / 4;
  // 3rd-order weights (the last row of a: FSAL).
  static constexpr double b1 = 2.0 / 9, b2 = 1.0 / 3, b3 = 4.0 / 9;
  // b − b̂ with the embedded 2nd-order b̂ = (7/24, 1/4, 1/3, 1/8).
  static constexpr double e1 = -5.0 / 72, e2 = 1.0 / 12, e3 = 1.0 / 9, e4 = -1.0 / 8;

  X k2{}, k3{}, xs{};
  ControlSignals sig{};
  ReferenceSample ref{};

  /// As Dopri5Step::attempt.
  template <class Sys, class Controller>
  void attempt(const Sys& sys, const Controller& controller, const X& x, const X& k1, double t, double h,
               double t_new, X& xn, X& k_new, ControlSignals& sig_new, ReferenceSample& ref_new,
               X& err) noexcept {
    for (std::size_t i = 0; i < N; ++i) xs[i] = x[i] + h * a21 * k1[i];
    sys.eval(xs, k2, t + c2 * h, sig, ref);
    for (std::size_t i = 0; i < N; ++i) xs[i] = x[i] + h * a32 * k2[i];
    sys.eval(xs, k3, t + c3 * h, sig, ref);
    for (std::size_t i = 0; i < N; ++i) xn[i] = x[i] + h * (b1 * k1[i] + b2 * k2[i] + b3 * k3[i]);
    Sys::project(xn, controller);
    sys.eval(xn, k_new, t_new, sig_new, ref_new);
    for (std::size_t i = 0; i < N; ++i) {
      err[i] = h * (e1 * k1[i] + e2 * k2[i] + e3 * k3[i] + e4 * k_new[i]);
    }
  }
};

}  // namespace ehs::detail

namespace ehs {

/// dopri5: Dormand-Prince 5(4) with error control (PI rule β = 0.04), 6 evaluations per step,
/// its steps landing on every output time; dt is then the smallest step, taken where the
/// tolerance cannot be met. "auto" runs it on the rig's plant, where ros34pw2's error estimate
/// is not to be trusted (integrator_choice.hpp).
struct Dopri5Integrator {
  static constexpr std::string_view kName = "dopri5";
  static constexpr std::string_view kDescription =
      "Dormand-Prince 5(4) with error control (rel_tol), dt_s its smallest step";
  static constexpr StepPolicy kPolicy{.adaptive = true, .dense_output = detail::dense_output<detail::Dopri5Step<1>>()};
  static constexpr std::array<PlantKind, 1> kAutoFor{PlantKind::rig};

  template <class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
  static SimResult simulate(const Plant& plant, const Controller& controller, const Traj& reference,
                            const SimConfig& cfg, Observer&& observer) {
    return detail::simulate_continuous_embedded<detail::Dopri5Step>(plant, controller, reference, cfg,
                                                                    std::forward<Observer>(observer));
  }
};

/// bs3: Bogacki-Shampine 3(2) with error control (β = 0.15), in the same loop as dopri5 with
/// half its evaluations per step (3). Where the paper run spends its steps, near the floor and
/// limited by the stability of the loop's fast poles rather than by accuracy
/// (docs/performance.md), a cheaper step of about the same size is what pays.
struct Bs3Integrator {
  static constexpr std::string_view kName = "bs3";
  static constexpr std::string_view kDescription = "Bogacki-Shampine 3(2) in the same way";
  static constexpr StepPolicy kPolicy{.adaptive = true, .dense_output = detail::dense_output<detail::Bs3Step<1>>()};
  static constexpr std::array<PlantKind, 0> kAutoFor{};

  template <class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
  static SimResult simulate(const Plant& plant, const Controller& controller, const Traj& reference,
                            const SimConfig& cfg, Observer&& observer) {
    return detail::simulate_continuous_embedded<detail::Bs3Step>(plant, controller, reference, cfg,
                                                                 std::forward<Observer>(observer));
  }
};

}  // namespace ehs
