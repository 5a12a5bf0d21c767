#include "ehs/core/analysis/stability.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace ehs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A non-trivial set, small enough to do by hand.
RobustNnConfig config_a() {
  RobustNnConfig c;
  c.k_e = 2.0;
  c.k_r = 3.0;
  c.k_z = 0.5;
  c.gamma_w = 0.25;
  c.k_w = 0.5;
  c.eps_r = 0.1;
  c.eps_z = 0.05;
  c.weight_bound = 3.0;  // projection on, ŵ̄ = 3 ≥ w̄ = 2
  return c;
}

// m/A_p = 1e-4/2e-4 = 0.5;  θ_z1 = V_t √ρ/(4 β_e C_d ω) = 1·√4/(4·0.25·0.5·1) = 2/0.5 = 4.
ActuatorParams plant_a() {
  ActuatorParams p;
  p.mass_kg = 1e-4;
  p.piston_area_m2 = 2e-4;
  p.half_volume_m3 = 1.0;
  p.oil_density_kg_m3 = 4.0;
  p.bulk_modulus_pa = 0.25;
  p.discharge_coeff = 0.5;
  p.area_gradient_m = 1.0;
  return p;
}

TheoremBounds bounds_a() {
  TheoremBounds b;
  b.w_bar = 2.0;
  b.eps_bar = 0.3;
  b.k_n = 0.5;
  b.kappa_z = 0.2;
  return b;
}

TEST(Condition29, ByHand) {
  const TheoremNumbers n = theorem1_numbers(config_a(), plant_a(), bounds_a());
  // k_n ε̄² = 0.5·0.09 = 0.045;  k_n k_w² w̄⁴/16 = 0.5·0.25·16/16 = 0.125
  // k_z_required = 0.2 + 0.045 + 0.125 = 0.37;  margin = 0.5 − 0.37 = 0.13
  // kappa_z_max = 0.5 − 0.045 − 0.125 = 0.33
  EXPECT_NEAR(n.k_z_required, 0.37, 1e-15);
  EXPECT_NEAR(n.k_z_margin, 0.13, 1e-15);
  EXPECT_NEAR(n.kappa_z_max, 0.33, 1e-15);
  EXPECT_TRUE(n.condition_29_met);
  EXPECT_TRUE(n.theorem_applies);
}

TEST(Condition29, MetAndNotMetOnBothSides) {
  RobustNnConfig c = config_a();
  c.k_z = 0.36;  // 0.01 below 0.37
  TheoremNumbers n = theorem1_numbers(c, plant_a(), bounds_a());
  EXPECT_FALSE(n.condition_29_met);
  EXPECT_FALSE(n.theorem_applies);
  EXPECT_NEAR(n.k_z_margin, -0.01, 1e-15);
  c.k_z = 0.38;  // 0.01 above
  n = theorem1_numbers(c, plant_a(), bounds_a());
  EXPECT_TRUE(n.condition_29_met);
  EXPECT_NEAR(n.k_z_margin, 0.01, 1e-15);
  // The paper's "=": k_z exactly the computed requirement meets it ...
  c.k_z = n.k_z_required;
  EXPECT_TRUE(theorem1_numbers(c, plant_a(), bounds_a()).condition_29_met);
  // ... and a relative 1e-9 below does not (the rounding allowance is 1e-12).
  c.k_z = n.k_z_required * (1.0 - 1e-9);
  EXPECT_FALSE(theorem1_numbers(c, plant_a(), bounds_a()).condition_29_met);
  // κ_z = kappa_z_max fed back in: (29) holds with equality.
  TheoremBounds b = bounds_a();
  b.kappa_z = theorem1_numbers(config_a(), plant_a(), bounds_a()).kappa_z_max;  // 0.33
  n = theorem1_numbers(config_a(), plant_a(), b);
  EXPECT_TRUE(n.condition_29_met);
  EXPECT_NEAR(n.k_z_margin, 0.0, 1e-15);
}

