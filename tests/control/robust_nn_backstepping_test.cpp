#include "ehs/core/control/robust_nn_backstepping.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace ehs {
namespace {

const RobustNnConfig kPaper{};  // Section V gains, ξ = 1e-6
const ActuatorParams kPlant{};  // Table I: p_s = 40 bar, the signed valve law

TEST(NominalPlant, PressureAndValveLawFollowThePlantUnlessOverridden) {
  // θ_z0 at p_L = 0 is √p_s: √50e5 = 2236.0680 for a 50 bar plant, √40e5 = 2000 with the
  // controller's own 40 bar.
  ActuatorParams p50 = kPlant;
  p50.supply_pressure_pa = 50e5;
  p50.valve_law = ValveLaw::unsigned_load_pressure;
  const RobustNnBackstepping follows(kPaper, p50);
  EXPECT_EQ(follows.supply_pressure_pa(), 50e5);
  EXPECT_EQ(follows.valve_law(), ValveLaw::unsigned_load_pressure);
  EXPECT_NEAR(follows.theta_z0_for(1.0, 0.0), 2236.0679774997896, 1e-9);
  // Unsigned law: p_s − p_L whatever the sign of v, √(50e5 − 1e6) = 2000.
  EXPECT_NEAR(follows.theta_z0_for(-1.0, 1e6), 2000.0, 1e-9);
  RobustNnConfig own = kPaper;
  own.supply_pressure_pa = 40e5;
  own.valve_law = ValveLaw::signed_load_pressure;
  const RobustNnBackstepping overridden(own, p50);
  EXPECT_NEAR(overridden.theta_z0_for(1.0, 0.0), 2000.0, 1e-12);
  // Signed law, v < 0: √(40e5 + 1e6) = 2236.07.
  EXPECT_NEAR(overridden.theta_z0_for(-1.0, 1e6), 2236.0679774997896, 1e-9);
  own.supply_pressure_pa = -1.0;
  EXPECT_THROW(RobustNnBackstepping(own, kPlant), std::invalid_argument);
}

TEST(VirtualPressure, Eq18ByHand) {
  const RobustNnBackstepping c(kPaper, kPlant);
  // r = 1e-3 m/s: |r|_ξ = 1e-3(√2 − 1) = 4.1421356e-4
  //   ρ_r|r|_ξ + ε_r = 4e3·4.1421356e-4 + 1e-3 = 1.6578542
  //   p_Ld = 8e7·1e-3 + 1.6e7·1e-3/1.6578542 = 80000 + 9651.0293 = 89651.0293 Pa
  EXPECT_NEAR(c.virtual_pressure(1e-3), 89651.02933801271, 1e-6);
  EXPECT_NEAR(c.virtual_pressure(-1e-3), -89651.02933801271, 1e-6);
  EXPECT_EQ(c.virtual_pressure(0.0), 0.0);
  // Far from 0 the robust term tends to ρ_r sgn(r) = 4000 Pa:
  // r = 1 m/s: 1.6e7/(4e3·(√(1+1e-6) − 1e-3) + 1e-3) = 4004.0 Pa (to 1e-3)
  EXPECT_NEAR(c.virtual_pressure(1.0) - 8e7, 4004.0, 0.01);
}

TEST(VirtualPressure, RobustTermPeaksNearZeroBecauseOfXi) {
  // g(r) = ρ_r² r/(ρ_r|r|_ξ + ε_r). For |r| ≪ √ξ = 1e-3, |r|_ξ ≈ r²/(2√ξ), so
  // g ≈ ρ_r² r/(ρ_r r²/(2√ξ) + ε_r), maximal where ρ_r r²/(2√ξ) = ε_r:
  //   r* = √(2√ξ ε_r/ρ_r) = √(2·1e-3·1e-3/4e3) = √5e-10 = 2.2361e-5 m/s
  //   g(r*) = ρ_r² r*/(2 ε_r) = 1.6e7·2.2361e-5/2e-3 = 1.7889e5 Pa   (≫ ρ_r = 4e3 Pa)
  const RobustNnBackstepping c(kPaper, kPlant);
  double best = 0.0, arg = 0.0;
  for (double lr = -8.0; lr <= -2.0; lr += 1e-4) {
    const double r = std::pow(10.0, lr);
    const double g = c.virtual_pressure(r) - kPaper.k_r * r;
    if (g > best) { best = g; arg = r; }
  }
  EXPECT_NEAR(best, 1.7889e5, 0.002 * 1.7889e5);
  EXPECT_NEAR(arg, 2.2361e-5, 0.01 * 2.2361e-5);
}

TEST(ControlLaw, Eq25ForAGivenState) {
  const RobustNnBackstepping c(kPaper, kPlant);
  // y = 10 mm, ẏ = 1 mm/s, p_L = 1e5 Pa; y_d = 12 mm, ẏ_d = 2 mm/s; ŵ = −2.
  const Measurement m{0.010, 0.001, 1e5};
  const ReferenceSample ref{0.012, 0.002, 0.0, 0.0};
  ControlSignals s;
  RobustNnBackstepping::StateVector dw{};
  c.evaluate(m, ref, {-2.0}, dw, s);
  // (11) e = 0.012 − 0.010 = 0.002 m;  (12) r = (0.002 − 0.001) + 1·0.002 = 0.003 m/s
  EXPECT_NEAR(s.e_m, 0.002, 1e-15);
  EXPECT_NEAR(s.r_m_s, 0.003, 1e-15);
  // (18) |r|_ξ = √(9e-6 + 1e-6) − 1e-3 = 2.1622777e-3
  //      p_Ld = 2.4e5 + 4.8e4/(4e3·2.1622777e-3 + 1e-3) = 2.4e5 + 5549.0620 = 245549.0620 Pa
  EXPECT_NEAR(s.p_Ld_pa, 245549.0619708724, 1e-6);
  // (16) z = 1e5 − 245549.0620 = −145549.0620 Pa
  EXPECT_NEAR(s.z_pa, -145549.0619708724, 1e-6);
  // σ = tanh(1e-5·z) = tanh(−1.4554906) = −0.8967732;  (26) δ̂ = ŵσ = 1.7935465
  EXPECT_NEAR(s.sigma, -0.8967732335873391, 1e-13);
  EXPECT_NEAR(s.delta_hat, 1.7935464671746781, 1e-12);
  // (25) bracket v = −k_z z − ρ_z² z/(ρ_z|z| + ε_z) + δ̂ = 21.8323593 + 1.0 + 1.7935465 = 24.6259058
  EXPECT_NEAR(s.v, 24.625905762798666, 1e-10);
  // v > 0 → θ_z0 = √(p_s − p_L) = √3.9e6 = 1974.8418;  u = 24.6259058/1974.8418 = 12.4698 mm
  EXPECT_NEAR(s.theta_z0, 1974.84176581315, 1e-9);
  EXPECT_NEAR(s.u_m, 0.01246981210803937, 1e-15);
  // (27) dŵ/dt = −γ_w σ z − k_w γ_w |z| ŵ = −1e-4·(−0.8967732)(−145549.06) − 1e-5·145549.06·(−2)
  //           = −13.0525 + 2.9110 = −10.1415 /s
  EXPECT_NEAR(dw[0], -10.141469055504878, 1e-10);
  EXPECT_TRUE(s.measurement_ok);
}

// The paper's k_e is 1, where r = ė + e and r = ė + k_e e agree: the gain itself is checked at
// another value. Same state as above; (12) r = (0.002 − 0.001) + 2.5·0.002 = 0.006 m/s.
TEST(ControlLaw, Eq12WeighsThePositionErrorByKe) {
  RobustNnConfig cfg = kPaper;
  cfg.k_e = 2.5;
  const RobustNnBackstepping c(cfg, kPlant);
  const Measurement m{0.010, 0.001, 1e5};
  const ReferenceSample ref{0.012, 0.002, 0.0, 0.0};
  ControlSignals s;
  RobustNnBackstepping::StateVector dw{};
  c.evaluate(m, ref, {-2.0}, dw, s);
  EXPECT_NEAR(s.e_m, 0.002, 1e-15);
  EXPECT_NEAR(s.r_m_s, 0.006, 1e-15);
  // …and what follows is built on it: (18) p_Ld = p_Ld(r), (16) z = p_L − p_Ld.
  EXPECT_EQ(s.p_Ld_pa, c.virtual_pressure(s.r_m_s));
  EXPECT_EQ(s.z_pa, m.p_L_pa - s.p_Ld_pa);
}

TEST(ControlLaw, SignOfUFollowsTheBracket) {
  // docs/design.md §2: θ_z0 > 0, so sgn(u) = sgn(v); with v < 0 the root uses p_s + p_L.
  const RobustNnBackstepping c(kPaper, kPlant);
  const Measurement m{0.02, 0.0, 1e6};  // y above y_d, high load pressure → v < 0
  const ReferenceSample ref{0.01, 0.0, 0.0, 0.0};
  ControlSignals s;
  RobustNnBackstepping::StateVector dw{};
  c.evaluate(m, ref, {0.0}, dw, s);
  EXPECT_LT(s.v, 0.0);
  EXPECT_LT(s.u_m, 0.0);
  EXPECT_NEAR(s.theta_z0, std::sqrt(40e5 + 1e6), 1e-9);
}

TEST(ControlLaw, ThetaFloorKeepsUFiniteBeyondSupplyPressure) {
  const RobustNnBackstepping c(kPaper, kPlant);
  // p_L = 2 p_s with v > 0: p_s − p_L < 0 → floored at 1 Pa → θ_z0 = 1.
  EXPECT_EQ(c.theta_z0_for(1.0, 80e5), 1.0);
  const Measurement m{0.0, 0.0, 80e5};
  ControlSignals s;
  RobustNnBackstepping::StateVector dw{};
  c.evaluate(m, ReferenceSample{0.5, 0, 0, 0}, {0.0}, dw, s);
  EXPECT_TRUE(std::isfinite(s.u_m));
}

TEST(ControlLaw, ReciprocalFormMatchesEq25AsWritten) {
  // evaluate() takes both roots of θ_z0 and their reciprocals ahead of sgn v, and then
  // u = v·(1/θ_z0). The reference here is (25) as printed: v = −k_z z − ρ_z² z/(ρ_z|z| + ε_z)
  // + ŵσ, then u = v/θ_z0(sgn v): two roundings against one, so 4e-15 relative. Both valve
  // laws, both signs of v, and a load pressure of 1e200 Pa.
  for (const ValveLaw law : {ValveLaw::signed_load_pressure, ValveLaw::unsigned_load_pressure}) {
    RobustNnConfig cfg = kPaper;
    cfg.valve_law = law;
    const RobustNnBackstepping c(cfg, kPlant);
    for (const double p_L : {-3e6, -1e5, 0.0, 2e4, 1e5, 3.9e6, 1e200}) {
      for (const double dy : {-0.02, -1e-4, 0.0, 3e-6, 0.01}) {
        const Measurement m{0.01, dy, p_L};
        const ReferenceSample ref{0.012, 0.002, 0.0, 0.0};
        ControlSignals s;
        RobustNnBackstepping::StateVector dw{};
        c.evaluate(m, ref, {-2.5}, dw, s);
        const double z = s.z_pa;
        const double v = -cfg.k_z * z - cfg.rho_z * cfg.rho_z * z / (cfg.rho_z * std::abs(z) + cfg.eps_z) +
                         -2.5 * s.sigma;
        const double u = v / c.theta_z0_for(v, p_L);
        EXPECT_NEAR(s.u_m, u, 4e-15 * std::abs(u)) << "p_L " << p_L << ", dy " << dy;
        EXPECT_NEAR(s.v, v, 4e-15 * std::abs(v)) << "p_L " << p_L << ", dy " << dy;
        EXPECT_EQ(s.theta_z0, c.theta_z0_for(v, p_L)) << "p_L " << p_L << ", dy " << dy;
      }
    }
  }
}

TEST(ControlLaw, AtVZeroTheSignedLawUsesTheSupplyPressureAlone) {
  // e = 0, ė = 0 → r = 0 → p_Ld = 0; p_L = 0 → z = 0 → σ = 0 → v = 0 exactly, so u = 0 and
  // sgn v = 0: θ_z0 = √(p_s − 0·p_L) = √4e6 = 2000.
  RobustNnConfig cfg = kPaper;
  cfg.valve_law = ValveLaw::signed_load_pressure;
  const RobustNnBackstepping c(cfg, kPlant);
  ControlSignals s;
  RobustNnBackstepping::StateVector dw{};
  c.evaluate({0.01, 0.0, 0.0}, {0.01, 0.0, 0.0, 0.0}, {-2.0}, dw, s);
  EXPECT_EQ(s.v, 0.0);
  EXPECT_EQ(s.u_m, 0.0);
  EXPECT_EQ(s.theta_z0, 2000.0);
}

TEST(NeuralNetwork, OffMeansNoCompensationAndNoAdaptation) {
  RobustNnConfig cfg = kPaper;
  cfg.nn_enabled = false;
  const RobustNnBackstepping c(cfg, kPlant);
  ControlSignals s;
  RobustNnBackstepping::StateVector dw{123.0};
  c.evaluate({0.010, 0.001, 1e5}, {0.012, 0.002, 0, 0}, {0.0}, dw, s);
  EXPECT_EQ(s.delta_hat, 0.0);
  EXPECT_EQ(dw[0], 0.0);
  // Same bracket as above minus δ̂: 22.8323593
  EXPECT_NEAR(s.v, 22.832359295623988, 1e-10);
}

TEST(NeuralNetwork, ProjectionHoldsTheBound) {
  RobustNnConfig cfg = kPaper;
  cfg.weight_bound = 3.0;
  const RobustNnBackstepping c(cfg, kPlant);
  // At ŵ = −3 an outward (more negative) rate is dropped; an inward one is kept.
  // raw rate (27) = −1e-4·(−0.9)(−1e5) − 1e-5·1e5·(−3) = −9 + 3 = −6 < 0: outward → 0
  EXPECT_EQ(c.weight_rate(-3.0, -0.9, -1e5), 0.0);
  // raw rate = −1e-4·0.1·1e4 − 1e-5·1e4·(−3) = −0.1 + 0.3 = 0.2 > 0: inward → kept
  EXPECT_NEAR(c.weight_rate(-3.0, 0.1, 1e4), 0.2, 1e-12);
  // Inside the bound the rate is untouched: same inputs at ŵ = −2 → −0.1 + 0.2 = 0.1
  EXPECT_NEAR(c.weight_rate(-2.0, 0.1, 1e4), 0.1, 1e-12);
  EXPECT_EQ(c.project({-7.0})[0], -3.0);
  EXPECT_EQ(c.project({2.0})[0], 2.0);
}

TEST(Update, HoldsLastValidUOnNonFiniteMeasurement) {
  RobustNnBackstepping c(kPaper, kPlant);
  const ReferenceSample ref{0.012, 0.002, 0, 0};
  const double u1 = c.update({0.010, 0.001, 1e5}, ref, 1e-3);
  const double w1 = c.w_hat();
  EXPECT_FALSE(c.fault());
  // ŵ advanced by one explicit Euler step from 0: dŵ/dt = −γ_w σ z = −1e-4·(−0.8967732)(−145549.06)
  EXPECT_NEAR(w1, 1e-3 * (-1e-4 * -0.8967732335873391 * -145549.0619708724), 1e-12);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.update({nan, 0.001, 1e5}, ref, 1e-3), u1);
  EXPECT_TRUE(c.fault());
  EXPECT_EQ(c.w_hat(), w1);  // frozen
  EXPECT_EQ(c.update({0.010, std::numeric_limits<double>::infinity(), 1e5}, ref, 1e-3), u1);
  EXPECT_EQ(c.fault_count(), 2u);
  EXPECT_EQ(c.update({0.010, 0.001, 1e5}, {nan, 0, 0, 0}, 1e-3), u1);  // bad reference too
  // regression: a finite but enormous ẏ overflows p_Ld = k_r r to inf, and z/|z| to NaN;
  // that gave u = NaN with no fault
  EXPECT_EQ(c.update({0.0, -1e308, 0.0}, ref, 1e-3), u1);
  EXPECT_TRUE(c.fault());
  (void)c.update({0.010, 0.001, 1e5}, ref, 1e-3);
  EXPECT_FALSE(c.fault());
  c.reset();
  EXPECT_EQ(c.w_hat(), 0.0);
  EXPECT_EQ(c.fault_count(), 0u);
}

