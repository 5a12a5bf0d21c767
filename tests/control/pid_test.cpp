#include "ehs/core/control/pid.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace ehs {
namespace {

constexpr SpoolLimits kSpool{-7.9e-3, 7.9e-3};

PidConfig gains(AntiWindup aw) {
  PidConfig c;
  c.k_p = 100.0;
  c.k_i = 500.0;
  c.k_d = 0.02;
  c.derivative_filter_rad_s = 1000.0;
  c.feedforward_s = 0.5;
  c.anti_windup = aw;
  c.tracking_time_s = 0.01;
  return c;
}

TEST(Pid, LawByHand) {
  const Pid pid(gains(AntiWindup::none), kSpool);
  // y_d = 10 mm, ẏ_d = 2 mm/s; y = 9.9 mm, ẏ = 1 mm/s; x_I = 1e-4 m, x_f = 5e-5 m.
  // e = 1e-4 m; D = K_d N (e − x_f) = 0.02·1000·5e-5 = 1e-3 m
  // v = 100·1e-4 + 1e-4 + 1e-3 + 0.5·2e-3 = 0.01 + 0.0001 + 0.001 + 0.001 = 0.0121 m
  // dx_I/dt = K_i e = 0.05 m/s; dx_f/dt = N (e − x_f) = 0.05 m/s; r = ẏ_d − ẏ = 1e-3 m/s
  Pid::StateVector dx{};
  ControlSignals out;
  pid.evaluate({9.9e-3, 1e-3, 0.0}, {10e-3, 2e-3, 0.0, 0.0}, {1e-4, 5e-5}, dx, out);
  EXPECT_NEAR(out.u_m, 0.0121, 1e-15);
  EXPECT_NEAR(out.e_m, 1e-4, 1e-18);
  EXPECT_NEAR(out.r_m_s, 1e-3, 1e-18);
  EXPECT_NEAR(dx[0], 0.05, 1e-15);
  EXPECT_NEAR(dx[1], 0.05, 1e-15);
  EXPECT_TRUE(out.measurement_ok);
  // Its own signals (kSignals): the four terms above, by hand.
  ASSERT_EQ(Pid::kSignals.size(), 4u);
  EXPECT_EQ(Pid::kSignals[0].name, "pid_p");
  EXPECT_NEAR(out.own[0], 0.01, 1e-15);    // K_p e
  EXPECT_NEAR(out.own[1], 1e-4, 1e-18);    // x_I
  EXPECT_NEAR(out.own[2], 1e-3, 1e-15);    // D
  EXPECT_NEAR(out.own[3], 1e-3, 1e-15);    // K_ff ẏ_d
  EXPECT_EQ(out.own[4], 0.0);
}

TEST(Pid, AntiWindupLawsByHand) {
  // v = 12.1 mm is 4.2 mm over u_u = 7.9 mm; e = 1e-4 m pushes further out (e·(v − sat v) > 0).
  const double e = 1e-4;
  const double v = 0.0121;
  // back-calculation: K_i e − (v − sat v)/T_t = 0.05 − 0.0042/0.01 = 0.05 − 0.42 = −0.37
  EXPECT_NEAR(Pid(gains(AntiWindup::back_calculation), kSpool).integrator_rate(e, v), -0.37, 1e-12);
  // clamping: integration stops while it deepens saturation ...
  EXPECT_EQ(Pid(gains(AntiWindup::clamping), kSpool).integrator_rate(e, v), 0.0);
  // ... and goes on when the error pulls back out of it, or inside the limits
  EXPECT_NEAR(Pid(gains(AntiWindup::clamping), kSpool).integrator_rate(-e, v), -0.05, 1e-15);
  EXPECT_NEAR(Pid(gains(AntiWindup::clamping), kSpool).integrator_rate(e, 1e-3), 0.05, 1e-15);
  // none: always K_i e; back-calculation inside the limits is K_i e too
  EXPECT_NEAR(Pid(gains(AntiWindup::none), kSpool).integrator_rate(e, v), 0.05, 1e-15);
  EXPECT_NEAR(Pid(gains(AntiWindup::back_calculation), kSpool).integrator_rate(e, 1e-3), 0.05, 1e-15);
}

TEST(Pid, AntiWindupBoundsTheIntegratorUnderPersistentSaturation) {
  // A constant error the valve cannot remove (e = 1 m: v far above u_u) for 1 s at 1 kHz.
  // Without anti-windup x_I grows as K_i e t = 500 m; back-calculation holds it where
  // K_i e = (v − sat v)/T_t, i.e. v − u_u = K_i e T_t = 5 m with v = K_p e + x_I, so
  // x_I = 5 + 0.0079 − 100 = −94.9921 m (reached: 1 s is 100 T_t; Euler at dt/T_t = 0.1 is
  // stable and has the same fixed point). Clamping never integrates.
  auto run = [](AntiWindup aw) {
    PidConfig c = gains(aw);
    c.k_d = 0.0;
    c.feedforward_s = 0.0;
    Pid pid(c, kSpool);
    for (int k = 0; k < 1000; ++k) pid.update({0.0, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0}, 1e-3);
    return pid.states()[0];
  };
  EXPECT_NEAR(run(AntiWindup::none), 500.0, 1e-9);
  EXPECT_NEAR(run(AntiWindup::back_calculation), -94.9921, 1e-9);
  EXPECT_EQ(run(AntiWindup::clamping), 0.0);
}

TEST(Pid, SampledUpdateIsEulerOfTheLaw) {
  Pid pid(gains(AntiWindup::none), kSpool);
  const Measurement m{9.9e-3, 1e-3, 0.0};
  const ReferenceSample r{10e-3, 2e-3, 0.0, 0.0};
  // From x = 0: e = 1e-4, D = K_d N e = 2e-3, v = 0.01 + 0 + 2e-3 + 1e-3 = 0.013;
  // x_I ← 0 + 1e-4·(500·1e-4) = 5e-6, x_f ← 0 + 1e-4·1000·1e-4 = 1e-5.
  EXPECT_NEAR(pid.update(m, r, 1e-4), 0.013, 1e-15);
  EXPECT_NEAR(pid.states()[0], 5e-6, 1e-18);
  EXPECT_NEAR(pid.states()[1], 1e-5, 1e-18);
  // A NaN measurement holds u and freezes the states.
  EXPECT_NEAR(pid.update({std::nan(""), 0.0, 0.0}, r, 1e-4), 0.013, 1e-15);
  EXPECT_TRUE(pid.fault());
  EXPECT_NEAR(pid.states()[0], 5e-6, 1e-18);
  pid.reset();
  EXPECT_EQ(pid.states()[0], 0.0);
  EXPECT_FALSE(pid.fault());
}

TEST(Pid, RejectsBadGains) {
  PidConfig c;
  c.k_p = -1.0;
  c.derivative_filter_rad_s = 0.0;
  c.tracking_time_s = std::numeric_limits<double>::infinity();
  try {
    Pid p(c, kSpool);
    FAIL() << "accepted bad gains";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.problems().size(), 3u);
    EXPECT_EQ(e.problems()[0].field, "pid.k_p");
  }
  EXPECT_EQ(parse_anti_windup("clamping"), AntiWindup::clamping);
  EXPECT_THROW((void)parse_anti_windup("integrate"), std::invalid_argument);
}

}  // namespace
}  // namespace ehs
