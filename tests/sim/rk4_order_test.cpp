// The integrator of the closed loop (Boost.Odeint's runge_kutta4 on std::array, stepped with a
// caller-supplied first stage, exactly as closed_loop.hpp calls it) has order 4.
#include <array>
#include <cmath>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <gtest/gtest.h>

namespace {

using X = std::array<double, 3>;

// ẋ0 = x1, ẋ1 = −x0 (harmonic oscillator; x0 = cos t), ẋ2 = cos t (explicit in t; x2 = sin t)
struct Linear {
  void operator()(const X& x, X& dxdt, double t) const noexcept {
    dxdt = {x[1], -x[0], std::cos(t)};
  }
};

double error_at_two_seconds(double dt) {
  boost::numeric::odeint::runge_kutta4<X> stepper;
  X x{1.0, 0.0, 0.0};
  const int n = static_cast<int>(std::lround(2.0 / dt));
  X k1;
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    Linear{}(x, k1, t);
    stepper.do_step(Linear{}, x, k1, t, dt);
  }
  return std::abs(x[0] - std::cos(2.0)) + std::abs(x[1] + std::sin(2.0)) +
         std::abs(x[2] - std::sin(2.0));
}

TEST(Rk4, ShowsOrderFour) {
  // Halving dt must divide the global error by 2⁴ = 16 (observed order log2 of the ratio).
  double prev = error_at_two_seconds(0.2);
  for (double dt : {0.1, 0.05, 0.025, 0.0125}) {
    const double err = error_at_two_seconds(dt);
    const double order = std::log2(prev / err);
    EXPECT_NEAR(order, 4.0, 0.1) << "dt = " << dt << " err = " << err;
    prev = err;
  }
  // Absolute size at dt = 0.0125: C·dt⁴ with C = O(0.1) → ~1e-9
  EXPECT_LT(prev, 1e-8);
}

}  // namespace
