// The paper's law carried through the spool (cf_backstepping.hpp): the command filter, the
// spool step and the compensating signal at a state, by hand; and the law reduces to the
// paper's when the filter holds exactly what the pressure stage asks for.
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

RobustNnConfig paper_without_nn() {
  RobustNnConfig c;  // Section V's gains
  c.nn_enabled = false;
  return c;
}

TEST(CfBackstepping, GainsFromThePlant) {
  const CfBackstepping law(paper_without_nn(), CommandFilterConfig{}, first_order_valve());
  // g k_q = (4 · 7e8/1.74e-5) · 0.62 · 2.04e-5/√850 = 6.981057e7; k_ξ = g k_q k_z, k_z = 1.5e-4.
  EXPECT_NEAR(law.pressure_flow_gain() / 69810568.89276856, 1.0, 1e-12);
  EXPECT_NEAR(law.compensation_rate_per_s() / 10471.585333915284, 1.0, 1e-12);
  EXPECT_EQ(law.spool_time_constant_s(), 1.6e-3);
  // A second-order spool is inverted as its first-order equivalent 2ζ/ω_n.
  ActuatorParams p = first_order_valve();
  p.valve_dynamics = parse_valve_dynamics("second_order");
  p.valve_natural_frequency_hz = 50.0;
  p.valve_damping_ratio = 0.5;
  EXPECT_NEAR(CfBackstepping(paper_without_nn(), CommandFilterConfig{}, p).spool_time_constant_s(),
              1.0 / (2.0 * std::numbers::pi * 50.0), 1e-15);
  EXPECT_EQ(CfBackstepping(paper_without_nn(), CommandFilterConfig{}, ActuatorParams{}).spool_time_constant_s(), 0.0);
}

TEST(CfBackstepping, LawByHand) {
  const CfBackstepping law(paper_without_nn(), CommandFilterConfig{}, first_order_valve());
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
  const CfBackstepping law(paper, CommandFilterConfig{}, plant);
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
  EXPECT_THROW(CfBackstepping(RobustNnConfig{}, f, ActuatorParams{}), std::invalid_argument);
  f = CommandFilterConfig{};
  f.damping_ratio = -1.0;
  EXPECT_THROW(CfBackstepping(RobustNnConfig{}, f, ActuatorParams{}), std::invalid_argument);
  const CfBackstepping law(RobustNnConfig{}, CommandFilterConfig{}, ActuatorParams{});
  CfBackstepping::StateVector dx{1, 1, 1, 1, 1};
  ControlSignals out;
  law.evaluate({std::nan(""), 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}, {}, dx, out);
  EXPECT_FALSE(out.measurement_ok);
  EXPECT_EQ(dx, (CfBackstepping::StateVector{}));
}

}  // namespace
}  // namespace ehs