TEST(Condition29, EachYoungTermCounts) {
  // Doubling ε̄ to 0.6: k_n ε̄² = 0.5·0.36 = 0.18 → 0.2 + 0.18 + 0.125 = 0.505 > 0.5
  TheoremBounds b = bounds_a();
  b.eps_bar = 0.6;
  TheoremNumbers n = theorem1_numbers(config_a(), plant_a(), b);
  EXPECT_NEAR(n.k_z_required, 0.505, 1e-15);
  EXPECT_FALSE(n.condition_29_met);
  // w̄ = 2.2 instead: w̄⁴ = 23.4256, 0.125·23.4256/16 = 2.9282/16 = 0.1830125
  //   → 0.2 + 0.045 + 0.1830125 = 0.4280125
  b = bounds_a();
  b.w_bar = 2.2;
  n = theorem1_numbers(config_a(), plant_a(), b);
  EXPECT_NEAR(n.k_z_required, 0.4280125, 1e-15);
  // k_w enters squared: k_w = 1 → 0.5·1·16/16 = 0.5 → 0.2 + 0.045 + 0.5 = 0.745
  RobustNnConfig c = config_a();
  c.k_w = 1.0;
  EXPECT_NEAR(theorem1_numbers(c, plant_a(), bounds_a()).k_z_required, 0.745, 1e-15);
}

TEST(LyapunovBounds, B1B2ByHand) {
  // Plant A: {1, m/A_p, θ_z1} = {1, 0.5, 4} → b1 = ½·0.5 = 0.25, b2 = ½·4 = 2   (32), (33)
  TheoremNumbers n = theorem1_numbers(config_a(), plant_a(), bounds_a());
  EXPECT_NEAR(n.mass_over_area_kg_m2, 0.5, 1e-15);
  EXPECT_NEAR(n.theta_z1, 4.0, 1e-15);
  EXPECT_NEAR(n.b1, 0.25, 1e-15);
  EXPECT_NEAR(n.b2, 2.0, 1e-15);
  // m = 6e-4: m/A_p = 3 → {1, 3, 4}: b1 = ½·1 = 0.5, b2 = 2
  ActuatorParams p = plant_a();
  p.mass_kg = 6e-4;
  n = theorem1_numbers(config_a(), p, bounds_a());
  EXPECT_NEAR(n.b1, 0.5, 1e-15);
  EXPECT_NEAR(n.b2, 2.0, 1e-15);
  // β_e = 1.25: θ_z1 = 2/(4·1.25·0.5) = 0.8 → {1, 0.5, 0.8}: b1 = 0.25, b2 = ½·1 = 0.5
  p = plant_a();
  p.bulk_modulus_pa = 1.25;
  n = theorem1_numbers(config_a(), p, bounds_a());
  EXPECT_NEAR(n.theta_z1, 0.8, 1e-15);
  EXPECT_NEAR(n.b1, 0.25, 1e-15);
  EXPECT_NEAR(n.b2, 0.5, 1e-15);
}

TEST(LyapunovBounds, PaperPlantB1B2ByHand) {
  // m/A_p = 3/2.01e-4 = 14925.373134;  √850 = 29.1547595
  // θ_z1 = 1.74e-5·29.1547595/(4·7e8·0.62·2.04e-5) = 5.0729281e-4/35414.4 = 1.4324479e-8
  // b1 = ½θ_z1 = 7.1622393e-9,  b2 = ½ m/A_p = 7462.686567
  const TheoremNumbers n = theorem1_numbers(RobustNnConfig{}, ActuatorParams{}, TheoremBounds{});
  EXPECT_NEAR(n.mass_over_area_kg_m2, 14925.373134, 1e-6);
  EXPECT_NEAR(n.theta_z1, 1.4324479e-8, 1e-15);
  EXPECT_NEAR(n.b1, 7.1622393e-9, 1e-16);
  EXPECT_NEAR(n.b2, 7462.686567, 1e-6);
}

TEST(LyapunovBounds, B3ByWeightErrorRule) {
  // Triangle: w̃̄ = w̄ + ŵ̄ = 2 + 3 = 5, b3 = 25/(2·0.25) = 50   (34)
  TheoremNumbers n = theorem1_numbers(config_a(), plant_a(), bounds_a());
  EXPECT_TRUE(n.projection_on);
  EXPECT_EQ(n.w_hat_bar, 3.0);
  EXPECT_EQ(n.w_tilde_bar, 5.0);
  EXPECT_NEAR(n.b3, 50.0, 1e-13);
  // As printed: w̃̄ = w̄ = 2, b3 = 4/0.5 = 8
  TheoremBounds b = bounds_a();
  b.w_tilde_rule = WeightErrorBound::as_printed;
  n = theorem1_numbers(config_a(), plant_a(), b);
  EXPECT_EQ(n.w_tilde_bar, 2.0);
  EXPECT_NEAR(n.b3, 8.0, 1e-14);
  // Projection off: ŵ̄ = w̄ = 2 assumed, w̃̄ = 4, b3 = 16/0.5 = 32; the theorem is not covered.
  RobustNnConfig c = config_a();
  c.weight_bound = kInf;
  n = theorem1_numbers(c, plant_a(), bounds_a());
  EXPECT_FALSE(n.projection_on);
  EXPECT_EQ(n.w_hat_bar, 2.0);
  EXPECT_NEAR(n.b3, 32.0, 1e-13);
  EXPECT_TRUE(n.condition_29_met);
  EXPECT_FALSE(n.theorem_applies);
}

