// The Simulink ode45 emulation of the paper's study (bench/simulink_ode45.hpp): its blocks hold
// their modes through a step, and at tight tolerances its Dormand-Prince integration with
// zero-crossing location converges to the window errors ehsctl's RK4 reference gives
// (tests/sim/independent_reference_test.cpp: 2.1254 mm and 2.3457 mm at dt = 1e-5 s; rk4 at
// dt = 1e-6 s gives 2.12507 mm with the NN term, docs/reproduction.md).
#include "bench/simulink_ode45.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "ehs/core/sim/scenario.hpp"

namespace ehs::study {
namespace {

TEST(SimulinkOde45, BlocksHoldTheirModesThroughAStep) {
  const Scenario sc = paper_scenario(false);
  const PaperLoop held(sc.plant, sc.config<RobustNnConfig>(), sc.reference, SimulinkSettings{});
  SimulinkSettings off;
  off.zc_sign = false;
  off.zc_saturation = false;
  const PaperLoop free(sc.plant, sc.config<RobustNnConfig>(), sc.reference, off);
  // At rest at t = 0: y_d = 28 − 24.5 = 3.5 mm, e = 3.5 mm, r = k_e e = 3.5e-3 m/s, p_Ld ≈ k_r r
  // = 2.8e5 Pa, so z < 0, v > 0 and u = v/√p_s ≫ u_u: the free loop saturates, sat(u) = 7.9 mm.
  const PaperLoop::X x{0.0, 0.0, 0.0, 0.0};
  PaperLoop::X d_free{}, d_held{};
  PaperLoop::Signals g{};
  free.rates(0.0, x, {}, d_free, &g);
  EXPECT_GT(g[0], 0.0);  // v
  EXPECT_GT(g[1], 0.0);  // u − u_u
  // ṗ_L = 4β_e/V_t · C_d ω u_u √(p_s/ρ) at p_L = ẏ = 0.
  const auto& p = sc.plant;
  const double flow_at_limit = p.discharge_coeff * p.area_gradient_m * p.spool.upper_m *
                               std::sqrt(p.supply_pressure_pa / p.oil_density_kg_m3);
  EXPECT_NEAR(d_free[2], 4.0 * p.bulk_modulus_pa / p.half_volume_m3 * flow_at_limit, 1e-6 * d_free[2]);
  // The held loop's modes at that point are the free loop's choices: the same rates.
  const PaperLoop::Modes m = held.modes_at(0.0, x);
  EXPECT_EQ(m.sat, 1);
  EXPECT_EQ(m.s_u, 1.0);
  EXPECT_EQ(m.s_v, 1.0);
  held.rates(0.0, x, m, d_held);
  EXPECT_EQ(d_held[2], d_free[2]);
  // Held in the linear region and with sgn sat(u) = −1 (the modes of a step that began there),
  // the Saturation passes u through and the valve meters as for a negative spool: the flow
  // carries u, and the root √(p_s + p_L) at p_L = 0 is still √p_s.
  PaperLoop::Modes lin = m;
  lin.sat = 0;
  lin.s_u = -1.0;
  held.rates(0.0, x, lin, d_held);
  const double u = g[1] + p.spool.upper_m;
  EXPECT_NEAR(d_held[2] / d_free[2], u / p.spool.upper_m, 1e-9);
  lin.s_v = -1.0;  // θ_z0 = √(p_s + p_L): the same at p_L = 0
  held.rates(0.0, x, lin, d_held);
  EXPECT_NEAR(d_held[2] / d_free[2], u / p.spool.upper_m, 1e-9);
}

TEST(SimulinkOde45, ConvergesToTheReferenceAtATightTolerance) {
  SimulinkSettings tight;
  tight.rel_tol = 1e-5;   // with the automatic absolute tolerance
  tight.zc_sign = false;  // on the Sign blocks the run crawls at the first reversal (the study's table)
  for (const bool nn : {true, false}) {
    const Scenario sc = paper_scenario(nn);
    const PaperLoop loop(sc.plant, sc.config<RobustNnConfig>(), sc.reference, tight);
    const SimulinkResult r = simulate_like_simulink(loop);
    ASSERT_TRUE(r.finite);
    ASSERT_STREQ(r.stopped, "");
    EXPECT_GT(r.zero_crossings, 0u);
    EXPECT_NEAR(r.window_max_abs_error_m, nn ? 2.12507e-3 : 2.3457e-3, 2e-6) << (nn ? "with NN" : "without NN");
    EXPECT_NEAR(r.window_max_abs_error_1ms_m, r.window_max_abs_error_m, 2e-6);
  }
}

}  // namespace
}  // namespace ehs::study
