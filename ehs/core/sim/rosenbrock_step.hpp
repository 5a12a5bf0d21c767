#pragma once
/// \file One attempted step of the Rosenbrock-W method ROS34PW2 (Rang & Angermann 2005):
/// 4 stages, order 3 with an embedded order 2, L-stable and stiffly accurate, and a W-method
/// (its order does not rest on an exact Jacobian). Driven by closed_loop.hpp's
/// simulate_continuous_embedded, like the explicit pairs (explicit_pairs.hpp).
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
/// Where the robust term of (25) slides (z held within ε_z = 1e-6 Pa, at the velocity
/// reversals), no step meets the tolerance and the loop takes forced steps at the floor dt.
/// A linearisation there is of no use (the chatter of z spans far more than the 1e-6 Pa layer
/// where the Jacobian sees the term's slope), so the forced steps are taken by the cheaper
/// Bogacki-Shampine 3(2) step, as rk4's fixed dt would: until one meets the tolerance, a
/// rejection asks for a longer step, or kFloorProbe of them have been taken, after which the
/// Rosenbrock step is tried again. When W is singular (a zero or non-finite pivot), that one
/// attempt is bs3's.
///
/// A jump in time (a load step) just after t would make the forward difference in t
/// meaningless, and it would be kept through the step's rejections. So after a rejection
/// ∂f/∂t is differenced backwards too, and each component keeps the smaller of the two
/// one-sided differences (0 where they disagree in sign): one evaluation, on rejections only.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "ehs/core/math/small_lu.hpp"
#include "ehs/core/sim/explicit_pairs.hpp"

namespace ehs::detail {

template <std::size_t N>
struct Ros34pw2Step {
  using X = std::array<double, N>;
  static constexpr double kErrorOrder = 3.0;  ///< The estimate (order 2 against 3) goes as h^3.
  /// β of the PI rule. On the paper run β = 0, 0.04 and 0.1 gave evaluations within 0.4 %.
  static constexpr double kPiBeta = 0.04;
  /// Forced floor steps taken by bs3 before the Rosenbrock step is tried again.
  static constexpr int kFloorProbe = 20;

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

  /// The loop's state scales (closed_loop.hpp): the size of a difference increment.
  void start(const X& scale) noexcept { scale_ = scale; }

  void accepted(bool forced) noexcept {
    jacobian_ready_ = false;  // the next step starts from a new point
    time_checked_ = false;
    if (!fallback_) {
      fallback_ = forced;
      floor_steps_ = 0;
    } else if (!forced || ++floor_steps_ >= kFloorProbe) {
      fallback_ = false;
    }
  }

  /// A rejection asks for a longer step than the floor: the Rosenbrock step takes it.
  void rejected() noexcept {
    fallback_ = false;
    check_time_ = true;
  }

  /// As Dopri5Step::attempt (explicit_pairs.hpp).
  template <class Sys, class Controller>
  void attempt(const Sys& sys, const Controller& controller, const X& x, const X& k1, double t, double h,
               double t_new, X& xn, X& k_new, ControlSignals& sig_new, ReferenceSample& ref_new,
               X& err) noexcept {
    if (!fallback_) {
      if (!jacobian_ready_) differentiate(sys, x, k1, t);
      if (check_time_ && !time_checked_) difference_time_backwards(sys, x, k1, t);
      if (rosenbrock(sys, controller, x, k1, t, h, t_new, xn, k_new, sig_new, ref_new, err)) return;
    }
    bs3_.attempt(sys, controller, x, k1, t, h, t_new, xn, k_new, sig_new, ref_new, err);
  }

