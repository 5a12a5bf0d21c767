// A second implementation of the paper's closed loop, written flat from the equations and
// the defaults of docs/design.md without calling the library's model or controller, held against
// run_scenario() on both cases over the whole 40 s. Also pins the window errors as golden
// regression values.
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/sim/integrator_registry.hpp"
#include "ehs/core/sim/run.hpp"

namespace {

struct Flat {
  bool nn;
  // Section V
  double m = 3, b = 2200, A = 2.01e-4, be = 7e8, Vt = 1.74e-5, Ctl = 2.5e-11, Cd = 0.62,
         om = 2.04e-5, rho = 850, ps = 40e5, umax = 7.9e-3;
  double ke = 1, kr = 8e7, kz = 1.5e-4, gw = 1e-4, kw = 0.1, rr = 4e3, rz = 1, er = 1e-3,
         ez = 1e-6, xi = 1e-6;

  // x = [y, ẏ, p_L, ŵ]; returns ẋ and the error e.
  std::array<double, 4> f(const std::array<double, 4>& x, double t, double* e_out) const {
    const double w = 0.2 * std::numbers::pi, ph = w * t - std::numbers::pi / 2;
    const double yd = 0.028 + 0.0245 * std::sin(ph), dyd = 0.0245 * w * std::cos(ph);
    const double e = yd - x[0];
    const double r = (dyd - x[1]) + ke * e;
    const double rabs = std::sqrt(r * r + xi) - std::sqrt(xi);  // direct form of |r|_ξ
    const double pld = kr * r + rr * rr * r / (rr * rabs + er);
    const double z = x[2] - pld;
    const double sig = nn ? std::tanh(1e-5 * z) : 0.0;
    const double v = -kz * z - rz * rz * z / (rz * std::fabs(z) + ez) + x[3] * sig;
    const double s = v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0);
    const double u = v / std::sqrt(std::fmax(ps - s * x[2], 1.0));
    const double us = std::fmin(std::fmax(u, -umax), umax);
    const double su = us > 0 ? 1.0 : (us < 0 ? -1.0 : 0.0);
    const double Q = Cd * om * us * std::sqrt(std::fmax(ps - su * x[2], 0.0) / rho);
    if (e_out) *e_out = e;
    return {x[1], (-b * x[1] + A * x[2]) / m, 4 * be / Vt * (-A * x[1] - Ctl * x[2] + Q),
            nn ? -gw * sig * z - kw * gw * std::fabs(z) * x[3] : 0.0};
  }

  std::vector<double> errors(double dt, double T, int stride) const {
    std::array<double, 4> x{0, 0, 0, 0};
    std::vector<double> out;
    const long n = std::lround(T / dt);
    for (long i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) * dt;
      double e;
      const auto k1 = f(x, t, &e);
      if (i % stride == 0) out.push_back(e);
      if (i == n) break;
      std::array<double, 4> tmp;
      for (std::size_t j = 0; j < 4; ++j) tmp[j] = x[j] + 0.5 * dt * k1[j];
      const auto k2 = f(tmp, t + 0.5 * dt, nullptr);
      for (std::size_t j = 0; j < 4; ++j) tmp[j] = x[j] + 0.5 * dt * k2[j];
      const auto k3 = f(tmp, t + 0.5 * dt, nullptr);
      for (std::size_t j = 0; j < 4; ++j) tmp[j] = x[j] + dt * k3[j];
      const auto k4 = f(tmp, t + dt, nullptr);
      for (std::size_t j = 0; j < 4; ++j) x[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    return out;
  }
};

struct ErrorTrace {
  std::vector<double> e;
  void operator()(const ehs::Sample& s) { e.push_back(s.signals.e_m); }
};

void compare_case(bool nn, double golden_window_m) {
  ehs::Scenario s = ehs::paper_scenario(nn);
  s.sim.integrator = ehs::integrator_of<ehs::Rk4Integrator>();  // the flat loop's method and step
  ErrorTrace lib;
  const auto out = ehs::run_scenario(s, lib);
  const auto flat = Flat{nn}.errors(1e-5, 40.0, 100);
  ASSERT_EQ(lib.e.size(), flat.size());
  double d = 0.0;
  for (std::size_t i = 0; i < flat.size(); ++i) d = std::max(d, std::abs(lib.e[i] - flat[i]));
  // Same equations, same RK4; only the grouping of floating-point operations differs.
  EXPECT_LT(d, 1e-8) << "max |e_lib − e_flat| = " << d << " m";
  // Golden: measured with this implementation (tolerance 1 µm, against the paper's 2.27 / 2.83 mm).
  ASSERT_EQ(out.metrics.windows.size(), 1u);
  EXPECT_NEAR(out.metrics.windows[0].max_abs_error_m, golden_window_m, 1e-6);
}

TEST(IndependentReference, ProposedAgreesOver40s) { compare_case(true, 2.1254e-3); }
TEST(IndependentReference, WithoutNnAgreesOver40s) { compare_case(false, 2.3457e-3); }

}  // namespace
