// The embedded pairs of the fast paths (explicit_pairs.hpp: Dopri5Step, Bs3Step;
// rosenbrock_step.hpp: Ros34pw2Step), stepped with a fixed h exactly as the loop calls them,
// show their orders: the solution's global error shrinks as h^p (dopri5 p = 5, bs3 and
// ros34pw2 p = 3), and the local error estimate as h^(q+1) of the embedded order q (dopri5
// q = 4, bs3 and ros34pw2 q = 2). A wrong coefficient in a tableau breaks one of the two.
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "ehs/core/sim/closed_loop.hpp"

namespace ehs {
namespace {

using X = std::array<double, 3>;

// ẋ0 = x1, ẋ1 = −x0 (harmonic oscillator; x0 = cos t), ẋ2 = −x2 + sin t with x2(0) = 1
// (explicit in t; x2 = 3/2 e^−t + (sin t − cos t)/2: at t = 0, 3/2 − 1/2 = 1, and
// ẋ2 = −3/2 e^−t + (cos t + sin t)/2 = −x2 + sin t).
struct TestReference {
  [[nodiscard]] ReferenceSample sample(double t) const noexcept { return {std::sin(t), 0.0, 0.0, 0.0}; }
};

// The interface the steps use of AugmentedSystem: eval, eval_with, reference, project. The
// right-hand side is Rhs()(x, reference sample); the reported signal u is x0.
template <class Ref, class Rhs>
struct System {
  const Ref* reference;
  void eval(const X& x, X& dxdt, double t, ControlSignals& sig, ReferenceSample& ref) const noexcept {
    ref = reference->sample(t);
    eval_with(x, dxdt, t, ref, sig);
  }
  void eval_with(const X& x, X& dxdt, double /*t*/, const ReferenceSample& ref, ControlSignals& sig) const noexcept {
    dxdt = Rhs{}(x, ref);
    sig.u_m = x[0];
  }
  static void project(X& /*x*/, int /*controller*/) noexcept {}
};

struct OscillatorRhs {
  X operator()(const X& x, const ReferenceSample& ref) const noexcept { return {x[1], -x[0], -x[2] + ref.y_m}; }
};
using TestSystem = System<TestReference, OscillatorRhs>;

X exact(double t) { return {std::cos(t), -std::sin(t), 1.5 * std::exp(-t) + 0.5 * (std::sin(t) - std::cos(t))}; }

double norm1(const X& a) { return std::abs(a[0]) + std::abs(a[1]) + std::abs(a[2]); }

struct Errors {
  double global;  // |x(2) − exact(2)| after 2/h steps
  double local;   // |err estimate| of the first step
};

/// Steps `Step` with the fixed h from (x0, 0) to t = 2, as the loop calls it (every step
/// accepted, unforced). Returns x(2); `first_estimate`, if given, gets norm1 of the first
/// step's error estimate.
template <class Step, class Sys>
X march_to_2(const Sys& sys, X x, double h, double* first_estimate = nullptr) {
  Step step;
  step.start(X{1.0, 1.0, 1.0});
  X k1{}, k_new{}, xn{}, err{};
  ControlSignals sig;
  ReferenceSample rs;
  sys.eval(x, k1, 0.0, sig, rs);
  const int n = static_cast<int>(std::lround(2.0 / h));
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    step.attempt(sys, 0, x, k1, t, h, t + h, xn, k_new, sig, rs, err);
    if (i == 0 && first_estimate != nullptr) *first_estimate = norm1(err);
    step.accepted(false);
    x = xn;
    k1 = k_new;
  }
  return x;
}

template <class Step>
Errors errors(double h) {
  const TestReference ref;
  const TestSystem sys{&ref};
  double local = 0.0;
  const X x = march_to_2<Step>(sys, exact(0.0), h, &local);
  X d;
  const X e = exact(2.0);
  for (std::size_t i = 0; i < 3; ++i) d[i] = x[i] - e[i];
  return {norm1(d), local};
}

template <class Step>
void expect_orders(double p, double q, double h0) {
  Errors prev = errors<Step>(h0);
  for (double h = h0 / 2; h > h0 / 17; h /= 2) {
    const Errors e = errors<Step>(h);
    // Halving h divides the global error by 2^p and the first step's estimate by 2^(q+1).
    EXPECT_NEAR(std::log2(prev.global / e.global), p, 0.15) << "h = " << h << ", error " << e.global;
    EXPECT_NEAR(std::log2(prev.local / e.local), q + 1.0, 0.15) << "h = " << h << ", estimate " << e.local;
    prev = e;
  }
}

TEST(EmbeddedPairs, Dopri5ShowsOrdersFiveAndFour) { expect_orders<detail::Dopri5Step<3>>(5.0, 4.0, 0.2); }

TEST(EmbeddedPairs, Bs3ShowsOrdersThreeAndTwo) { expect_orders<detail::Bs3Step<3>>(3.0, 2.0, 0.1); }

// The system is explicit in t. (As a W-method, ROS34PW2 keeps its order even with the ∂f/∂t
// terms dropped; what they buy is stability where the time dependence is stiff, which
// ClosedLoop.Ros34pw2IsNotHeldToTheFastPoles checks.)
TEST(EmbeddedPairs, Ros34pw2ShowsOrdersThreeAndTwo) { expect_orders<detail::Ros34pw2Step<3>>(3.0, 2.0, 0.1); }

// The differenced Jacobian and time derivative of the test system are, by hand,
//   J = [[0, 1, 0], [−1, 0, 0], [0, 0, −1]],  ∂f/∂t = (0, 0, cos t).
TEST(EmbeddedPairs, Ros34pw2DifferencesTheJacobianAndTheTimeDerivative) {
  const TestReference ref;
  const TestSystem sys{&ref};
  detail::DifferenceJacobian<3> step;
  const X x{0.3, -0.7, 1.9};
  X k1{};
  ControlSignals sig;
  ReferenceSample rs;
  const double t = 0.8;
  sys.eval(x, k1, t, sig, rs);
  step.differentiate(sys, x, k1, t, X{1.0, 1.0, 1.0});
  const double expected[3][3] = {{0, 1, 0}, {-1, 0, 0}, {0, 0, -1}};
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(step.jacobian()[i][j], expected[i][j], 1e-7) << i << j;
  }
  EXPECT_NEAR(step.time_derivative()[0], 0.0, 1e-7);
  EXPECT_NEAR(step.time_derivative()[1], 0.0, 1e-7);
  EXPECT_NEAR(step.time_derivative()[2], std::cos(t), 1e-7);
}