// A finite rate over an enormous period overflows ŵ: that is a fault too, with ŵ frozen, not
// a weight of inf that every later sample carries (regression: it was taken).
TEST(Update, HoldsWhenTheAdvancedStateOverflows) {
  RobustNnBackstepping c(kPaper, kPlant);
  const ReferenceSample ref{0.012, 0.002, 0, 0};
  const double u1 = c.update({0.010, 0.001, 1e5}, ref, 1e-3);
  const double w1 = c.w_hat();
  // dŵ/dt ≈ −0.013 here: over 1e308 s that is −1.3e306, and over 1.7e308 s twice that.
  EXPECT_EQ(c.update({0.010, 0.001, 1e5}, ref, std::numeric_limits<double>::max()), u1);
  EXPECT_TRUE(c.fault());
  EXPECT_EQ(c.w_hat(), w1);
  EXPECT_EQ(c.fault_count(), 1u);
}

// memory() and restore() carry everything update() changes: a restored law continues as the
// saved one did, to the last bit.
TEST(Update, RestoredMemoryContinuesTheSameWay) {
  RobustNnBackstepping a(kPaper, kPlant);
  const ReferenceSample ref{0.012, 0.002, 0, 0};
  for (int k = 0; k < 50; ++k) (void)a.update({0.010 + 1e-5 * k, 0.001, 1e5}, ref, 1e-4);
  (void)a.update({std::nan(""), 0.0, 0.0}, ref, 1e-4);  // a held sample: fault and count too
  const auto saved = a.memory();
  RobustNnBackstepping b(kPaper, kPlant);
  b.restore(saved);
  EXPECT_EQ(b.fault(), a.fault());
  EXPECT_EQ(b.fault_count(), a.fault_count());
  for (int k = 0; k < 50; ++k) {
    const Measurement m{0.011 - 1e-5 * k, 0.0, 2e5};
    ASSERT_EQ(b.update(m, ref, 1e-4), a.update(m, ref, 1e-4)) << k;
    ASSERT_EQ(b.w_hat(), a.w_hat()) << k;
  }
}

