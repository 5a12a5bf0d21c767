// Adaptive robust control (Yao, Bu, Reedy, Chiu 2000): the law and the adaptation's rates at a
// state, by hand; the discontinuous projection at each bound; and, in closed loop on the
// paper's plant with a heavier load and a push the nominal model does not know, the estimates
// moving toward the truth and the error shrinking as they do.
#include "ehs/core/control/arc.hpp"
#include "ehs/core/model/two_chamber.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace ehs {
namespace {

// The gains the hand computations below use (the first defaults; the shipped ones are the
// benchmark's, which make the numbers less legible): k_1 = 30, k_2 = 300, Γ_d = 3e3, margin 1.5.
ArcConfig hand_config() {
  ArcConfig c;
  c.k1_per_s = 30.0;
  c.k2_n_s_m = 300.0;
  c.k3_per_s = 150.0;
  c.gamma_disturbance = 3e3;
  c.robust_margin = 1.5;
  return c;
}

// Table I's plant, hand_config()'s gains (k_1 = 30, k_2 = 300, k_3 = 150, Γ = 1e3, 1e6, 3e3,
// 3e3, v_f = 1e-3), y = 20 mm, ẏ = 10 mm/s, p_L = 1 bar; y_d = 21 mm, ẏ_d = 12 mm/s,
// ÿ_d = 0.05 m/s², y_d''' = 0.1 m/s³; θ̂ = [3.5 kg, 2000 N·s/m, 20 N, 15 N]:
//   z_1 = −1e-3, ż_1 = −2e-3, ẋ_2eq = 0.012 + 0.03 = 0.042, z_2 = 0.010 − 0.042 = −0.032 m/s
//   ẍ_2eq = 0.05 + 30·2e-3 = 0.11 m/s², S_f = tanh(10) = 0.99999999588
//   F_a = 3.5·0.11 + 2000·0.01 + 20·S_f − 15 = 25.3849999 N, F_s = −300·(−0.032) = 9.6 N
//   z_3 = A_p p_L − F_Ld = 20.1 − 34.985 = −14.8849999 N
//   θ̂̇ = −Γ φ z_2, φ = [0.11, 0.01, S_f, −1]: [3.52, 320, 95.9999996, −96]
//   ÿ̂ = (20.1 − 20 − 20 S_f + 15)/3.5 = −1.39999998 m/s²
//   Ḟ_Ldc = θ̂_m (0.1 − 30(ÿ̂ − 0.05)) + θ̂_b ÿ̂ + θ̂_f S_f' ÿ̂ − k_2 (ÿ̂ − 0.11) + θ̂̇ᵀφ = −1998.81 N/s
//   ∂F_Ld/∂ẏ = θ̂_b + θ̂_f S_f' − k_2 − θ̂_m k_1 = 2000 + 20·(1 − S_f²)/1e-3 − 300 − 105 = 1595.00016
//   k_3s = 150 + 1.5 · 1595.00016/3.5 = 833.5715 /s
//   Q_Ld = A_p ẏ + C_tl p_L + (Ḟ_Ldc − k_3s z_3 − 9000 z_2) / (4β_e/V_t · A_p) = 4.84071e-6 m³/s
//   u = Q_Ld √ρ / (C_d ω √(p_s − p_L)) = 5.6502122 mm
TEST(Arc, LawAndAdaptationByHand) {
  const Arc arc(hand_config(), ActuatorParams{});
  Arc::StateVector dth{};
  ControlSignals out;
  arc.evaluate({20e-3, 10e-3, 1e5}, {21e-3, 12e-3, 0.05, 0.1}, {3.5, 2000.0, 20.0, 15.0}, dth, out);
  EXPECT_NEAR(out.own[0], 25.384999917553856, 1e-10);   // F_a
  EXPECT_NEAR(out.own[1], 9.6, 1e-12);                  // F_s
  EXPECT_NEAR(out.own[2], -14.884999917553863, 1e-10);  // z_3
  EXPECT_NEAR(dth[0], 3.52, 1e-11);
  EXPECT_NEAR(dth[1], 320.0, 1e-9);
  EXPECT_NEAR(dth[2], 95.99999960425856, 1e-9);
  EXPECT_NEAR(dth[3], -96.0, 1e-9);
  EXPECT_NEAR(out.u_m, 0.005650212197553926, 1e-12);
  EXPECT_NEAR(out.e_m, 1e-3, 1e-16);
  EXPECT_NEAR(out.r_m_s, 2e-3, 1e-16);
  EXPECT_NEAR(out.p_Ld_pa, (25.384999917553856 + 9.6) / 2.01e-4, 1e-4);
}

// The same state on a nominal plant with two chambers (A_A = 2.01e-4, A_B = 1.2252e-4 m²,
// V_A0 = V_B0 = 2.871e-6 m³, L = 58 mm, C_i = 1.7e-13, C_e = 0, p_T = 0): the motion step is
// the lumped one's, so the force rate asked for is Ḟ_d = Ḟ_Ldc − k_3s z_3 − k_1 k_2 z_2
// = −1998.81 + 833.5715·14.885 + 288 = 10696.8987 N/s, and the spool comes from the chambers:
//   α = 0.609552, p_A = (p_L + α³ p_s)/(1 + α³) = 820172.26 Pa, p_B = (p_A − p_L)/α = 1181477.50 Pa
//   V_A = V_A0 + A_A y = 6.891e-6, V_B = V_B0 + A_B (L − y) = 7.52676e-6 m³
//   Ḟ_free = β(A_A/V_A (−A_A ẏ − C_i(p_A − p_B)) − A_B/V_B (A_B ẏ + C_i(p_A − p_B))) = −53046.665 N/s
//   Ḟ_d − Ḟ_free = 63743.564 > 0: x_v ≥ 0, R_A = √(p_s − p_A) = 1783.207, R_B = √p_B = 1086.958
//   x_v = 63743.564 / (β C_d ω √(2/ρ) (A_A R_A/V_A + A_B R_B/V_B)) = 2.1292929 mm
TEST(Arc, TwoChamberSpoolByHand) {
  ActuatorParams p;
  p.cylinder = CylinderModel::of<TwoChamberCylinder<>>();
  p.area_a_m2 = 2.01e-4;
  p.area_b_m2 = 1.2252e-4;
  p.stroke_m = 0.058;
  p.internal_leakage_m3_s_pa = 1.7e-13;
  const Arc arc(hand_config(), p);
  Arc::StateVector dth{};
  ControlSignals out;
  arc.evaluate({20e-3, 10e-3, 1e5}, {21e-3, 12e-3, 0.05, 0.1}, {3.5, 2000.0, 20.0, 15.0}, dth, out);
  EXPECT_NEAR(out.own[2], -14.884999917553863, 1e-10);  // z_3: the motion step is the lumped one's
  EXPECT_NEAR(out.u_m, 0.0021292928897867053, 1e-12);
  EXPECT_NEAR(out.theta_z0, 1783.2071512354637, 1e-9);  // R_A
}

// Through a 100 Hz spool (first order, τ = 1.6 ms; [command_filter]'s ω_f = 200 rad/s, ζ_f = 1,
// k_s = 1/τ = 625 /s), at the first test's state with ξ = 100 N and x_c1 = 1 mm,
// x_c2 = 0.2 m/s, x̂_v = 0.5 mm: the force loop feeds back z̄_3 = z_3 − ξ, so the force rate
// asked for rises by k_3s ξ = 83357.15 N/s and the spool asked for by that over
//   G = A_p (4β_e/V_t) C_d ω/√ρ · √(p_s − p_L) = 27710830.256 N/(s·m):
//   x_vd = 5.6502122 mm + 83357.15/G = 8.6583195 mm (past the 7.9 mm limit, which the filter clips)
//   ẋ_c1 = x_c2 = 0.2,  ẋ_c2 = 200²(7.9e-3 − 1e-3) − 2·200·0.2 = 196
//   u = x̂_v + τ(x_c2 − k_s(x̂_v − x_c1)) = 0.5e-3 + 1.6e-3(0.2 + 0.3125) = 1.32 mm
//   dx̂_v/dt = (u − x̂_v)/τ = 0.5125,  ξ̇ = −k_3s ξ + G (x_c1 − x_vd) = −295575.5407 N/s
TEST(Arc, ThroughTheSpoolByHand) {
  ActuatorParams p;
  p.valve_dynamics = ValveDynamics::of<FirstOrderSpool<>>();
  p.valve_time_constant_s = 1.6e-3;
  const Arc arc(hand_config(), p);
  ASSERT_TRUE(arc.steps_through_spool());
  Arc::StateVector dth{};
  ControlSignals out;
  arc.evaluate({20e-3, 10e-3, 1e5}, {21e-3, 12e-3, 0.05, 0.1}, {3.5, 2000.0, 20.0, 15.0, 1e-3, 0.2, 0.5e-3, 100.0},
               dth, out);
  EXPECT_NEAR(out.own[3], 0.008658319466577484, 1e-12);  // x_vd
  EXPECT_NEAR(out.own[4], 100.0, 0.0);                   // ξ
  EXPECT_NEAR(dth[4], 0.2, 1e-15);
  EXPECT_NEAR(dth[5], 196.0, 1e-9);
  EXPECT_NEAR(out.u_m, 1.32e-3, 1e-15);
  EXPECT_NEAR(dth[6], 0.5125, 1e-12);
  EXPECT_NEAR(dth[7], -295575.54070902325, 1e-6);
  EXPECT_NEAR(dth[0], 3.52, 1e-11);  // the adaptation is the motion step's, as without the spool
  // arc.spool_step = false: the spool asked for is the command, the step's states stand still.
  ArcConfig direct = hand_config();
  direct.spool_step = false;
  const Arc plain(direct, p);
  EXPECT_FALSE(plain.steps_through_spool());
  plain.evaluate({20e-3, 10e-3, 1e5}, {21e-3, 12e-3, 0.05, 0.1}, {3.5, 2000.0, 20.0, 15.0, 1e-3, 0.2, 0.5e-3, 100.0},
                 dth, out);
  EXPECT_NEAR(out.u_m, 0.005650212197553926, 1e-12);
  EXPECT_EQ(dth[4], 0.0);
  EXPECT_EQ(dth[7], 0.0);
}

// θ̂(0) is the nominal plant's; a component at a bound whose rate points outward stops there,
// one whose rate points back moves.
TEST(Arc, DiscontinuousProjection) {
  ActuatorParams p;
  p.load_force_n = 50.0;
  const Arc arc(hand_config(), p);
  EXPECT_EQ(arc.initial_state(), (Arc::StateVector{3.0, 2200.0, 0.0, -50.0}));
  EXPECT_EQ(arc.theta_min(), (std::array<double, 4>{1.0, 0.0, 0.0, -1050.0}));
  EXPECT_EQ(arc.theta_max(), (std::array<double, 4>{9.0, 7600.0, 300.0, 950.0}));
  // z_2 < 0 with φ = [ẍ_2eq > 0, ẏ > 0, S_f > 0, −1]: θ̂_m, θ̂_b, θ̂_f rise and θ̂_d falls.
  const Measurement m{20e-3, 10e-3, 1e5};
  const ReferenceSample ref{21e-3, 12e-3, 0.05, 0.1};
  Arc::StateVector dth{};
  ControlSignals out;
  arc.evaluate(m, ref, {9.0, 7600.0, 300.0, -1050.0}, dth, out);  // each at the bound it would cross
  EXPECT_EQ(dth, (Arc::StateVector{0.0, 0.0, 0.0, 0.0}));
  arc.evaluate(m, ref, {1.0, 0.0, 0.0, 950.0}, dth, out);  // each at the other bound: free to move in
  EXPECT_GT(dth[0], 0.0);
  EXPECT_GT(dth[1], 0.0);
  EXPECT_GT(dth[2], 0.0);
  EXPECT_LT(dth[3], 0.0);
  EXPECT_EQ(arc.project({20.0, -5.0, 400.0, 2000.0}), (Arc::StateVector{9.0, 0.0, 300.0, 950.0}));
}

TEST(Arc, RefusesBadGains) {
  ArcConfig c;
  c.mass_bound_scale = 1.0;
  EXPECT_THROW(Arc(c, ActuatorParams{}), std::invalid_argument);
  c = ArcConfig{};
  c.k3_per_s = 0.0;
  EXPECT_THROW(Arc(c, ActuatorParams{}), std::invalid_argument);
}

// Closed loop on eqs. (1)-(2), the true load 4.5 kg and a constant 20 N load against a nominal
// model of 3 kg and none: RK4 at 10 µs, the law evaluated at every step, its estimates advanced
// by Euler, over 4 s of 28 + 12 sin(2π·0.1 t − π/2) mm (the benchmark's paper task: at
// 0.5 Hz this amplitude asks for more flow than the valve passes). The mass estimate moves toward 4.5 kg,
// the disturbance estimate toward d = −F_L = −20 N, and the last second's error is below the
// first's.
TEST(Arc, EstimatesMoveTowardTheTruePlant) {
  ActuatorParams nominal;
  ActuatorParams truth = nominal;
  truth.mass_kg = 4.5;
  truth.load_force_n = 20.0;
  const Arc arc(hand_config(), nominal);
  const Actuator plant(truth);
  Actuator::StateVector x{16e-3, 0.0, 0.0};
  Arc::StateVector th = arc.initial_state();
  const double dt = 1e-5;
  const double w = 2.0 * M_PI * 0.1;
  double first_max = 0.0;
  double last_max = 0.0;
  for (int k = 0; k < 400000; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double ph = w * t - M_PI / 2.0;
    const ReferenceSample ref{28e-3 + 12e-3 * std::sin(ph), 12e-3 * w * std::cos(ph), -12e-3 * w * w * std::sin(ph),
                              -12e-3 * w * w * w * std::cos(ph)};
    Arc::StateVector dth{};
    ControlSignals out;
    arc.evaluate(Actuator::measure(x), ref, th, dth, out);
    const double u = out.u_m;
    Actuator::StateVector k1, k2, k3, k4, tmp;
    plant.derivatives(t, x, u, k1);
    for (std::size_t i = 0; i < 3; ++i) tmp[i] = x[i] + 0.5 * dt * k1[i];
    plant.derivatives(t + 0.5 * dt, tmp, u, k2);
    for (std::size_t i = 0; i < 3; ++i) tmp[i] = x[i] + 0.5 * dt * k2[i];
    plant.derivatives(t + 0.5 * dt, tmp, u, k3);
    for (std::size_t i = 0; i < 3; ++i) tmp[i] = x[i] + dt * k3[i];
    plant.derivatives(t + dt, tmp, u, k4);
    for (std::size_t i = 0; i < 3; ++i) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    for (std::size_t i = 0; i < 4; ++i) th[i] += dt * dth[i];
    th = arc.project(th);
    const double e = std::abs(ref.y_m - x[0]);
    if (t < 1.0) first_max = std::max(first_max, e);
    if (t >= 3.0) last_max = std::max(last_max, e);
  }
  EXPECT_GT(th[0], 3.1) << "θ̂_m = " << th[0] << " kg did not move from 3 kg toward 4.5 kg";
  EXPECT_LT(th[3], -10.0) << "θ̂_d = " << th[3] << " N did not move from 0 toward −20 N";
  EXPECT_LT(last_max, first_max) << "first second " << first_max << " m, last " << last_max << " m";
  EXPECT_LT(last_max, 1e-4);
}

}  // namespace
}  // namespace ehs