  /// J = ∂f/∂x and ∂f/∂t at (x, t) by forward differences, k1 = f(x, t). Each increment is
  /// √ε times the larger of |x_j| (or |t|) and its scale (1 s for t), rounded to what x + δ holds.
  template <class Sys>
  void differentiate(const Sys& sys, const X& x, const X& k1, double t) noexcept {
    const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
    for (std::size_t j = 0; j < N; ++j) {
      xs_ = x;
      xs_[j] = x[j] + root_eps * std::max(std::abs(x[j]), scale_[j]);
      const double dj = xs_[j] - x[j];
      sys.eval(xs_, f_, t, sig_, ref_);
      for (std::size_t i = 0; i < N; ++i) jac_[i][j] = (f_[i] - k1[i]) / dj;
    }
    const double t_plus = t + root_eps * std::max(std::abs(t), 1.0);
    const double dt = t_plus - t;
    sys.eval(x, f_, t_plus, sig_, ref_);
    for (std::size_t i = 0; i < N; ++i) dfdt_[i] = (f_[i] - k1[i]) / dt;
    jacobian_ready_ = true;
  }

  /// After a rejection: ∂f/∂t as the smaller (minmod) of the forward difference and a backward
  /// one, so that a jump in time on one side of t does not enter it.
  template <class Sys>
  void difference_time_backwards(const Sys& sys, const X& x, const X& k1, double t) noexcept {
    const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
    const double t_minus = t - root_eps * std::max(std::abs(t), 1.0);
    const double dt = t - t_minus;
    sys.eval(x, f_, t_minus, sig_, ref_);
    for (std::size_t i = 0; i < N; ++i) {
      const double back = (k1[i] - f_[i]) / dt;
      const double fwd = dfdt_[i];
      dfdt_[i] = fwd * back <= 0.0 ? 0.0 : (std::abs(fwd) < std::abs(back) ? fwd : back);
    }
    time_checked_ = true;
    check_time_ = false;
  }

  /// J and ∂f/∂t as last differentiated (for tests).
  [[nodiscard]] const typename SmallLu<N>::Matrix& jacobian() const noexcept { return jac_; }
  [[nodiscard]] const X& time_derivative() const noexcept { return dfdt_; }
  [[nodiscard]] bool in_fallback() const noexcept { return fallback_; }

 private:
  /// The four stages; false (nothing written) when W is singular.
  template <class Sys, class Controller>
  bool rosenbrock(const Sys& sys, const Controller& controller, const X& x, const X& k1, double t, double h,
                  double t_new, X& xn, X& k_new, ControlSignals& sig_new, ReferenceSample& ref_new,
                  X& err) noexcept {
    typename SmallLu<N>::Matrix w;
    for (std::size_t i = 0; i < N; ++i) {
      for (std::size_t j = 0; j < N; ++j) w[i][j] = (i == j ? 1.0 : 0.0) - h * gamma * jac_[i][j];
    }
    if (!lu_.factor(w)) return false;
    const double h2 = h * h;
    // Stage 1: f at (x, t) is k1.
    for (std::size_t i = 0; i < N; ++i) K1_[i] = h * k1[i] + h2 * gamma1 * dfdt_[i];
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
    X g;
    for (std::size_t j = 0; j < N; ++j) g[j] = coupling(j);
    for (std::size_t i = 0; i < N; ++i) {
      double jg = 0.0;
      for (std::size_t j = 0; j < N; ++j) jg += jac_[i][j] * g[j];
      out[i] = h * (f[i] + jg) + c * dfdt_[i];
    }
  }

  X scale_ = filled(1.0);
  typename SmallLu<N>::Matrix jac_{};
  X dfdt_{};
  SmallLu<N> lu_;
  X K1_{}, K2_{}, K3_{}, K4_{}, xs_{}, f_{};
  ControlSignals sig_{};
  ReferenceSample ref_{};
  Bs3Step<N> bs3_;
  bool jacobian_ready_ = false;
  bool fallback_ = false;
  int floor_steps_ = 0;
  bool check_time_ = false;    // a rejection asked for the backward difference in t
  bool time_checked_ = false;  // it has been taken at this step's start

  static constexpr X filled(double v) noexcept {
    X a{};
    for (auto& e : a) e = v;
    return a;
  }
};

}  // namespace ehs::detail
