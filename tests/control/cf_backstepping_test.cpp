// The paper's law carried through the spool (cf_backstepping.hpp): the command filter, the
// spool step, the compensating signal and the disturbance observer at a state, by hand; the law
// reduces to the paper's when the filter holds exactly what the pressure stage asks for; and the
// observer removes a constant load's steady error, which the paper's law keeps.
#include "ehs/core/control/cf_backstepping.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

namespace ehs {
namespace {

ActuatorParams first_order_valve() {
  ActuatorParams p;  // Table I
  p.valve_dynamics = parse_valve_dynamics("first_order");
  p.valve_time_constant_s = 1.6e-3;
  return p;
}

DisturbanceObserverConfig observer_off() {
  DisturbanceObserverConfig c;
  c.enabled = false;
  return c;
}

RobustNnConfig paper_without_nn() {
  RobustNnConfig c;  // Section V's gains
  c.nn_enabled = false;
  return c;
}

TEST(CfBackstepping, GainsFromThePlant) {
  const CfBackstepping law(paper_without_nn(), CommandFilterConfig{}, observer_off(), first_order_valve());
  // g k_q = (4 · 7e8/1.74e-5) · 0.62 · 2.04e-5/√850 = 6.981057e7; k_ξ = g k_q k_z, k_z = 1.5e-4.
  EXPECT_NEAR(law.pressure_flow_gain() / 69810568.89276856, 1.0, 1e-12);
  EXPECT_NEAR(law.compensation_rate_per_s() / 10471.585333915284, 1.0, 1e-12);
  EXPECT_EQ(law.spool_time_constant_s(), 1.6e-3);
  // A second-order spool is inverted as its first-order equivalent 2ζ/ω_n.
  ActuatorParams p = first_order_valve();
  p.valve_dynamics = parse_valve_dynamics("second_order");
  p.valve_natural_frequency_hz = 50.0;
  p.valve_damping_ratio = 0.5;
  EXPECT_NEAR(CfBackstepping(paper_without_nn(), CommandFilterConfig{}, observer_off(), p).spool_time_constant_s(),
              1.0 / (2.0 * std::numbers::pi * 50.0), 1e-15);
  EXPECT_EQ(CfBackstepping(paper_without_nn(), CommandFilterConfig{}, observer_off(), ActuatorParams{}).spool_time_constant_s(), 0.0);
}

TEST(CfBackstepping, LawByHand) {
  const CfBackstepping law(paper_without_nn(), CommandFilterConfig{}, observer_off(), first_order_valve());
  // y = y_d, ẏ = ẏ_d: e = r = 0, so p_Ld = 0 (18) and z = p_L = 5e4 Pa; ξ = 2e4 Pa: z̄ = 3e4 Pa.
  //   v = −k_z z̄ − ρ_z² z̄/(ρ_z|z̄| + ε_z) − k_z ξ = −4.5 − (1 − 3.3e-11) − 3 = −8.4999999999667
  //   θ_z0 (v < 0) = √(p_s + p_L) = √4.05e6 = 2012.46118;  x_vd = v/θ_z0 = −4.2236840e-3 m
  //   filter, ω_f = 200, ζ_f = 1, x_c = (−2e-3 m, −0.5 m/s):
  //     ẋ_c1 = −0.5;  ẋ_c2 = 4e4 (x_vd + 2e-3) + 400 · 0.5 = 111.052642
  //   spool, τ = 1.6e-3 s, k_s = 625 /s, x̂_v = −1.5e-3 m:
  //     u = −1.5e-3 + 1.6e-3 (−0.5 − 625 · 0.5e-3) = −2.8e-3 m;  dx̂_v/dt = (u − x̂_v)/τ = −0.8125 m/s
  //   ξ̇ = −k_ξ ξ + g k_q (θ_z0 x_c1 − v) = −10471.585 · 2e4 + 6.9810569e7 · 4.475077 = 1.0297601e8 Pa/s
  CfBackstepping::StateVector dx{};
  ControlSignals out;
  law.evaluate({0.02, 0.001, 5e4}, {0.02, 0.001, 0.0, 0.0}, {0.0, -2e-3, -0.5, -1.5e-3, 2e4}, dx, out);
  EXPECT_NEAR(out.v, -8.499999999966667, 1e-12);
  EXPECT_NEAR(out.theta_z0, 2012.4611797498108, 1e-9);
  EXPECT_NEAR(out.own[0], -0.004223683957483039, 1e-15);  // x_vd
  EXPECT_NEAR(out.u_m, -2.8e-3, 1e-15);
  EXPECT_EQ(dx[0], 0.0);  // no NN
  EXPECT_NEAR(dx[1], -0.5, 1e-15);
  EXPECT_NEAR(dx[2], 111.05264170067845, 1e-9);
  EXPECT_NEAR(dx[3], -0.8125, 1e-12);
  EXPECT_NEAR(dx[4] / 102976009.2420072, 1.0, 1e-9);
  EXPECT_EQ(out.z_pa, 5e4);
  EXPECT_EQ(out.own[3], 2e4);  // ξ
}

TEST(CfBackstepping, WithAFilterThatHoldsTheCommandItIsThePapersLaw) {
  // x_c1 = x_vd, x̂_v = x_c1, ξ = 0 and a direct spool: u is the paper's u = v/θ_z0, and ŵ's
  // rate is (27)'s on z, with the NN on.
  const RobustNnConfig paper;  // Section V, with the NN
  const ActuatorParams plant;
  const RobustNnBackstepping reference(paper, plant);
  const CfBackstepping law(paper, CommandFilterConfig{}, observer_off(), plant);
  const Measurement m{0.0200, 0.0011, 5e4};  // z ≈ 1.4e4 Pa: u ≈ −1.4 mm, inside the limits
  const ReferenceSample ref{0.0203, 0.0012, -0.1, 0.0};
  RobustNnBackstepping::StateVector dr{};
  ControlSignals sr;
  reference.evaluate(m, ref, {2.5}, dr, sr);
  CfBackstepping::StateVector dx{};
  ControlSignals out;
  law.evaluate(m, ref, {2.5, sr.u_m, 0.0, sr.u_m, 0.0}, dx, out);
  EXPECT_NEAR(out.u_m, sr.u_m, 1e-15);
  EXPECT_NEAR(out.v, sr.v, 1e-12);
  EXPECT_NEAR(dx[0], dr[0], 1e-15 * std::abs(dr[0]));
  EXPECT_NEAR(dx[2], 0.0, 1e-9);  // at rest on its input
  EXPECT_NEAR(dx[4], 0.0, 1e-3);  // no filter error, nothing to compensate
}

TEST(CfBackstepping, RefusesBadFiltersAndNonFiniteInputs) {
  CommandFilterConfig f;
  f.natural_frequency_rad_s = 0.0;
  EXPECT_THROW(CfBackstepping(RobustNnConfig{}, f, DisturbanceObserverConfig{}, ActuatorParams{}), std::invalid_argument);
  f = CommandFilterConfig{};
  f.damping_ratio = -1.0;
  EXPECT_THROW(CfBackstepping(RobustNnConfig{}, f, DisturbanceObserverConfig{}, ActuatorParams{}), std::invalid_argument);
  DisturbanceObserverConfig o;
  o.pressure_bandwidth_rad_s = 0.0;
  EXPECT_THROW(CfBackstepping(RobustNnConfig{}, CommandFilterConfig{}, o, ActuatorParams{}), std::invalid_argument);
  // In sampled mode each observer is an explicit Euler step: L T_s ≤ 0.5, checked when on.
  o = DisturbanceObserverConfig{};
  o.pressure_bandwidth_rad_s = 100.0;
  check::Problems sampled;
  o.check_sample_time(1e-2, sampled);  // 0.5/T_s = 50 rad/s
  ASSERT_EQ(sampled.items().size(), 1u);
  EXPECT_EQ(sampled.items()[0].field, "disturbance_observer.pressure_bandwidth_rad_s");
  o.enabled = false;
  check::Problems off;
  o.check_sample_time(1e-2, off);
  EXPECT_TRUE(off.empty());
  const CfBackstepping law(RobustNnConfig{}, CommandFilterConfig{}, DisturbanceObserverConfig{}, ActuatorParams{});
  CfBackstepping::StateVector dx{1, 1, 1, 1, 1, 1, 1};
  ControlSignals out;
  law.evaluate({std::nan(""), 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}, {}, dx, out);
  EXPECT_FALSE(out.measurement_ok);
  EXPECT_EQ(dx, (CfBackstepping::StateVector{}));
}

TEST(CfBackstepping, DisturbanceObserversByHand) {
  DisturbanceObserverConfig o;
  o.motion_bandwidth_rad_s = 30.0;
  o.pressure_bandwidth_rad_s = 30.0;
  const CfBackstepping with(paper_without_nn(), CommandFilterConfig{}, o, first_order_valve());
  const CfBackstepping without(paper_without_nn(), CommandFilterConfig{}, observer_off(), first_order_valve());
  // m/A_p = 3/2.01e-4 = 14925.373134 Pa·s/m; θ_z1 = V_t √ρ/(4 β_e C_d ω) = 1.432447860e-8 (eq. 4).
  // e = 3e-4 m, ė = 2e-4 m/s, r = ė + k_e e = 5e-4 m/s (k_e = 1), q_r = 1000 Pa:
  //   f̂_r = q_r + L (m/A_p) r = 1000 + 30 · 14925.373134 · 5e-4 = 1223.880597 Pa
  //   dq_r/dt = −L (g + f̂_r), g = −e − p_L: 30 (3e-4 + 5e4 − 1223.880597) = 1463283.59109 Pa/s
  // and p_Ld is the law's without the observers plus f̂_r. Then with (18) by hand,
  //   |r|_ξ = √(r² + ξ) − √ξ = 1.18034e-4, p_Ld = k_r r + ρ_r² r/(ρ_r |r|_ξ + ε_r) + f̂_r = 58132.34 Pa
  //   z = p_L − p_Ld = −8132.339816 Pa, q_z = 2 m·√Pa:
  //   f̂_z = q_z + L θ_z1 z = 2 − 3.49e-3 = 1.996505254
  //   dq_z/dt = −L (r + θ_z0 x̂_v + f̂_z), θ_z0 = √(p_s − p_L) for x̂_v = 1 mm > 0:
  //           = −30 (5e-4 + 1987.4607 · 1e-3 + 1.996505) = −119.533978
  // and v is (25)'s bracket on z (no ξ, no NN) minus f̂_z.
  EXPECT_NEAR(with.observers().motion.inertia(), 14925.373134328358, 1e-8);
  EXPECT_NEAR(with.observers().pressure.inertia() / 1.432447859773259e-08, 1.0, 1e-12);
  const Measurement m{0.0200, 0.0010, 5e4};
  const ReferenceSample ref{0.0203, 0.0012, 0.0, 0.0};
  const CfBackstepping::StateVector xc{0.0, 0.0, 0.0, 1e-3, 0.0, 1000.0, 2.0};
  CfBackstepping::StateVector dx{}, dx0{};
  ControlSignals out, out0;
  with.evaluate(m, ref, xc, dx, out);
  without.evaluate(m, ref, xc, dx0, out0);
  EXPECT_NEAR(out.own[4], 1223.8805970149253, 1e-9);  // f̂_r
  EXPECT_NEAR(out.p_Ld_pa - out0.p_Ld_pa, 1223.8805970149253, 1e-6);
  EXPECT_NEAR(out.z_pa, -8132.339815691557, 1e-6);
  EXPECT_NEAR(dx[5] / 1463283.591089552, 1.0, 1e-12);
  EXPECT_NEAR(out.own[5], 1.996505254170819, 1e-12);  // f̂_z
  EXPECT_NEAR(dx[6], -119.53397836817994, 1e-9);
  EXPECT_NEAR(out.v - with.paper_law().robust_term(out.z_pa), -1.996505254170819, 1e-12);
  EXPECT_EQ(out0.own[4], 0.0);
  EXPECT_EQ(out0.own[5], 0.0);
  EXPECT_EQ(dx0[5], 0.0);
  EXPECT_EQ(dx0[6], 0.0);
  // With the friction feed-forward on, p_k = F_f(ẏ_d)/A_p goes into g: dq_r/dt drops by L p_k.
  ActuatorParams fr = first_order_valve();
  fr.friction = parse_friction_model("stribeck");  // F_S = 40 N, F_C = 25 N, v_S = 5 mm/s
  RobustNnConfig ff = paper_without_nn();
  ff.friction_compensation = true;
  const CfBackstepping with_ff(ff, CommandFilterConfig{}, o, fr);
  with_ff.evaluate(m, ref, xc, dx0, out0);
  const double p_k = with_ff.paper_law().friction_pressure(ref.dy_m_s);
  EXPECT_GT(p_k, 1e5);  // ≈ 39 N/2.01e-4 m² at ẏ_d = 1.2 mm/s
  EXPECT_NEAR(dx0[5], dx[5] - 30.0 * p_k, 1e-6 * std::abs(dx[5]));
}

// The paper's plant (a direct spool) held at y_d = 10 mm against a constant 20 N load, with
// k_e = 10 /s and ε_r = 1 Pa·m/s (the rig preset's). At rest, by hand:
//   p_L = F_L/A_p = 99502 Pa (eq. 1), and the valve must pass the leakage C_tl p_L (eq. 2):
//   x_v = C_tl p_L/(C_d ω √((p_s − p_L)/ρ)) = 2.9034e-3 m, so v = θ_z0 x_v = 5.7341 (θ_z0 =
//   √(p_s − p_L)), which (25) gives at z = −(v − ρ_z)/k_z = −31560 Pa (its relay at ρ_z = 1);
//   p_Ld = p_L − z = 131063 Pa, and (18), k_r r + ρ_r² r/(ρ_r |r|_ξ + ε_r) = p_Ld, solved by
//   bisection: r = 1.56763e-3 m/s, a steady error e = r/k_e = 0.157 mm.
// With the observers f̂_r → f_r = p_L + e (eq. 13 at rest) and f̂_z → f_z, and the error goes
// to zero at the outer loop's k_e. (Table I's leakage lets the valve hold at most about
// 2.7e5 Pa at rest, 55 N: the load stays below that.)
TEST(CfBackstepping, DisturbanceObserverRemovesAConstantLoadsError) {
  ActuatorParams truth;
  truth.load_force_n = 20.0;
  const Actuator plant(truth);
  const auto final_error = [&](const DisturbanceObserverConfig& o, double* f_hat) {
    RobustNnConfig c = paper_without_nn();
    c.k_e = 10.0;
    c.eps_r = 1.0;
    const CfBackstepping law(c, CommandFilterConfig{}, o, ActuatorParams{});
    Actuator::StateVector x{10e-3, 0.0, 0.0};
    CfBackstepping::StateVector xc = law.initial_state();
    const ReferenceSample ref{10e-3, 0.0, 0.0, 0.0};
    const double dt = 1e-5;
    ControlSignals out;
    for (int k = 0; k < 300000; ++k) {
      CfBackstepping::StateVector dxc{};
      law.evaluate(Actuator::measure(x), ref, xc, dxc, out);
      Actuator::StateVector k1, k2, k3, k4, tmp;
      const double t = static_cast<double>(k) * dt;
      plant.derivatives(t, x, out.u_m, k1);
      for (std::size_t i = 0; i < 3; ++i) tmp[i] = x[i] + 0.5 * dt * k1[i];
      plant.derivatives(t, tmp, out.u_m, k2);
      for (std::size_t i = 0; i < 3; ++i) tmp[i] = x[i] + 0.5 * dt * k2[i];
      plant.derivatives(t, tmp, out.u_m, k3);
      for (std::size_t i = 0; i < 3; ++i) tmp[i] = x[i] + dt * k3[i];
      plant.derivatives(t, tmp, out.u_m, k4);
      for (std::size_t i = 0; i < 3; ++i) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      for (std::size_t i = 0; i < xc.size(); ++i) xc[i] += dt * dxc[i];
    }
    *f_hat = out.own[4];
    return ref.y_m - x[0];
  };
  double f_hat = 0.0;
  const double e_without = final_error(observer_off(), &f_hat);
  EXPECT_EQ(f_hat, 0.0);
  const DisturbanceObserverConfig o;  // both observers at 30 rad/s
  const double e_with = final_error(o, &f_hat);
  EXPECT_NEAR(e_without, 1.56763e-4, 0.01e-4) << "the load pushes y back: e = y_d − y > 0";
  EXPECT_LT(std::abs(e_with), 1e-3 * std::abs(e_without)) << e_with << " m against " << e_without << " m";
  EXPECT_NEAR(f_hat / (20.0 / 2.01e-4), 1.0, 1e-3);
}

}  // namespace
}  // namespace ehs