// Prothero-Robinson: x_i' = λ_i (x_i − sin t) + cos t, x_i(0) = 0, exact x_i = sin t, with
// λ = −1e2, −1e5, −1e8. With h = 0.05, |hλ| reaches 5e6: an explicit step is unstable there
// (bs3's amplification grows as (hλ)³/6), an L-stable one damps it. On the stiff components
// the order falls to 2 (halving h from 0.05 divides their errors by about 4), and their
// errors stay tiny. Each component is held apart.
struct StiffReference {
  [[nodiscard]] ReferenceSample sample(double t) const noexcept { return {std::sin(t), std::cos(t), 0.0, 0.0}; }
};
struct ProtheroRobinsonRhs {
  X operator()(const X& x, const ReferenceSample& ref) const noexcept {
    constexpr double lambda[3] = {-1e2, -1e5, -1e8};
    X d;
    for (std::size_t i = 0; i < 3; ++i) d[i] = lambda[i] * (x[i] - ref.y_m) + ref.dy_m_s;
    return d;
  }
};
using StiffSystem = System<StiffReference, ProtheroRobinsonRhs>;

template <class Step>
X stiff_errors(double h) {
  const StiffReference ref;
  const StiffSystem sys{&ref};
  const X x = march_to_2<Step>(sys, X{}, h);
  X e{};
  for (std::size_t i = 0; i < 3; ++i) e[i] = std::isfinite(x[i]) ? std::abs(x[i] - std::sin(2.0)) : HUGE_VAL;
  return e;
}

