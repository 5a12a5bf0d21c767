#pragma once
/// \file One attempted step of the Rosenbrock-W method ROS34PW2 (Rang & Angermann 2005):
/// 4 stages, order 3 with an embedded order 2, L-stable and stiffly accurate, and a W-method
/// (its order does not rest on an exact Jacobian). Driven by embedded_loop.hpp, like the
/// explicit pairs (explicit_pairs.hpp).
///
/// Why it is here. The paper's loop is stiff: inside the boundary layer of the robust term of
/// eq. (18) (|r| ≲ 2e-5 m/s), ∂p_Ld/∂r = ρ_r²/ε_r = 1.6e10 Pa·s/m puts a pole near −A·1.6e10/m
/// ≈ −1e6 /s, and the pressure loop of (25) has another near −k_z·4β_e C_d ω/(V_t √ρ) ≈ −1e4 /s.
/// An explicit pair's steps are held to a few 1e-5 s by these poles, whatever the tolerance.
/// An L-stable step is not: on the paper run, this one takes the output interval (1 ms)
/// outside the velocity reversals.
///
/// In standard form (Hairer & Wanner, Solving ODEs II, Sec. IV.7, (7.4)), with W = I − hγJ:
///   W K_i = h f(t + α_i h, x + Σ_{j<i} a_ij K_j) + h J Σ_{j<i} g_ij K_j + h² γ_i ∂f/∂t,
///   x_new = x + Σ b_i K_i,  error estimate Σ (b_i − b̂_i) K_i,
/// with α_i = Σ_j a_ij and γ_i = γ + Σ_j g_ij. J = ∂f/∂x and ∂f/∂t are taken by forward
/// differences at the start of each step (N + 1 evaluations) and kept through its rejections.
///
/// The step itself is this file; the loop's fallback to bs3 at the floor step is a policy
/// (floor_fallback.hpp), and J and ∂f/∂t come from difference_jacobian.hpp. Below the step,
/// its entry in the integrator registry (integrator_registry.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string_view>
#include <utility>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/math/small_lu.hpp"
#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/sim/difference_jacobian.hpp"
#include "ehs/core/sim/embedded_loop.hpp"
#include "ehs/core/sim/explicit_pairs.hpp"
#include "ehs/core/sim/floor_fallback.hpp"
#include "ehs/core/sim/integrator.hpp"
#include "ehs/core/sim/sliding_system.hpp"

namespace ehs::detail {

template <std::size_t N>
class Ros34pw2Step {
 public:
  using X = std::array<double, N>;
  static constexpr std::size_t kStates = N;
  static constexpr double kErrorOrder = 3.0;  ///< The estimate (order 2 against 3) goes as h^3.
  /// β of the PI rule, as dopri5's; on the paper run the choice barely matters (docs/performance.md).
  static constexpr double kPiBeta = 0.04;
  /// Its steps cross output times (embedded_loop.hpp's cubic Hermite, third order as the step):
  /// on the paper run 39 000 of its steps were the 1 ms output interval itself.
  static constexpr bool kDenseOutput = true;

  // ROS34PW2 (Rang & Angermann 2005, Table 3.1 in this form).
  static constexpr double gamma = 0.435866521508459;
  static constexpr double a21 = 0.87173304301691801;
  static constexpr double a31 = 0.84457060015369423, a32 = -0.11299064236484185;
  static constexpr double a43 = 1.0;  // a41 = a42 = 0
  static constexpr double g21 = -0.87173304301691801;
  static constexpr double g31 = -0.90338057013044082, g32 = 0.054180672388095326;
  static constexpr double g41 = 0.24212380706095346, g42 = -1.2232505839045147,
                          g43 = 0.54526025533510214;
  // Stiffly accurate: b_i = a_4i + g_4i, b_4 = γ.
  static constexpr double b1 = 0.24212380706095346, b2 = -1.2232505839045147,
                          b3 = 1.5452602553351020, b4 = 0.435866521508459;
  static constexpr double bh1 = 0.37810903145819369, bh2 = -0.096042292212423178, bh3 = 0.5,
                          bh4 = 0.2179332607542295;
  static constexpr double alpha2 = a21, alpha3 = a31 + a32;  // α_4 = a43 = 1: the stage is at t + h
  static constexpr double gamma1 = gamma, gamma2 = gamma + g21, gamma3 = gamma + g31 + g32,
                          gamma4 = gamma + g41 + g42 + g43;  // 0 to round-off

