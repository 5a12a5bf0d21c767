#include "ehs/core/model/actuator.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace ehs {
namespace {

const ActuatorParams kPaper{};  // Table I / Section V

// The plant's flow is the valve model's (the one the valve tests test), at sat(u): at
// u = 10 mm the spool sits at 7.9 mm. By hand, p_L = 1e6 Pa, x_v = 7.9e-3 m:
// Q = C_d ω x_v √((p_s − p_L)/ρ) = 1.2648e-5 · 7.9e-3 · √(3e6/850) = 9.99192e-8 · 59.40885
//   = 5.9360850e-6 m³/s.
TEST(Actuator, FlowIsTheValveModelsAtTheSaturatedSpool) {
  const Actuator plant(kPaper);
  EXPECT_NEAR(plant.valve_flow(10e-3, 1e6), 5.9360850e-6, 1e-12);
  const ValveModel v = valve_model(kPaper);
  for (const double u : {-20e-3, -3e-3, 0.0, 2e-3, 7.9e-3, 1.0}) {
    for (const double p_L : {-5e6, -1e6, 0.0, 2e6, 4e6}) {
      EXPECT_EQ(plant.valve_flow(u, p_L), v.flow(sat(u, kPaper.spool), p_L)) << u << " " << p_L;
    }
  }
}

TEST(ThetaTerms, PaperValuesByHand) {
  // √ρ = √850 = 29.154759474226502;  C_d ω = 0.62·2.04e-5 = 1.2648e-5 m
  // θ_z1 = V_t√ρ/(4β_e C_d ω) = 1.74e-5·29.15476/(4·7e8·1.2648e-5) = 5.072928e-4/35414.4
  //      = 1.4324479e-8                                                     eq. (4)
  EXPECT_NEAR(theta_z1(kPaper), 1.432447859773259e-08, 1e-20);
  // θ_z2 = A_p√ρ/(C_d ω) = 2.01e-4·29.15476/1.2648e-5 = 5.860107e-3/1.2648e-5 = 463.3228   eq. (5)
  EXPECT_NEAR(theta_z2(kPaper), 463.32279050597145, 1e-10);
  // θ_z3 = C_tl√ρ/(C_d ω) = 2.5e-11·29.15476/1.2648e-5 = 5.7627213e-5 (consistent with eq. 2)
  EXPECT_NEAR(theta_z3(kPaper), 5.762721274949894e-05, 1e-17);
  // eq. (6) as printed divides once more by A_p: 5.7627213e-5/2.01e-4 = 0.2867026
  EXPECT_NEAR(theta_z3_as_printed(kPaper), 0.286702550992532, 1e-12);
}

TEST(ThetaTerms, ThetaZ0HasTheSignInsideTheRoot) {
  // θ_z0 = √(p_s − sgn(u) p_L): u > 0, p_L = 1e5 → √3.9e6 = 1974.8418; u < 0 → √4.1e6
  EXPECT_NEAR(theta_z0(kPaper, 1e5, 1e-3), 1974.84176581315, 1e-9);
  EXPECT_NEAR(theta_z0(kPaper, 1e5, -1e-3), std::sqrt(4.1e6), 1e-9);
  EXPECT_EQ(theta_z0(kPaper, 5e6, 1e-3), 0.0);  // clamped, not NaN
}

TEST(Derivatives, HandValues) {
  const Actuator act(kPaper);
  // x = (y, ẏ, p_L) = (0.01 m, 0.02 m/s, 2e5 Pa), u = 4e-3 m (inside the limits)
  const State x{0.01, 0.02, 2e5};
  StateDerivative d;
  act.derivatives(x, 4e-3, d);
  EXPECT_EQ(d.dy_m_s, 0.02);
  // (1): ÿ = (−2200·0.02 − 0 + 2.01e-4·2e5 − 0)/3 = (−44 + 40.2)/3 = −1.2666… m/s²
  EXPECT_NEAR(d.dv_m_s2, -3.8 / 3.0, 1e-12);
  // (2): 4β_e/V_t = 2.8e9/1.74e-5 = 1.6091954e14 Pa/m³
  //   −A_p ẏ = −4.02e-6, −C_tl p_L = −5e-6,
  //   Q = 1.2648e-5·4e-3·√((4e6 − 2e5)/850) = 5.0592e-8·66.86246 = 3.382706e-6 m³/s
  //   ṗ_L = 1.6091954e14·(−4.02e-6 − 5e-6 + 3.382706e-6) = 1.6091954e14·(−5.637294e-6)
  //       = −9.071508e8 Pa/s
  const double q = 0.62 * 2.04e-5 * 4e-3 * std::sqrt(3.8e6 / 850.0);
  EXPECT_NEAR(q, 3.382706e-6, 1e-12);
  EXPECT_NEAR(d.dp_L_pa_s, 2.8e9 / 1.74e-5 * (-4.02e-6 - 5e-6 + q), 1.0);
  EXPECT_NEAR(d.dp_L_pa_s, -9.071508e8, 1e3);
}

TEST(Derivatives, SpoolIsSaturatedInsideThePlant) {
  const Actuator act(kPaper);
  const State x{0.0, 0.0, 1e5};
  StateDerivative at_limit, beyond;
  act.derivatives(x, 7.9e-3, at_limit);
  act.derivatives(x, 0.5, beyond);
  EXPECT_EQ(at_limit.dp_L_pa_s, beyond.dp_L_pa_s);
}

TEST(Eq9, AgreesWithEq2OnRandomStates) {
  // θ_z1·ṗ_L from (2) must equal −θ_z2 ẏ − θ_z3 p_L + θ_z0 u − δ̄ from (9), saturated or not.
  const Actuator act(kPaper);
  const double th1 = theta_z1(kPaper);
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> y(-0.03, 0.06), v(-0.05, 0.05), p(-0.99 * 40e5, 0.99 * 40e5),
      u(-0.03, 0.03);
  for (int i = 0; i < 5000; ++i) {
    const State x{y(rng), v(rng), p(rng)};
    const double ui = u(rng);
    StateDerivative d;
    act.derivatives(x, ui, d);
    const double lhs = th1 * d.dp_L_pa_s;
    const double rhs = scaled_pressure_rate_eq9(kPaper, x, ui);
    // Terms are O(θ_z2·|ẏ|) ≈ 25; rounding of the two groupings differs by ~1e-14 relative.
    const double scale = std::abs(theta_z2(kPaper) * x.v_m_s) + std::abs(theta_z3(kPaper) * x.p_L_pa) +
                         std::abs(theta_z0(kPaper, x.p_L_pa, ui) * ui) + 1e-300;
    EXPECT_NEAR(lhs, rhs, 1e-12 * scale) << "state " << x.y_m << "," << x.v_m_s << "," << x.p_L_pa << " u=" << ui;
  }
}

TEST(Eq9, PrintedTheta3WouldNotAgree) {
  // With eq. (6) as printed the leakage term is 1/A_p ≈ 4975 times too large: a regression
  // guard for the resolution documented in actuator.hpp.
  const Actuator act(kPaper);
  const State x{0.0, 0.0, 1e6};
  StateDerivative d;
  act.derivatives(x, 0.0, d);
  const double lhs = theta_z1(kPaper) * d.dp_L_pa_s;
  EXPECT_NEAR(lhs, -theta_z3(kPaper) * 1e6, 1e-12);
  EXPECT_GT(std::abs(theta_z3_as_printed(kPaper) * 1e6 + lhs), 100.0 * std::abs(lhs));
}

TEST(DeltaBar, IsThetaZ0TimesExcess) {
  // u = 10 mm, p_L = 0: δ = 2.1 mm, θ_z0 = √4e6 = 2000 → δ̄ = 4.2 (eq. 10)
  EXPECT_NEAR(delta_bar(kPaper, 0.0, 1e-2), 4.2, 1e-12);
  EXPECT_EQ(delta_bar(kPaper, 0.0, 1e-3), 0.0);
}

TEST(ActuatorParams, ValidateReportsEveryProblemAtOnce) {
  ActuatorParams p;
  p.mass_kg = -1.0;
  p.piston_area_m2 = 0.0;
  p.spool.upper_m = std::nan("");
  try {
    p.validate();
    FAIL() << "expected ValidationError";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.problems().size(), 3u);
    EXPECT_EQ(e.problems()[0].field, "plant.mass_kg");
    EXPECT_EQ(e.problems()[1].field, "plant.piston_area_m2");
    EXPECT_EQ(e.problems()[2].message(), "valve.spool_upper_m = nan: must be finite and > 0");
    EXPECT_EQ(std::string(e.what()),
              "plant.mass_kg = -1: must be finite and > 0\n"
              "plant.piston_area_m2 = 0: must be finite and > 0\n"
              "valve.spool_upper_m = nan: must be finite and > 0");
  }
}

TEST(ActuatorParams, ValidateNamesFieldValueAndRange) {
  ActuatorParams p;
  EXPECT_NO_THROW(p.validate());
  p.mass_kg = -3.0;
  try {
    p.validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "plant.mass_kg = -3: must be finite and > 0");
  }
  ActuatorParams q;
  q.leakage_m3_s_pa = std::nan("");
  EXPECT_THROW(q.validate(), std::invalid_argument);
  ActuatorParams s;
  s.spool.lower_m = 1e-3;  // the valve could never close
  EXPECT_THROW(s.validate(), std::invalid_argument);
  ActuatorParams z;
  z.damping_n_s_m = 0.0;  // allowed: ≥ 0
  EXPECT_NO_THROW(z.validate());
  EXPECT_THROW(Actuator{p}, std::invalid_argument);
}

}  // namespace
}  // namespace ehs