TEST(EmbeddedPairs, Ros34pw2IsStableAndAccurateOnAVeryStiffProblem) {
  const X e1 = stiff_errors<detail::Ros34pw2Step<3>>(0.05);
  const X e2 = stiff_errors<detail::Ros34pw2Step<3>>(0.025);
  for (std::size_t i = 0; i < 3; ++i) {
    std::cout << "ros34pw2 Prothero-Robinson, component " << i << ": error at t = 2 " << e1[i] << " (h = 0.05), "
              << e2[i] << " (h = 0.025)\n";
    EXPECT_LT(e1[i], 1e-6) << i;
  }
  EXPECT_LT(e2[0], e1[0] / 4.0);  // λ = −1e2, |hλ| = 5 and 2.5: order 3 there, at least 2
  for (std::size_t i = 1; i < 3; ++i) {
    EXPECT_LT(e1[i], 1e-8) << i;  // the stiff components
    EXPECT_NEAR(std::log2(e1[i] / e2[i]), 2.0, 0.25) << i;  // their order, 2
  }
  // …and the problem is stiff: the explicit pair of the same order, at the same h, is lost.
  const X explicit_e = stiff_errors<detail::Bs3Step<3>>(0.05);
  EXPECT_GT(explicit_e[2], 1e10);
}

// FSAL: the last stage of a step is f at the new point, and it is what the loop reuses as the
// next step's first stage, and reports as the sample's signals.
TEST(EmbeddedPairs, LastStageIsTheDerivativeAtTheNewPoint) {
  const TestReference ref;
  const TestSystem sys{&ref};
  X x = exact(0.0), k1{}, k_new{}, xn{}, err{}, f{};
  ControlSignals sig, sig_new;
  ReferenceSample rs, rs_new;
  sys.eval(x, k1, 0.0, sig, rs);
  detail::Bs3Step<3> bs3;
  bs3.attempt(sys, 0, x, k1, 0.0, 0.05, 0.05, xn, k_new, sig_new, rs_new, err);
  sys.eval(xn, f, 0.05, sig, rs);
  EXPECT_EQ(k_new, f);
  EXPECT_EQ(sig_new.u_m, xn[0]);
  EXPECT_EQ(rs_new.y_m, std::sin(0.05));
  detail::Dopri5Step<3> dp;
  dp.attempt(sys, 0, x, k1, 0.0, 0.05, 0.05, xn, k_new, sig_new, rs_new, err);
  sys.eval(xn, f, 0.05, sig, rs);
  EXPECT_EQ(k_new, f);
  EXPECT_EQ(sig_new.u_m, xn[0]);
}

}  // namespace
}  // namespace ehs

namespace ehs {
namespace {

// The forced floor steps (floor_fallback.hpp): after one, the next steps are bs3's, until a
// step meets the tolerance, a rejection asks for a longer step, or kFloorProbe forced steps
// have been taken.
TEST(EmbeddedPairs, Ros34pw2HandsForcedFloorStepsToBs3) {
  using Step = detail::Ros34pw2Method<3>;
  Step step;
  EXPECT_FALSE(step.in_fallback());
  step.accepted(false);
  EXPECT_FALSE(step.in_fallback());
  step.accepted(true);  // forced at the floor: bs3 next
  EXPECT_TRUE(step.in_fallback());
  for (int i = 1; i < Step::kFloorProbe; ++i) {
    step.accepted(true);
    EXPECT_TRUE(step.in_fallback()) << i;
  }
  step.accepted(true);  // the probe: the Rosenbrock step is tried again
  EXPECT_FALSE(step.in_fallback());
  step.accepted(true);
  step.accepted(false);  // bs3 met the tolerance
  EXPECT_FALSE(step.in_fallback());
  step.accepted(true);
  step.rejected();  // a longer step than the floor is wanted
  EXPECT_FALSE(step.in_fallback());

  // In the fallback the step is bs3's, to the bit.
  const TestReference ref;
  const TestSystem sys{&ref};
  X x = exact(0.0), k1{}, a{}, b{}, ka{}, kb{}, ea{}, eb{};
  ControlSignals sig;
  ReferenceSample rs;
  sys.eval(x, k1, 0.0, sig, rs);
  step.start(X{1.0, 1.0, 1.0});
  step.accepted(true);
  detail::Bs3Step<3> bs3;
  step.attempt(sys, 0, x, k1, 0.0, 0.01, 0.01, a, ka, sig, rs, ea);
  bs3.attempt(sys, 0, x, k1, 0.0, 0.01, 0.01, b, kb, sig, rs, eb);
  EXPECT_EQ(a, b);
  EXPECT_EQ(ea, eb);
}

}  // namespace
}  // namespace ehs