  /// The loop's state scales (embedded_loop.hpp): the size of a difference increment.
  void start(const X& scale) noexcept { scale_ = scale; }

  void accepted(bool /*forced*/) noexcept {
    jacobian_ready_ = false;  // the next step starts from a new point
    time_checked_ = false;
  }

  /// After a rejection ∂f/∂t is also differenced backwards (difference_jacobian.hpp).
  void rejected() noexcept { check_time_ = true; }

  /// As Dopri5Step::attempt (explicit_pairs.hpp); false, with nothing written, when W is
  /// singular (a zero or non-finite pivot).
  template <class Sys, class Controller>
  bool attempt(const Sys& sys, const Controller& controller, const X& x, const X& k1, double t, double h,
               double t_new, X& xn, X& k_new, ControlSignals& sig_new, ReferenceSample& ref_new,
               X& err) noexcept {
    if (!jacobian_ready_) {
      diff_.differentiate(sys, x, k1, t, scale_);
      jacobian_ready_ = true;
    }
    if (check_time_ && !time_checked_) {
      diff_.difference_time_backwards(sys, x, k1, t);
      time_checked_ = true;
      check_time_ = false;
    }
    return rosenbrock(sys, controller, x, k1, t, h, t_new, xn, k_new, sig_new, ref_new, err);
  }

  /// J and ∂f/∂t as last differentiated (for tests).
  [[nodiscard]] const typename SmallLu<N>::Matrix& jacobian() const noexcept { return diff_.jacobian(); }
  [[nodiscard]] const X& time_derivative() const noexcept { return diff_.time_derivative(); }

 private:
  /// The four stages; false (nothing written) when W is singular.
  template <class Sys, class Controller>
  bool rosenbrock(const Sys& sys, const Controller& controller, const X& x, const X& k1, double t, double h,
                  double t_new, X& xn, X& k_new, ControlSignals& sig_new, ReferenceSample& ref_new,
                  X& err) noexcept {
    const auto& jac = diff_.jacobian();
    const X& dfdt = diff_.time_derivative();
    typename SmallLu<N>::Matrix w;
    for (std::size_t i = 0; i < N; ++i) {
      for (std::size_t j = 0; j < N; ++j) w[i][j] = (i == j ? 1.0 : 0.0) - h * gamma * jac[i][j];
    }
    if (!lu_.factor(w)) return false;
    const double h2 = h * h;
    // Stage 1: f at (x, t) is k1.
    for (std::size_t i = 0; i < N; ++i) K1_[i] = h * k1[i] + h2 * gamma1 * dfdt[i];
    lu_.solve(K1_);
    // Stage 2.
    for (std::size_t i = 0; i < N; ++i) xs_[i] = x[i] + a21 * K1_[i];
    sys.eval(xs_, f_, t + alpha2 * h, sig_, ref_);
    stage_rhs(f_, h, h2 * gamma2, K2_, [&](std::size_t j) { return g21 * K1_[j]; });
    lu_.solve(K2_);
    // Stage 3.
    for (std::size_t i = 0; i < N; ++i) xs_[i] = x[i] + a31 * K1_[i] + a32 * K2_[i];
    sys.eval(xs_, f_, t + alpha3 * h, sig_, ref_);
    stage_rhs(f_, h, h2 * gamma3, K3_, [&](std::size_t j) { return g31 * K1_[j] + g32 * K2_[j]; });
    lu_.solve(K3_);
    // Stage 4 at t + h, which shares its reference sample with f at the new point.
    for (std::size_t i = 0; i < N; ++i) xs_[i] = x[i] + a43 * K3_[i];
    ref_new = sys.reference->sample(t_new);
    sys.eval_with(xs_, f_, t_new, ref_new, sig_);
    stage_rhs(f_, h, h2 * gamma4, K4_,
              [&](std::size_t j) { return g41 * K1_[j] + g42 * K2_[j] + g43 * K3_[j]; });
    lu_.solve(K4_);
    for (std::size_t i = 0; i < N; ++i) {
      xn[i] = x[i] + b1 * K1_[i] + b2 * K2_[i] + b3 * K3_[i] + b4 * K4_[i];
      err[i] = (b1 - bh1) * K1_[i] + (b2 - bh2) * K2_[i] + (b3 - bh3) * K3_[i] + (b4 - bh4) * K4_[i];
    }
    Sys::project(xn, controller);
    sys.eval_with(xn, k_new, t_new, ref_new, sig_new);
    return true;
  }