TEST(Config, ValidateNamesTheField) {
  RobustNnConfig cfg;
  cfg.k_z = 0.0;
  try {
    cfg.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "controller.k_z = 0: must be finite and > 0");
  }
  RobustNnConfig w;
  w.weight_bound = 1.0;
  w.w_hat_initial = 2.0;
  EXPECT_THROW(w.validate(), std::invalid_argument);
  RobustNnConfig x;
  x.xi = -1e-6;
  EXPECT_THROW(RobustNnBackstepping(x, kPlant), std::invalid_argument);
}

// σ is computed as 1 − 2/(e^{2x} + 1) for speed; it must stay within a few ulps of tanh in
// absolute terms over the whole range of z, and saturate to ±1 without NaN.
TEST(RobustNnBackstepping, ActivationIsTanhToTheLastBits) {
  const RobustNnBackstepping c(RobustNnConfig{}, kPlant);
  for (double z = -2e6; z <= 2e6; z += 997.0) {
    EXPECT_NEAR(c.activation(z), std::tanh(1e-5 * z), 4e-16) << z;
  }
  EXPECT_EQ(c.activation(1e300), 1.0);
  EXPECT_EQ(c.activation(-1e300), -1.0);
  EXPECT_EQ(c.activation(0.0), 0.0);
}