namespace ehs {
namespace {

// A jump in time just after a step's start, in a stiff nonlinear equation:
//   ẋ2 = 1(t ≥ t*) − λ x2 − q x2²,  λ = 1e5 /s, q = 1e8 /(s·unit)  (a load step, say),
// from x2 = 0 at t0 = t* − 5e-9 s, inside the forward difference's reach (√ε·1 s = 1.5e-8 s).
// The true ∂f/∂t at t0 is 0; the forward difference sees 1/1.5e-8. (On a linear equation the
// ∂f/∂t terms cancel in x_new and no harm is done; the nonlinearity makes it count, as in the
// closed loop.) After the rejection the backward difference (0) is taken too and the minmod
// keeps 0. Exact, after t*: with a, b the roots of q x² + λ x − 1 (a > 0 > b), τ = t − t* and
// K = (a/b) e^(−q(a−b)τ), x2 = (a − K b)/(1 − K) (x2 = 0 at τ = 0, → a as τ → ∞). No step
// resolves a jump inside it, so the retried step is not exact, but it is far better.
struct JumpReference {
  [[nodiscard]] ReferenceSample sample(double t) const noexcept { return {t >= 1.0 ? 1.0 : 0.0, 0.0, 0.0, 0.0}; }
};
constexpr double kLambda = 1e5, kQ = 1e8;
struct RiccatiRhs {
  X operator()(const X& x, const ReferenceSample& ref) const noexcept {
    return {0.0, 0.0, ref.y_m - kLambda * x[2] - kQ * x[2] * x[2]};
  }
};
using JumpSystem = System<JumpReference, RiccatiRhs>;

TEST(EmbeddedPairs, Ros34pw2SeesPastAJumpInTimeAfterARejection) {
  const JumpReference ref;
  const JumpSystem sys{&ref};
  detail::Ros34pw2Step<3> step;
  step.start(X{1.0, 1.0, 1.0});
  const double t0 = 1.0 - 5e-9, h = 1e-5;
  const X x{0.0, 0.0, 0.0};
  X k1{}, xn{}, k_new{}, err{};
  ControlSignals sig;
  ReferenceSample rs;
  sys.eval(x, k1, t0, sig, rs);
  const double root = std::sqrt(kLambda * kLambda + 4.0 * kQ);
  const double a = (-kLambda + root) / (2.0 * kQ), b = (-kLambda - root) / (2.0 * kQ);
  const double K = a / b * std::exp(-kQ * (a - b) * (t0 + h - 1.0));
  const double exact = (a - K * b) / (1.0 - K);
  step.attempt(sys, 0, x, k1, t0, h, t0 + h, xn, k_new, sig, rs, err);
  const double first = std::abs(xn[2] - exact);
  EXPECT_GT(step.time_derivative()[2], 6e7);  // 1/1.49e-8: the forward difference straddled the jump
  step.rejected();
  step.attempt(sys, 0, x, k1, t0, h, t0 + h, xn, k_new, sig, rs, err);
  const double retried = std::abs(xn[2] - exact);
  EXPECT_EQ(step.time_derivative()[2], 0.0);
  EXPECT_LT(retried, first / 100.0);
  EXPECT_LT(retried, 0.3 * exact);
  std::cout << "jump in time: |x2 − exact| " << first << " before the rejection, " << retried << " after (exact "
            << exact << ")\n";
}

}  // namespace
}  // namespace ehs