  /// out = h f + h J·g + c ∂f/∂t, with g_j = coupling(j) = Σ_k g_ik K_k.
  template <class Coupling>
  void stage_rhs(const X& f, double h, double c, X& out, Coupling coupling) const noexcept {
    const auto& jac = diff_.jacobian();
    const X& dfdt = diff_.time_derivative();
    X g;
    for (std::size_t j = 0; j < N; ++j) g[j] = coupling(j);
    for (std::size_t i = 0; i < N; ++i) {
      double jg = 0.0;
      for (std::size_t j = 0; j < N; ++j) jg += jac[i][j] * g[j];
      out[i] = h * (f[i] + jg) + c * dfdt[i];
    }
  }

  X scale_ = filled(1.0);
  DifferenceJacobian<N> diff_;
  SmallLu<N> lu_;
  X K1_{}, K2_{}, K3_{}, K4_{}, xs_{}, f_{};
  ControlSignals sig_{};
  ReferenceSample ref_{};
  bool jacobian_ready_ = false;
  bool check_time_ = false;    // a rejection asked for the backward difference in t
  bool time_checked_ = false;  // it has been taken at this step's start

  static constexpr X filled(double v) noexcept {
    X a{};
    for (auto& e : a) e = v;
    return a;
  }
};

}  // namespace ehs::detail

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

/// ros34pw2: the Rosenbrock-W method with error control (β = 0.04), the fastest path on the
/// paper's stiff loop. Each step costs N + 1 evaluations for the Jacobian and the time
/// derivative, 3 for the stages and 1 at the new point (9 for the paper's loop), but it is not
/// held to the fast poles' few 1e-5 s, and it steps across output times (dense output,
/// embedded_loop.hpp). A relay law (eq. 25) on the paper's plant has its relay integrated by
/// its equivalent control (sliding_system.hpp); every other loop is integrated as it is.
/// "auto" runs it on the paper's plant (integrator_choice.hpp).
struct Ros34pw2Integrator {
  static constexpr std::string_view kName = "ros34pw2";
  static constexpr std::string_view kDescription =
      "the Rosenbrock-W method ROS34PW2 in the same way, L-stable, the fastest on stiff loops such as the paper's";
  static constexpr StepPolicy kPolicy{.adaptive = true,
                                      .dense_output = detail::dense_output<detail::Ros34pw2Method<1>>()};
  static constexpr std::array<PlantKind, 1> kAutoFor{PlantKind::paper};

  template <class Plant, ContinuousController Controller, Trajectory Traj, class Observer>
  static SimResult simulate(const Plant& plant, const Controller& controller, const Traj& reference,
                            const SimConfig& cfg, Observer&& observer) {
    if constexpr (RelayLaw<Controller> && SpoolDrivesLoadPressure<Plant>) {
      return detail::simulate_continuous_embedded<detail::Ros34pw2SlidingMethod, detail::SlidingSystem>(
          plant, controller, reference, cfg, std::forward<Observer>(observer));
    } else {
      return detail::simulate_continuous_embedded<detail::Ros34pw2Method>(plant, controller, reference, cfg,
                                                                          std::forward<Observer>(observer));
    }
  }
};

}  // namespace ehs