TEST(LyapunovBounds, TheoremAppliesNeedsProjectionContainingWAndTheNn) {
  // Projection 1.5 < w̄ = 2: the ideal weight may lie outside it. w̃̄ = 3.5, b3 = 12.25/0.5 = 24.5
  RobustNnConfig c = config_a();
  c.weight_bound = 1.5;
  TheoremNumbers n = theorem1_numbers(c, plant_a(), bounds_a());
  EXPECT_NEAR(n.b3, 24.5, 1e-13);
  EXPECT_TRUE(n.condition_29_met);
  EXPECT_FALSE(n.theorem_applies);
  c.weight_bound = 2.0;  // exactly w̄: contains it
  EXPECT_TRUE(theorem1_numbers(c, plant_a(), bounds_a()).theorem_applies);
  c.nn_enabled = false;  // (27) not running: Theorem 1 is about (25)-(27)
  EXPECT_FALSE(theorem1_numbers(c, plant_a(), bounds_a()).theorem_applies);
}

TEST(LyapunovBounds, EpsNKappaQB4B5ByHand) {
  const TheoremNumbers n = theorem1_numbers(config_a(), plant_a(), bounds_a());
  // (42) ε_n = 0.1 + 0.05 + 1/(2·0.5) = 1.15
  EXPECT_NEAR(n.eps_n, 1.15, 1e-15);
  // (44) κ_q = min{2, 3, 0.2} = 0.2
  EXPECT_NEAR(n.kappa_q, 0.2, 1e-16);
  // (46) b4 = 0.2/2 = 0.1 /s, 1/b4 = 10 s;  (47) b5 = 0.2·50/2 + 1.15 = 5 + 1.15 = 6.15
  EXPECT_NEAR(n.b4_per_s, 0.1, 1e-16);
  EXPECT_NEAR(n.time_constant_s, 10.0, 1e-14);
  EXPECT_NEAR(n.b5, 6.15, 1e-14);
}

TEST(LyapunovBounds, KappaQPicksTheSmallestGain) {
  // κ_q = min{k_e, k_r, κ_z}: make each one the smallest in turn (κ_z = 0.2).
  RobustNnConfig c = config_a();
  c.k_e = 0.1;  // {0.1, 3, 0.2} → 0.1
  EXPECT_NEAR(theorem1_numbers(c, plant_a(), bounds_a()).kappa_q, 0.1, 1e-16);
  c = config_a();
  c.k_r = 0.05;  // {2, 0.05, 0.2} → 0.05
  EXPECT_NEAR(theorem1_numbers(c, plant_a(), bounds_a()).kappa_q, 0.05, 1e-16);
}

TEST(UltimateBound, ByHand) {
  const TheoremNumbers n = theorem1_numbers(config_a(), plant_a(), bounds_a());
  // V∞ = b5/b4 = 6.15/0.1 = 61.5  (= b3 + ε_n b2/κ_q = 50 + 1.15·2/0.2 = 50 + 11.5)
  EXPECT_NEAR(n.v_ultimate, 61.5, 1e-13);
  EXPECT_NEAR(n.v_ultimate, n.b5 / n.b4_per_s, 1e-12);
  // As printed: √(2 b5/(b1 b4)) = √(2·6.15/(0.25·0.1)) = √(12.3/0.025) = √492 = 22.181073
  EXPECT_NEAR(n.e_ultimate_bound_m, 22.181073012818835, 1e-12);
  // From ½e² ≤ V: √(2·61.5) = √123 = 11.090537
  EXPECT_NEAR(n.e_ultimate_bound_tight_m, 11.090536506409418, 1e-12);
}

