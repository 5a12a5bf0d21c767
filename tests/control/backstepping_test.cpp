#include "ehs/core/control/backstepping.hpp"
#include "ehs/core/control/aux_backstepping.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/reference/sinusoid.hpp"

namespace ehs {
namespace {

// The paper's plant with a wide spool (no saturation unless a test narrows it).
ActuatorParams wide_plant() {
  ActuatorParams p;
  p.stiffness_n_m = 500.0;  // so that the k terms are exercised too
  p.load_force_n = 20.0;
  p.spool = {-1.0, 1.0};
  return p;
}

TEST(Backstepping, StagesByHand) {
  ActuatorParams p;  // the paper's: m = 3, b = 2200, k = 0, A_p = 2.01e-4, F_L = 0
  BacksteppingConfig c;
  c.c1_per_s = 10.0;
  c.c2_per_s = 100.0;
  c.c3_per_s = 1000.0;
  const BacksteppingModel model(c, p);
  // At rest at y = 1 mm with y_d = 2 mm (ẏ_d = ÿ_d = y_d''' = 0), p_L = 0:
  // z1 = −1e-3, α1 = −c1 z1 = 0.01, z2 = 0 − 0.01 = −0.01, a = 0
  // α̇1 = −c1 ż1 = 0 (ż1 = ẏ − ẏ_d = 0); α2 = (m/A)(0 + c2·0.01 + 1e-3) + 0 = (3/2.01e-4)·1.001
  //    = 14940.298... Pa; z3 = −α2
  const BacksteppingStages s = model.stages({1e-3, 0.0, 0.0}, {2e-3, 0.0, 0.0, 0.0});
  EXPECT_NEAR(s.z1_m, -1e-3, 1e-18);
  EXPECT_NEAR(s.z2_m_s, -0.01, 1e-17);
  EXPECT_NEAR(s.alpha2_pa, 3.0 / 2.01e-4 * 1.001, 1e-9);
  EXPECT_NEAR(s.z3_pa, -s.alpha2_pa, 1e-12);
  // α̈1 = −c1 (a − ÿ_d) = 0, ż2 = a − α̇1 = 0 → α̇2 = (m/A)(0 − 0 − ż1) + 0 = 0
  EXPECT_NEAR(s.dalpha2_pa_s, 0.0, 1e-12);
}

// Along the nominal, unsaturated closed loop, V = ½(z1² + z2² + z3²) has
// V̇ = −c1 z1² − c2 z2² − c3 z3² (backstepping.hpp). Checked by a centred finite difference
// of V along the true trajectory, a second method independent of the analytic α̇'s.
TEST(Backstepping, LyapunovDerivativeIsNegativeDefiniteOnTheNominalPlant) {
  const ActuatorParams p = wide_plant();
  const Actuator plant(p);
  BacksteppingConfig c;
  const Backstepping ctrl(c, p);
  const Sinusoid ref(SinusoidParams{0.028, 0.0245, 0.3, 0.2});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> dy(-5e-3, 5e-3), dv(-0.02, 0.02), dp(-5e5, 5e5), dt(0.0, 10.0);
  auto V = [&](const State& x, double t) {
    const auto s = ctrl.model().stages(measure(x), ref.sample(t));
    return 0.5 * (s.z1_m * s.z1_m + s.z2_m_s * s.z2_m_s + s.z3_pa * s.z3_pa);
  };
  for (int trial = 0; trial < 200; ++trial) {
    const double t = dt(rng);
    const auto r = ref.sample(t);
    const State x{r.y_m + dy(rng), r.dy_m_s + dv(rng), 2e5 + dp(rng)};
    Backstepping::StateVector xc{}, dxc{};
    ControlSignals sig;
    ctrl.evaluate(measure(x), r, xc, dxc, sig);
    // Hold u over ±h and step the plant exactly enough (central difference, O(h²)).
    const double h = 1e-7;
    StateDerivative d;
    plant.derivatives(x, sig.u_m, d);
    const State xp{x.y_m + h * d.dy_m_s, x.v_m_s + h * d.dv_m_s2, x.p_L_pa + h * d.dp_L_pa_s};
    const State xm{x.y_m - h * d.dy_m_s, x.v_m_s - h * d.dv_m_s2, x.p_L_pa - h * d.dp_L_pa_s};
    const double vdot = (V(xp, t + h) - V(xm, t - h)) / (2 * h);
    const auto s = ctrl.model().stages(measure(x), r);
    const double want = -c.c1_per_s * s.z1_m * s.z1_m - c.c2_per_s * s.z2_m_s * s.z2_m_s -
                        c.c3_per_s * s.z3_pa * s.z3_pa;
    EXPECT_NEAR(vdot, want, 1e-5 * std::abs(want) + 1e-9) << "trial " << trial;
  }
}

// With the spool saturating, the compensated error z̄3 = z3 − λ still obeys
// dz̄3/dt = −c3 z̄3 − (A_p/m) z2 (aux_backstepping.hpp): checked by finite differences.
TEST(AuxBackstepping, CompensatedErrorIgnoresSaturation) {
  ActuatorParams p = wide_plant();
  p.spool = {-1e-4, 1e-4};  // saturates for nearly every state below
  const Actuator plant(p);
  BacksteppingConfig c;
  AuxBacksteppingConfig a;
  const AuxBackstepping ctrl(c, a, p);
  const Sinusoid ref(SinusoidParams{0.028, 0.0245, 0.3, 0.2});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> dy(-5e-3, 5e-3), dv(-0.02, 0.02), dp(-5e5, 5e5), dt(0.0, 10.0),
      dl(-1e5, 1e5);
  int saturated = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double t = dt(rng);
    const auto r = ref.sample(t);
    const State x{r.y_m + dy(rng), r.dy_m_s + dv(rng), 2e5 + dp(rng)};
    const AuxBackstepping::StateVector lam{dl(rng)};
    AuxBackstepping::StateVector dlam{};
    ControlSignals sig;
    ctrl.evaluate(measure(x), r, lam, dlam, sig);
    saturated += sat(sig.u_m, p.spool) != sig.u_m ? 1 : 0;
    const double h = 1e-7;
    StateDerivative d;
    plant.derivatives(x, sig.u_m, d);
    auto zbar = [&](double s) {
      const State xs{x.y_m + s * d.dy_m_s, x.v_m_s + s * d.dv_m_s2, x.p_L_pa + s * d.dp_L_pa_s};
      return ctrl.model().stages(measure(xs), ref.sample(t + s)).z3_pa - (lam[0] + s * dlam[0]);
    };
    const double rate = (zbar(h) - zbar(-h)) / (2 * h);
    const auto st = ctrl.model().stages(measure(x), r);
    const double want = -c.c3_per_s * sig.z_pa - p.piston_area_m2 / p.mass_kg * st.z2_m_s;
    EXPECT_NEAR(sig.z_pa, st.z3_pa - lam[0], 1e-9);
    EXPECT_NEAR(rate, want, 2e-5 * std::abs(want) + 1e-3) << "trial " << trial;
  }
  EXPECT_GT(saturated, 150);
}

TEST(AuxBackstepping, LambdaRateByHand) {
  BacksteppingConfig c;
  AuxBacksteppingConfig a;
  a.c_lambda_per_s = 50.0;
  a.mu_pa = 1e3;
  const AuxBackstepping ctrl(c, a, ActuatorParams{});
  // Inside |λ| < μ: the linear part only, −50·100 + 2e4 = 1.5e4 Pa/s.
  EXPECT_NEAR(ctrl.lambda_rate(100.0, 5.0, 2e4), 1.5e4, 1e-9);
  // At λ = 2e3 ≥ μ, z̄3 = 10, b_uΔu = 1e4: push = |10·1e4| + ½·1e8/50 = 1e5 + 1e6 = 1.1e6,
  // rate = −50·2e3 + 1e4 − 1.1e6/2e3 = −1e5 + 1e4 − 550 = −90550 Pa/s.
  EXPECT_NEAR(ctrl.lambda_rate(2e3, 10.0, 1e4), -90550.0, 1e-8);
  // Off by default (μ = inf).
  const AuxBackstepping off(c, AuxBacksteppingConfig{}, ActuatorParams{});
  EXPECT_NEAR(off.lambda_rate(2e3, 10.0, 1e4), -90000.0, 1e-8);
}

}  // namespace
}  // namespace ehs
