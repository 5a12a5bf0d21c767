// ADRC (Gao 2003): the observer's and the feedback's gains from the bandwidths, b0 from
// eqs. (1)-(2), and the law and the observer's rates at a state, each by hand.
#include "ehs/core/control/adrc.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace ehs {
namespace {

AdrcConfig config(AdrcModel model, double wc, double wo, bool linearise) {
  AdrcConfig c;
  c.model = model;
  c.controller_bandwidth_rad_s = wc;
  c.observer_bandwidth_rad_s = wo;
  c.flow_linearisation = linearise;
  return c;
}

// Table I's plant: C_d ω √(p_s/ρ) = 0.62 · 2.04e-5 m · √(40e5/850) = 8.676456e-4 m²/s.
//   first order: b0 = 8.676456e-4 / A_p (2.01e-4 m²) = 4.316645 1/s
//   third order: b0 = A_p/m · 4β_e/V_t · 8.676456e-4 = 6.7e-5 · 1.609195e14 · 8.676456e-4
//                   = 9.354616e6 1/s³
TEST(Adrc, InputGainFromThePlant) {
  const ActuatorParams p;
  EXPECT_NEAR(Adrc::nominal_b0(AdrcModel::first_order, p), 4.3166449848407, 1e-12);
  EXPECT_NEAR(Adrc::nominal_b0(AdrcModel::third_order, p) / 9354616.231630988, 1.0, 1e-12);
  AdrcConfig c;
  c.b0_scale = 0.5;
  EXPECT_NEAR(Adrc(c, p).b0(), 0.5 * 4.3166449848407, 1e-12);
}

// (s + ω_o)² = s² + 2ω_o s + ω_o²;  (s + ω_o)⁴ = s⁴ + 4ω_o s³ + 6ω_o² s² + 4ω_o³ s + ω_o⁴;
// (s + ω_c)³ = s³ + 3ω_c s² + 3ω_c² s + ω_c³, so k_1 = ω_c³, k_2 = 3ω_c², k_3 = 3ω_c.
TEST(Adrc, BandwidthParameterisedGains) {
  const Adrc first(config(AdrcModel::first_order, 50.0, 150.0, false), ActuatorParams{});
  EXPECT_EQ(first.order(), 1u);
  EXPECT_EQ(first.observer_gains(), (std::array<double, 4>{300.0, 22500.0, 0.0, 0.0}));
  EXPECT_EQ(first.feedback_gains(), (std::array<double, 3>{50.0, 0.0, 0.0}));
  const Adrc third(config(AdrcModel::third_order, 10.0, 100.0, false), ActuatorParams{});
  EXPECT_EQ(third.order(), 3u);
  EXPECT_EQ(third.observer_gains(), (std::array<double, 4>{400.0, 6e4, 4e6, 1e8}));
  EXPECT_EQ(third.feedback_gains(), (std::array<double, 3>{1000.0, 300.0, 30.0}));
}

TEST(Adrc, FirstOrderLawByHand) {
  const Adrc adrc(config(AdrcModel::first_order, 50.0, 150.0, false), ActuatorParams{});
  // y_d = 10.1 mm, ẏ_d = 1 mm/s; y = 10 mm, ẏ = 3 mm/s; ŷ = z_1 = 9.9 mm, f̂ = z_2 = 2 mm/s.
  //   u0 = ω_c (y_d − z_1) + ẏ_d = 50 · 2e-4 + 1e-3 = 0.011 m/s
  //   u  = (u0 − z_2)/b0 = 0.009/4.316645 = 2.0849526e-3 m (inside ±7.9 mm)
  //   ε  = y − z_1 = 1e-4 m
  //   ż_1 = z_2 + β_1 ε + b0 u = 2e-3 + 300 · 1e-4 + 0.009 = 0.041 m/s;  ż_2 = β_2 ε = 2.25 m/s²
  Adrc::StateVector dx{};
  ControlSignals out;
  adrc.evaluate({10e-3, 3e-3, 0.0}, {10.1e-3, 1e-3, 0.0, 0.0}, {9.9e-3, 2e-3, 0.0, 0.0}, dx, out);
  EXPECT_NEAR(out.u_m, 2.0849525572768715e-3, 1e-15);
  EXPECT_NEAR(out.e_m, 1e-4, 1e-16);
  EXPECT_NEAR(out.r_m_s, 1e-3 - 3e-3, 1e-16);
  EXPECT_NEAR(dx[0], 0.041, 1e-14);
  EXPECT_NEAR(dx[1], 2.25, 1e-12);
  EXPECT_EQ(dx[2], 0.0);
  EXPECT_EQ(dx[3], 0.0);
  // Its signals: the feedback u0/b0, the compensation −z_2/b0, the observer's error ε.
  EXPECT_NEAR(out.own[0], 0.002548275347782843, 1e-15);
  EXPECT_NEAR(out.own[1], -0.0004633227905059715, 1e-15);
  EXPECT_NEAR(out.own[2], 1e-4, 1e-16);
}

TEST(Adrc, ThirdOrderLawByHand) {
  const Adrc adrc(config(AdrcModel::third_order, 10.0, 100.0, false), ActuatorParams{});
  // y_d = 10 mm, ẏ_d = 2 mm/s, ÿ_d = 1 m/s², y_d''' = 5 m/s³; y = 10 mm;
  // z = [9.99 mm, 1 mm/s, 0.5 m/s², 20 m/s³].
  //   u0 = 1000 · 1e-5 + 300 · 1e-3 + 30 · 0.5 + 5 = 20.31 m/s³
  //   u  = (u0 − z_4)/b0 = 0.31/9.354616e6 = 3.3138719e-8 m;  ε = 1e-5 m
  //   ż = [z_2 + 400 ε, z_3 + 6e4 ε, z_4 + 4e6 ε + b0 u, 1e8 ε] = [5e-3, 1.1, 60.31, 1000]
  Adrc::StateVector dx{};
  ControlSignals out;
  adrc.evaluate({10e-3, 0.0, 0.0}, {10e-3, 2e-3, 1.0, 5.0}, {9.99e-3, 1e-3, 0.5, 20.0}, dx, out);
  EXPECT_NEAR(out.u_m / 3.3138719144008237e-08, 1.0, 1e-9);
  EXPECT_NEAR(dx[0], 5e-3, 1e-13);
  EXPECT_NEAR(dx[1], 1.1, 1e-11);
  EXPECT_NEAR(dx[2], 60.31, 1e-9);
  EXPECT_NEAR(dx[3], 1000.0, 1e-7);
}

TEST(Adrc, FlowLinearisationDividesByTheValvesRootAndFeedsTheObserverTheFlow) {
  // At p_L = p_s/2 and v > 0: θ = √(p_s/2), u = v √p_s/θ = √2 v; the flow the valve gives for
  // that u is b0 u θ/√p_s = b0 v, so the observer's rates are those of the unlinearised law
  // at p_L = 0.
  const ActuatorParams p;
  const Adrc on(config(AdrcModel::first_order, 50.0, 150.0, true), p);
  const Adrc off(config(AdrcModel::first_order, 50.0, 150.0, false), p);
  const Adrc::StateVector z{9.9e-3, 2e-3, 0.0, 0.0};
  const ReferenceSample ref{10.1e-3, 1e-3, 0.0, 0.0};
  Adrc::StateVector d_on{};
  Adrc::StateVector d_off{};
  ControlSignals s_on;
  ControlSignals s_off;
  on.evaluate({10e-3, 0.0, 0.5 * p.supply_pressure_pa}, ref, z, d_on, s_on);
  off.evaluate({10e-3, 0.0, 0.0}, ref, z, d_off, s_off);
  EXPECT_NEAR(s_on.u_m, std::sqrt(2.0) * s_off.u_m, 1e-15);
  EXPECT_NEAR(d_on[0], d_off[0], 1e-15);
  EXPECT_NEAR(d_on[1], d_off[1], 1e-15);
}

TEST(Adrc, TheObserverSeesTheSaturatedSpool) {
  // A 10 mm error asks u = (50 · 0.01 − 0)/4.3166 = 0.1158 m, beyond u_u = 7.9 mm: the
  // observer integrates b0 · 7.9e-3, not b0 u, so it does not wind up.
  const ActuatorParams p;
  const Adrc adrc(config(AdrcModel::first_order, 50.0, 150.0, false), p);
  Adrc::StateVector dx{};
  ControlSignals out;
  adrc.evaluate({0.0, 0.0, 0.0}, {0.01, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}, dx, out);
  EXPECT_NEAR(out.u_m, 0.5 / 4.3166449848407, 1e-12);
  EXPECT_NEAR(dx[0], 4.3166449848407 * p.spool.upper_m, 1e-12);
}

TEST(Adrc, RefusesBadGainsAndNonFiniteInputs) {
  AdrcConfig c;
  c.observer_bandwidth_rad_s = 0.0;
  EXPECT_THROW(Adrc(c, ActuatorParams{}), std::invalid_argument);
  c = AdrcConfig{};
  c.b0_scale = -1.0;
  EXPECT_THROW(Adrc(c, ActuatorParams{}), std::invalid_argument);
  EXPECT_THROW((void)parse_adrc_model("second_order"), std::invalid_argument);
  const Adrc adrc(AdrcConfig{}, ActuatorParams{});
  Adrc::StateVector dx{1.0, 1.0, 1.0, 1.0};
  ControlSignals out;
  adrc.evaluate({std::nan(""), 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}, {}, dx, out);
  EXPECT_FALSE(out.measurement_ok);
  EXPECT_EQ(dx, (Adrc::StateVector{}));
}

}  // namespace
}  // namespace ehs