TEST(UltimateBound, PaperGainsWithDefaultBounds) {
  const TheoremNumbers n = theorem1_numbers(RobustNnConfig{}, ActuatorParams{}, TheoremBounds{});
  // (29): 5e-5 + 1e-5·1² + 1e-5·0.1²·10⁴/16 = 5e-5 + 1e-5 + 6.25e-5 = 1.225e-4 ≤ 1.5e-4
  EXPECT_NEAR(n.k_z_required, 1.225e-4, 1e-18);
  EXPECT_NEAR(n.k_z_margin, 2.75e-5, 1e-18);
  EXPECT_NEAR(n.kappa_z_max, 7.75e-5, 1e-18);  // 1.5e-4 − 7.25e-5
  EXPECT_TRUE(n.condition_29_met);
  // Paper preset has no projection: ŵ̄ = w̄ = 10 assumed, w̃̄ = 20, b3 = 400/2e-4 = 2e6
  EXPECT_FALSE(n.projection_on);
  EXPECT_FALSE(n.theorem_applies);
  EXPECT_NEAR(n.b3, 2e6, 1e-8);
  // ε_n = 1e-3 + 1e-6 + 1/(2·1e-5) = 50000.001001;  κ_q = min{1, 8e7, 5e-5} = 5e-5
  EXPECT_NEAR(n.eps_n, 50000.001001, 1e-9);
  EXPECT_EQ(n.kappa_q, 5e-5);
  // b4 = 5e-5/7462.686567 = 5e-5·2.01e-4/1.5 = 6.7e-9 /s;  1/b4 = 1.4925373134e8 s (4.7 years)
  EXPECT_NEAR(n.b4_per_s, 6.7e-9, 1e-22);
  EXPECT_NEAR(n.time_constant_s, 1.4925373134e8, 1.0);
  // b5 = 5e-5·2e6·1.34e-4 + 50000.001001 = 0.0134 + 50000.001001 = 50000.014401
  EXPECT_NEAR(n.b5, 50000.014401, 1e-9);
  // V∞ = 2e6 + 50000.001001·7462.686567/5e-5 = 2e6 + 50000.001001·1.4925373134e8
  //    = 2e6 + 7.4626866e12 ≈ 7.4626887e12
  EXPECT_NEAR(n.v_ultimate, 7.4626887e12, 1e5);
  // tight: √(2·7.4626887e12) = √1.49253774e13 = 3.8633e6 m;
  // as printed: √(2·7.4626887e12/7.1622393e-9) = √2.0839e21 = 4.5650e10 m
  EXPECT_NEAR(n.e_ultimate_bound_tight_m, 3.8633e6, 1e2);
  EXPECT_NEAR(n.e_ultimate_bound_m, 4.5650e10, 1e6);
}

TEST(UltimateBound, ShrinksAsKzGrowsWhenKappaZTakesTheSlack) {
  // The bound depends on k_z only through κ_z. With κ_z = kappa_z_max (the whole slack of
  // (29)), V∞ = b3 + ε_n b2/κ_q falls as k_z grows, while κ_z < min{k_e, k_r} = 1.
  // (k_z = 2e-4 is one where (k_z − y) + y rounds above k_z: it needs the 1e-12 allowance.)
  double previous = kInf;
  for (double k_z : {1.5e-4, 2e-4, 3e-4, 1e-3, 1e-2, 0.5}) {
    RobustNnConfig c;
    c.k_z = k_z;
    TheoremBounds b;
    b.kappa_z = theorem1_numbers(c, ActuatorParams{}, b).kappa_z_max;
    const TheoremNumbers n = theorem1_numbers(c, ActuatorParams{}, b);
    EXPECT_TRUE(n.condition_29_met) << k_z;
    EXPECT_LT(n.e_ultimate_bound_m, previous) << k_z;
    EXPECT_LT(n.e_ultimate_bound_tight_m, n.e_ultimate_bound_m) << k_z;
    previous = n.e_ultimate_bound_m;
  }
  // k_z = 3e-4 by hand: κ_z = 3e-4 − 7.25e-5 = 2.275e-4;
  //   V∞ = 2e6 + 50000.001001·7462.686567/2.275e-4 = 2e6 + 1.640150e12 = 1.640152e12
  RobustNnConfig c;
  c.k_z = 3e-4;
  TheoremBounds b;
  b.kappa_z = 2.275e-4;
  EXPECT_NEAR(theorem1_numbers(c, ActuatorParams{}, b).v_ultimate, 1.640152e12, 1e6);
}

