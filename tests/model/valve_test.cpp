#include "ehs/core/model/valve.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace ehs {
namespace {

// The paper's valve: C_d = 0.62, ω = 2.04e-5 m, ρ = 850 kg/m³, p_s = 40 bar.
constexpr double kCd = 0.62, kOmega = 2.04e-5, kRho = 850.0, kPs = 40e5;
const SpoolLimits kLim{};

// The plant's valve (Actuator::valve_flow calls ValveModel::flow; the controllers' gains are
// ValveModel::gain).
double q(double x_v, double p_L, ValveLaw law = ValveLaw::signed_load_pressure) {
  return ValveModel(kCd, kOmega, kRho, kPs, law, kLim).flow(x_v, p_L);
}

TEST(Saturation, ClampsToLimits) {
  EXPECT_EQ(sat(0.0, kLim), 0.0);
  EXPECT_EQ(sat(5e-3, kLim), 5e-3);
  EXPECT_EQ(sat(1e-2, kLim), 7.9e-3);
  EXPECT_EQ(sat(-1e-2, kLim), -7.9e-3);
  // δ = u − sat(u), eq. (8): 10 mm − 7.9 mm = 2.1 mm
  EXPECT_NEAR(saturation_excess(1e-2, kLim), 2.1e-3, 1e-18);
  EXPECT_EQ(saturation_excess(3e-3, kLim), 0.0);
}

TEST(ValveLaw, ZeroAtClosedSpool) {
  for (double p_L : {-50e5, -1e5, 0.0, 1e5, 39e5, 50e5}) EXPECT_EQ(q(0.0, p_L), 0.0);
}

TEST(ValveLaw, HandValueAtFullOpening) {
  // Q = C_d ω x_v √(p_s/ρ) = 0.62·2.04e-5·7.9e-3·√(4e6/850)
  //   = 1.2648e-5 · 7.9e-3 · 68.599 = 6.8544e-6 m³/s   (p_L = 0)
  EXPECT_NEAR(q(7.9e-3, 0.0), 6.8544005714285e-6, 1e-15);
}

TEST(ValveLaw, ReversesWithSpoolAndMagnitudeIsSymmetric) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> xv(1e-6, 7.9e-3), pl(-0.99 * kPs, 0.99 * kPs);
  for (int i = 0; i < 1000; ++i) {
    const double x = xv(rng), p = pl(rng);
    EXPECT_GT(q(x, p), 0.0);
    EXPECT_LT(q(-x, p), 0.0);
    // Symmetric magnitude: opening x against load p equals opening −x against load −p,
    // since both see the drop p_s − |…|: |Q(x, p)| = |Q(−x, −p)|.
    EXPECT_DOUBLE_EQ(q(x, p), -q(-x, -p));
  }
  // With p_L = 0 the law is odd in x_v.
  EXPECT_DOUBLE_EQ(q(3e-3, 0.0), -q(-3e-3, 0.0));
}

TEST(ValveLaw, SignInsideTheRoot) {
  // Positive spool meters from supply into the loaded chamber: drop p_s − p_L.
  // p_L = 1e6: √((4e6 − 1e6)/850) vs √((4e6 + 1e6)/850) for the negative spool.
  const double x = 5e-3, p = 1e6;
  EXPECT_NEAR(q(x, p), kCd * kOmega * x * std::sqrt(3e6 / kRho), 1e-18);
  EXPECT_NEAR(q(-x, p), -kCd * kOmega * x * std::sqrt(5e6 / kRho), 1e-18);
  // The unsigned variant ignores the sign: −x sees p_s − p_L as well.
  EXPECT_NEAR(q(-x, p, ValveLaw::unsigned_load_pressure), -kCd * kOmega * x * std::sqrt(3e6 / kRho), 1e-18);
}

TEST(ValveLaw, ClampsBeyondSupplyPressureWithoutNaN) {
  // |p_L| ≥ p_s against the spool direction: the root's argument is ≤ 0 → no flow, no NaN.
  EXPECT_EQ(q(5e-3, kPs), 0.0);
  EXPECT_EQ(q(5e-3, 2 * kPs), 0.0);
  EXPECT_EQ(q(-5e-3, -2 * kPs), 0.0);
  EXPECT_EQ(pressure_drop_root(kPs, 1e9, 1.0, ValveLaw::signed_load_pressure), 0.0);
  // Aiding direction stays finite and positive.
  EXPECT_TRUE(std::isfinite(q(5e-3, -2 * kPs)));
  EXPECT_GT(q(5e-3, -2 * kPs), 0.0);
  for (double p : {-1e12, -kPs, kPs, 1e12, std::numeric_limits<double>::max()}) {
    EXPECT_FALSE(std::isnan(q(7.9e-3, p))) << p;
    EXPECT_FALSE(std::isnan(q(-7.9e-3, p))) << p;
  }
}

TEST(ValveLaw, ParsesNames) {
  EXPECT_EQ(parse_valve_law("signed"), ValveLaw::signed_load_pressure);
  EXPECT_EQ(parse_valve_law("unsigned"), ValveLaw::unsigned_load_pressure);
  EXPECT_EQ(to_string(ValveLaw::unsigned_load_pressure), "unsigned");
  try {
    (void)parse_valve_law("merritt");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("signed, unsigned"), std::string::npos) << e.what();
  }
}

TEST(ValveModel, GainIsFlowPerSpoolWithTheFloorOnTheRoot) {
  const ValveModel v(kCd, kOmega, kRho, kPs, ValveLaw::signed_load_pressure, kLim);
  // Q/x_v = C_d ω √((p_s − sgn(x_v) p_L)/ρ) away from the floor.
  for (const double p_L : {-2e6, 0.0, 1e6, 3.5e6}) {
    for (const double x : {-4e-3, 2e-3}) {
      EXPECT_NEAR(v.gain(p_L, x > 0 ? 1.0 : -1.0, 1.0), q(x, p_L) / x, 1e-15) << p_L << " " << x;
    }
  }
  // At |p_L| ≥ p_s against the spool the plant's root is 0; a controller's floor keeps it > 0:
  // floor 1 Pa → gain C_d ω √(1/ρ).
  EXPECT_EQ(v.root(5e6, 1.0), 0.0);
  EXPECT_NEAR(v.gain(5e6, 1.0, 1.0), kCd * kOmega / std::sqrt(kRho), 1e-20);
  EXPECT_NEAR(floored_pressure_drop_root(kPs, 5e6, 1.0, ValveLaw::signed_load_pressure, 1e4), 100.0, 1e-12);
  // The sign rule itself: p_s − sgn(x_v)·p_L, or p_s − p_L under the unsigned law.
  EXPECT_EQ(pressure_drop(kPs, 1e6, -1.0, ValveLaw::signed_load_pressure), 5e6);
  EXPECT_EQ(pressure_drop(kPs, 1e6, -1.0, ValveLaw::unsigned_load_pressure), 3e6);
}

}  // namespace
}  // namespace ehs
