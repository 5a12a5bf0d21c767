// Adaptive loops take steps at their floor dt whatever the error estimate says (the sliding
// stretches of the robust terms, where no step meets the tolerance). Such steps are counted
// and their error estimates in y added up, so that a run resolved only to a coarse floor is
// said, and a divergence the floor caused is the integrator's failure, not the loop's.
#include <gtest/gtest.h>

#include <cmath>

#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/integrator_registry.hpp"
#include "ehs/core/sim/step_size_control.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs {
namespace {

struct NoRows {
  void operator()(const Sample&) {}
};

SimResult paper_run(Integrator integ, double dt_s) {
  Scenario s = paper_scenario(true);
  s.sim.integrator = integ;
  s.sim.dt_s = dt_s;
  NoRows rows;
  return run_scenario(s, rows).sim;
}

// The window error of the paper's run against the converged 2.1251 mm: at the default floor
// 1e-5 s it is 2.12506 mm; at 5e-5 s ros34pw2 gives 2.11304 mm (12 µm off) and dopri5
// 2.41460 mm; at 1e-4 s ros34pw2 leaves the finite numbers at t = 29.8 s while rk4 at the same
// dt runs. The floor steps' error estimates in y add up to 1.3e-9, 1.6e-6 and 0.17 m there
// (dopri5 at 5e-5 s: 7.7e-6 m), against a limit of 10 × rel_tol × 1 cm = 1e-7 m.
TEST(FloorSteps, ACoarseFloorIsSaidAndItsDivergenceIsTheIntegrators) {
  const SimResult fine = paper_run(integrator_of<Ros34pw2Integrator>(), 1e-5);
  EXPECT_EQ(fine.status, SimStatus::ok);
  EXPECT_GT(fine.floor_steps, 0u);  // the sliding stretches: taken at the floor by design
  EXPECT_DOUBLE_EQ(fine.floor_error_limit_y_m, 1e-7);
  EXPECT_LT(fine.floor_error_y_m, 1e-8);
  EXPECT_FALSE(fine.floor_limited());

  for (const Integrator integ : {integrator_of<Ros34pw2Integrator>(), integrator_of<Dopri5Integrator>()}) {
    const SimResult coarse = paper_run(integ, 5e-5);
    EXPECT_EQ(coarse.status, SimStatus::ok);
    EXPECT_GT(coarse.floor_error_y_m, 1e-6);
    EXPECT_TRUE(coarse.floor_limited());
  }

  const SimResult broken = paper_run(integrator_of<Ros34pw2Integrator>(), 1e-4);
  EXPECT_EQ(broken.status, SimStatus::unresolved);
  EXPECT_NEAR(broken.t_end_s, 29.8, 0.1);
  const SimResult rk4 = paper_run(integrator_of<Rk4Integrator>(), 1e-4);
  EXPECT_EQ(rk4.status, SimStatus::ok);
  EXPECT_EQ(rk4.floor_steps, 0u);  // fixed steps have no floor to be forced at
  EXPECT_FALSE(rk4.floor_limited());
}

// The step control's floor of log(err) is a literal (so that its constructor is constexpr
// for clang too): it must be the double std::log gives, bit for bit, or every run would move.
TEST(FloorSteps, TheStepControlsLogFloorIsStdLog) {
  EXPECT_EQ(detail::PiStepControl::kLogErrFloor, std::log(1e-4));
}

}  // namespace
}  // namespace ehs
