// What check and run warn of in a valid scenario: the valve's steady speed against the plant
// itself (eqs. 1-2 integrated with the spool held open until the piston's speed settles: a
// second method, not the formula), the paper's reference just above it, and unit slips.
#include "ehs/core/sim/plausibility.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "ehs/core/model/actuator.hpp"

namespace ehs {
namespace {

// RK4 at 1e-6 s for 1 s from rest with the spool held at x: the speed at the end.
double settled_speed(const ActuatorParams& p, double x) {
  const Actuator plant(p);
  Actuator::StateVector s = Actuator::initial(State{0.029, 0.0, 0.0});
  const double h = 1e-6;
  for (int i = 0; i < 1'000'000; ++i) {
    Actuator::StateVector k1, k2, k3, k4, tmp;
    const double t = i * h;
    plant.derivatives(t, s, x, k1);
    for (std::size_t c = 0; c < 3; ++c) tmp[c] = s[c] + 0.5 * h * k1[c];
    plant.derivatives(t + 0.5 * h, tmp, x, k2);
    for (std::size_t c = 0; c < 3; ++c) tmp[c] = s[c] + 0.5 * h * k2[c];
    plant.derivatives(t + 0.5 * h, tmp, x, k3);
    for (std::size_t c = 0; c < 3; ++c) tmp[c] = s[c] + h * k3[c];
    plant.derivatives(t + h, tmp, x, k4);
    for (std::size_t c = 0; c < 3; ++c) s[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
  }
  return s[1];
}

TEST(Plausibility, TheSteadySpeedIsWhereThePlantSettles) {
  ActuatorParams p;  // Table I
  EXPECT_NEAR(steady_speed_m_s(p, 7.9e-3) / settled_speed(p, 7.9e-3), 1.0, 1e-6);
  EXPECT_NEAR(steady_speed_m_s(p, -7.9e-3) / settled_speed(p, -7.9e-3), 1.0, 1e-6);
  // The leakage through p_L = b v / A_p: about A_p / (A_p + C_tl b / A_p) of the no-load speed.
  EXPECT_NEAR(steady_speed_m_s(p, 7.9e-3), 0.01416, 1e-5);
  p.load_force_n = 20.0;  // a load against the piston: slower out, faster in
  EXPECT_NEAR(steady_speed_m_s(p, 7.9e-3) / settled_speed(p, 7.9e-3), 1.0, 1e-6);
  EXPECT_NEAR(steady_speed_m_s(p, -7.9e-3) / settled_speed(p, -7.9e-3), 1.0, 1e-6);
  EXPECT_LT(steady_speed_m_s(p, 7.9e-3), -steady_speed_m_s(p, -7.9e-3));
}

TEST(Plausibility, ThePapersReferenceIsFasterThanItsValve) {
  // 24.5 mm at 0.1 Hz asks for 15.39 mm/s; the valve gives 14.16: the paper saturates on purpose.
  const auto w = plausibility_warnings(Scenario{});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("0.01539 m/s outwards"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("at most 0.01416 m/s"), std::string::npos) << w[0];
  Scenario slow;
  slow.reference.params_of<Sinusoid>().amplitude_m = 20e-3;  // 12.6 mm/s
  EXPECT_TRUE(plausibility_warnings(slow).empty());
}

TEST(Plausibility, AUnitSlipIsNamed) {
  Scenario s;
  s.reference.params_of<Sinusoid>().amplitude_m = 20e-3;
  s.plant.spool.upper_m = 7.9;       // mm given as m
  s.plant.supply_pressure_pa = 40;   // bar given as Pa
  const auto w = plausibility_warnings(s);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].rfind("valve.spool_upper_m = 7.9 m is outside", 0), 0u) << w[0];
  EXPECT_EQ(w[1].rfind("plant.supply_pressure_pa = 40 Pa is outside", 0), 0u) << w[1];
  EXPECT_EQ(w[2].rfind("the reference asks for more speed", 0), 0u) << w[2];  // 40 Pa moves nothing
}

}  // namespace
}  // namespace ehs
