// The paper's law in float (single_precision.hpp): the same equations as in double, and the
// closed loop they close on the paper's plant.
#include "ehs/core/control/single_precision.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs {
namespace {

struct NullSink {
  void operator()(const Sample&) noexcept {}
};

TEST(SinglePrecision, ThePapersLawHasOneAndPidHasNone) {
  EXPECT_TRUE(has_single_precision(ControllerType::of<RobustNnBackstepping>()));
  EXPECT_TRUE(has_single_precision(ControllerType::of<RobustBackstepping>()));
  EXPECT_FALSE(has_single_precision(ControllerType::of<Pid>()));
  const Scenario s = paper_scenario();
  EXPECT_THROW(with_single_precision_law(ControllerType::of<Pid>(), s.controllers, s.nominal(), [](auto&) {}),
               std::invalid_argument);
  // Validated as in double: an invalid gain throws.
  ControllerConfigs bad = s.controllers;
  bad.get<RobustNnConfig>().k_e = -1.0;
  EXPECT_THROW(RobustNnBacksteppingF32(bad.get<RobustNnConfig>(), s.nominal()), std::invalid_argument);
}

TEST(SinglePrecision, EachEquationIsTheDoubleOnesToFloatPrecision) {
  const Scenario s = paper_scenario();
  const RobustNnBackstepping d(s.config<RobustNnConfig>(), s.nominal());
  const RobustNnBacksteppingF32 f(s.config<RobustNnConfig>(), s.nominal());
  // A float's relative rounding is 2^-24 = 6e-8 an operation; each equation is a few operations.
  const double tol = 1e-6;
  for (const double r : {-2e-2, -3e-4, -2.24e-5, 0.0, 1e-6, 2.24e-5, 5e-3}) {
    const double pd = d.virtual_pressure(r);
    EXPECT_NEAR(f.virtual_pressure(static_cast<float>(r)), pd, tol * std::abs(pd) + 1e-3) << r;
  }
  for (const double z : {-3e6, -1e4, -1.0, 0.0, 2.0, 5e5}) {
    EXPECT_NEAR(f.activation(static_cast<float>(z)), d.activation(z), 1e-6) << z;
    const double t = d.robust_term(z);
    EXPECT_NEAR(f.robust_term(static_cast<float>(z)), t, tol * std::abs(t) + 1e-6) << z;
    for (const double p_L : {-2e6, 0.0, 3.5e6}) {
      const double th = d.theta_z0_for(z, p_L);
      EXPECT_NEAR(f.theta_z0_for(static_cast<float>(z), static_cast<float>(p_L)), th, tol * th) << z << " " << p_L;
    }
  }
}

/// The window error and RMS of the paper's study, sampled at 0.1 ms, with the law in float or
/// in double.
Metrics paper_metrics(bool single) {
  Scenario s = paper_scenario();
  s.sim.mode = SimMode::sampled;
  s.sim.duration_s = 23.0;  // through the paper's window [22, 23] s
  NullSink sink;
  if (!single) return run_scenario(s, sink).metrics;
  ScenarioRunner runner(s);
  with_single_precision_law(s.controller_type, s.controllers, s.nominal(), [&](auto& law) {
    LawAsExternalController external(law, s.sim.sample_time_s);
    EXPECT_EQ(runner.run_with(external, sink).status, SimStatus::ok);
  });
  return runner.metrics();
}

TEST(SinglePrecision, ThePapersClosedLoopKeepsItsWindowErrorWithinOnePercent) {
  // The law as written, in float: p_L ~ 1e6 Pa has a float spacing of 0.06-0.25 Pa, far above
  // ε_z/ρ_z = 1e-6 Pa, so (25)'s relay is sign(z) in float; in double it is too, to within the
  // sample's change of z. Measured (docs/embedded.md): 2.4278 against 2.4267 mm, RMS 1.8651
  // against 1.8650 mm over 40 s.
  const Metrics d = paper_metrics(false);
  const Metrics f = paper_metrics(true);
  ASSERT_EQ(d.windows.size(), 1U);
  ASSERT_EQ(f.windows.size(), 1U);
  EXPECT_GT(d.windows[0].max_abs_error_m, 1e-3);  // the study's own error, ~2.4 mm
  EXPECT_NEAR(f.windows[0].max_abs_error_m, d.windows[0].max_abs_error_m, 0.01 * d.windows[0].max_abs_error_m);
  EXPECT_NEAR(f.rms_error_m, d.rms_error_m, 0.01 * d.rms_error_m);
  // Not the same run: float's rounding does change the loop.
  EXPECT_NE(f.windows[0].max_abs_error_m, d.windows[0].max_abs_error_m);
}

}  // namespace
}  // namespace ehs