TEST(UltimateBound, WithFixedKappaZTheBoundDoesNotDependOnKz) {
  // The paper's (43) keeps κ_z: a larger k_z changes only the margin of (29).
  RobustNnConfig c = config_a();
  const TheoremNumbers n1 = theorem1_numbers(c, plant_a(), bounds_a());
  c.k_z = 50.0;
  const TheoremNumbers n2 = theorem1_numbers(c, plant_a(), bounds_a());
  EXPECT_EQ(n1.e_ultimate_bound_m, n2.e_ultimate_bound_m);
  EXPECT_NEAR(n2.k_z_margin, 50.0 - 0.37, 1e-13);
}

TEST(UltimateBound, ShrinksWithGammaW) {
  // b3 = w̃̄²/(2γ_w): γ_w = 1 → b3 = 25/2 = 12.5, V∞ = 12.5 + 11.5 = 24 (was 61.5 at γ_w = 0.25)
  RobustNnConfig c = config_a();
  c.gamma_w = 1.0;
  const TheoremNumbers n = theorem1_numbers(c, plant_a(), bounds_a());
  EXPECT_NEAR(n.v_ultimate, 24.0, 1e-13);
  EXPECT_NEAR(n.e_ultimate_bound_tight_m, std::sqrt(48.0), 1e-13);
}

TEST(Lyapunov, ValueEq30ByHand) {
  // e = 0.2, r = −0.3, z = 1.5, w̃ = 0.4 with plant A (m/A_p = 0.5, θ_z1 = 4) and γ_w = 0.25:
  //   ½·0.04 + ½·0.5·0.09 + ½·4·2.25 + 0.16/0.5 = 0.02 + 0.0225 + 4.5 + 0.32 = 4.8625
  EXPECT_NEAR(lyapunov_value(config_a(), plant_a(), 0.2, -0.3, 1.5, 0.4), 4.8625, 1e-14);
  EXPECT_EQ(lyapunov_value(config_a(), plant_a(), 0.0, 0.0, 0.0, 0.0), 0.0);
}

TEST(Lyapunov, BoundAtEq48ByHand) {
  const TheoremNumbers n = theorem1_numbers(config_a(), plant_a(), bounds_a());  // b4 = 0.1, V∞ = 61.5
  EXPECT_NEAR(lyapunov_bound_at(n, 100.0, 0.0), 100.0, 1e-13);
  // t = 10 s: 100 e⁻¹ + 61.5(1 − e⁻¹) = 61.5 + 38.5·0.36787944 = 61.5 + 14.16335849 = 75.66335849
  EXPECT_NEAR(lyapunov_bound_at(n, 100.0, 10.0), 75.66335848510053, 1e-12);
  // From V0 = 0: 61.5·(1 − e⁻¹) = 61.5·0.63212056 = 38.87541437
  EXPECT_NEAR(lyapunov_bound_at(n, 0.0, 10.0), 38.8754143679563, 1e-12);
  EXPECT_NEAR(lyapunov_bound_at(n, 100.0, 1e4), 61.5, 1e-12);
}

TEST(Lyapunov, BoundAtKeepsItsDigitsWhenB4TIsTiny) {
  // Paper gains: b4 = 6.7e-9 /s, so at t = 1 s, from V0 = 0:
  //   V∞(1 − e^(−b4)) = b5(1 − b4/2 + …) = 50000.014401 − 50000.014401·3.35e-9
  //                   = 50000.014401 − 0.0001675000 = 50000.0142335
  // 1 − exp(−6.7e-9) in double loses ~1e-8 relative; expm1 does not.
  const TheoremNumbers n = theorem1_numbers(RobustNnConfig{}, ActuatorParams{}, TheoremBounds{});
  EXPECT_NEAR(lyapunov_bound_at(n, 0.0, 1.0), 50000.01423349995, 5e-8);
}

