// The embedded pairs of the fast paths (closed_loop.hpp: Dopri5Step, Bs3Step), stepped with a
// fixed h exactly as the loop calls them, show their orders: the solution's global error
// shrinks as h^p (dopri5 p = 5, bs3 p = 3), and the local error estimate as h^(q+1) of the
// embedded order q (dopri5 q = 4, bs3 q = 2). A wrong coefficient in a tableau breaks one of
// the two.
#include <array>
#include <cmath>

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

// The interface the steps use of AugmentedSystem: eval, eval_with, reference, project.
struct TestSystem {
  const TestReference* reference;
  void eval(const X& x, X& dxdt, double t, ControlSignals& sig, ReferenceSample& ref) const noexcept {
    ref = reference->sample(t);
    eval_with(x, dxdt, t, ref, sig);
  }
  void eval_with(const X& x, X& dxdt, double /*t*/, const ReferenceSample& ref, ControlSignals& sig) const noexcept {
    dxdt = {x[1], -x[0], -x[2] + ref.y_m};
    sig.u_m = x[0];
  }
  static void project(X& /*x*/, int /*controller*/) noexcept {}
};

X exact(double t) { return {std::cos(t), -std::sin(t), 1.5 * std::exp(-t) + 0.5 * (std::sin(t) - std::cos(t))}; }

double norm1(const X& a) { return std::abs(a[0]) + std::abs(a[1]) + std::abs(a[2]); }

struct Errors {
  double global;  // |x(2) − exact(2)| after 2/h steps
  double local;   // |err estimate| of the first step
};

template <class Step>
Errors errors(double h) {
  const TestReference ref;
  const TestSystem sys{&ref};
  Step step;
  X x = exact(0.0), k1{}, k_new{}, xn{}, err{};
  ControlSignals sig;
  ReferenceSample rs;
  sys.eval(x, k1, 0.0, sig, rs);
  const int n = static_cast<int>(std::lround(2.0 / h));
  double local = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    step.attempt(sys, 0, x, k1, t, h, t + h, xn, k_new, sig, rs, err);
    if (i == 0) local = norm1(err);
    x = xn;
    k1 = k_new;
  }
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