// The friction feed-forward (off by default): p_Ld grows by F_f(ẏ_d)/A_p, nothing else in
// (18)-(27) changes; with the plant's friction "none" it adds nothing.
TEST(RobustNnBackstepping, FrictionCompensationAddsTheNominalFrictionToPLd) {
  ActuatorParams plant;  // Table I, with the default Stribeck numbers: F_S = 40, F_C = 25 N,
  plant.friction = FrictionModel::of<StribeckFriction<>>();  // v_S = 5 mm/s, v_reg = 0.1 mm/s
  RobustNnConfig on;
  on.friction_compensation = true;
  const RobustNnBackstepping with(on, plant);
  const RobustNnBackstepping without(RobustNnConfig{}, plant);
  // At ẏ_d = v_S: F_f = (25 + 15/e) tanh(50) = 30.5181916 N; / A_p = 151 831.799 Pa.
  const Measurement m{0.02, 0.004, 1e5};
  const ReferenceSample ref{0.0201, 5e-3, 0.2, 0.0};
  ControlSignals a;
  ControlSignals b;
  RobustNnBackstepping::StateVector da{};
  RobustNnBackstepping::StateVector db{};
  with.evaluate(m, ref, {1.0}, da, a);
  without.evaluate(m, ref, {1.0}, db, b);
  EXPECT_NEAR(a.p_Ld_pa - b.p_Ld_pa, 151831.7990923962, 1e-6);
  EXPECT_NEAR(a.z_pa - b.z_pa, -151831.7990923962, 1e-6);
  EXPECT_EQ(a.r_m_s, b.r_m_s);
  // Its rate for the sliding integration: F_f'(ẏ_d) ÿ_d/A_p, by central differences.
  const double h = 1e-9;
  const double fd = (with.friction_pressure(5e-3 + h) - with.friction_pressure(5e-3 - h)) / (2.0 * h) * 0.2;
  EXPECT_NEAR(with.friction_pressure_rate(5e-3, 0.2), fd, 1e-5 * std::abs(fd));
  EXPECT_EQ(without.friction_pressure(5e-3), 0.0);
  // The paper's plant has no friction model: on, it adds nothing.
  const RobustNnBackstepping frictionless(on, ActuatorParams{});
  ControlSignals c;
  frictionless.evaluate(m, ref, {1.0}, da, c);
  EXPECT_EQ(c.p_Ld_pa, b.p_Ld_pa);
}

}  // namespace
}  // namespace ehs