TEST(Lyapunov, BoundAtRejectsBadInput) {
  const TheoremNumbers n = theorem1_numbers(config_a(), plant_a(), bounds_a());
  EXPECT_THROW((void)lyapunov_bound_at(n, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW((void)lyapunov_bound_at(n, kNaN, 1.0), std::invalid_argument);
  EXPECT_THROW((void)lyapunov_bound_at(n, 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW((void)lyapunov_bound_at(n, 1.0, kInf), std::invalid_argument);
}

TEST(RespectsBound, Judgement) {
  EXPECT_TRUE(respects_bound(1e-3, 2e-3));
  EXPECT_TRUE(respects_bound(2e-3, 2e-3));
  EXPECT_FALSE(respects_bound(2.1e-3, 2e-3));
  EXPECT_TRUE(respects_bound(0.0, 2e-3));
  EXPECT_TRUE(respects_bound(5.0, kInf));
  // Paper run: max |e| over [22, 23] s is 2.27 mm; the default bound (as printed) is 4.6e10 m.
  const TheoremNumbers n = theorem1_numbers(RobustNnConfig{}, ActuatorParams{}, TheoremBounds{});
  EXPECT_TRUE(respects_bound(2.27e-3, n.e_ultimate_bound_m));
}

TEST(RespectsBound, RejectsBadInputNamingIt) {
  EXPECT_THROW((void)respects_bound(kNaN, 1.0), std::invalid_argument);
  EXPECT_THROW((void)respects_bound(-1e-3, 1.0), std::invalid_argument);
  EXPECT_THROW((void)respects_bound(kInf, 1.0), std::invalid_argument);
  EXPECT_THROW((void)respects_bound(1e-3, kNaN), std::invalid_argument);
  EXPECT_THROW((void)respects_bound(1e-3, -1.0), std::invalid_argument);
  try {
    (void)respects_bound(1e-3, 0.0);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "bound_m = 0: must be > 0 (inf allowed)");
  }
  try {
    (void)respects_bound(-2.0, 1.0);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "tail_sup_abs_error_m = -2: must be finite and >= 0");
  }
}

TEST(TheoremBoundsValidate, DefaultsAreValid) {
  EXPECT_NO_THROW(TheoremBounds{}.validate());
  EXPECT_NO_THROW(bounds_a().validate());
}

TEST(TheoremBoundsValidate, RejectsNonPositiveAndNonFiniteNamingTheField) {
  struct Field {
    const char* name;
    double TheoremBounds::*member;
  };
  const Field fields[] = {{"theorem.w_bar", &TheoremBounds::w_bar},
                          {"theorem.eps_bar", &TheoremBounds::eps_bar},
                          {"theorem.k_n", &TheoremBounds::k_n},
                          {"theorem.kappa_z", &TheoremBounds::kappa_z}};
  for (const Field& f : fields) {
    for (double bad : {0.0, -1.0, kNaN, kInf, -kInf}) {
      TheoremBounds b = bounds_a();
      b.*f.member = bad;
      try {
        b.validate();
        ADD_FAILURE() << f.name << " = " << bad << " accepted";
      } catch (const std::invalid_argument& e) {
        const std::string expected =
            std::string(f.name) + " = " + check::format_value(bad) + ": must be finite and > 0";
        EXPECT_EQ(std::string(e.what()), expected);
      }
      // theorem1_numbers validates too
      EXPECT_THROW((void)theorem1_numbers(config_a(), plant_a(), b), std::invalid_argument)
          << f.name;
    }
  }
}

TEST(TheoremBoundsValidate, ListsEveryProblemAndChecksConfigAndPlant) {
  TheoremBounds b = bounds_a();
  b.w_bar = -1.0;
  b.k_n = 0.0;
  RobustNnConfig c = config_a();
  c.k_z = 0.0;
  ActuatorParams p = plant_a();
  p.mass_kg = -3.0;
  try {
    (void)theorem1_numbers(c, p, b);
    FAIL() << "no throw";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.problems().size(), 4u);
    const std::string what = e.what();
    for (const char* s : {"controller.k_z = 0: must be finite and > 0",
                          "plant.mass_kg = -3: must be finite and > 0",
                          "theorem.w_bar = -1: must be finite and > 0",
                          "theorem.k_n = 0: must be finite and > 0"}) {
      EXPECT_NE(what.find(s), std::string::npos) << s << "\n" << what;
    }
  }
  b = bounds_a();
  b.w_tilde_rule = static_cast<WeightErrorBound>(7);
  try {
    b.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "theorem.w_tilde_rule = 7: must be triangle or as_printed");
  }
}

}  // namespace
}  // namespace ehs
