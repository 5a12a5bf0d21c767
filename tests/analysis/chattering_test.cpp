// The chattering index on closed-loop runs: with its anti-aliasing filter (metrics.hpp) it is
// a property of the solution, not of the integrator that found it.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/control/registry.hpp"
#include "ehs/core/sim/integrator_registry.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs {
namespace {

double chattering(ControllerType controller, Integrator integrator) {
  Scenario s = paper_scenario(true);
  s.sim.duration_s = 10.0;
  s.windows.clear();
  s.controller_type = controller;
  s.sim.integrator = integrator;
  // Solutions as close as 1e-7 makes them: at the default 1e-6, dopri5's spool on the smooth
  // law moves the index by 1.2e-4 of itself (0.0056803 against rk4's 0.0056810),
  // the solution's difference rather than the filter's.
  s.sim.rel_tol = 1e-7;
  NullSink sink;
  const RunOutcome out = run_scenario(s, sink);
  EXPECT_EQ(out.sim.status, SimStatus::ok);
  return out.metrics.chattering_index;
}

TEST(ChatteringIndex, TheSameOnEveryIntegrator) {
  const std::vector<Integrator> all = {integrator_of<Rk4Integrator>(), integrator_of<Bs3Integrator>(), integrator_of<Dopri5Integrator>(), integrator_of<Ros34pw2Integrator>()};
  // A smooth law: the solutions agree far below the spool's motion, so the index does to 1e-4
  // (measured: 0.005681 on all four).
  const double ref = chattering(ControllerType::of<Backstepping>(), integrator_of<Rk4Integrator>());
  for (const auto i : all) EXPECT_NEAR(chattering(ControllerType::of<Backstepping>(), i), ref, 1e-4 * ref);
  // The paper's law, whose relay (eq. 25) each integrator resolves its own way (rk4 steps it,
  // ros34pw2 takes its equivalent control): within 10 % of each other (0.00849 to 0.00886
  // measured), where the unfiltered index of the output samples spread by 5x on the 40 s run.
  std::vector<double> v;
  for (const auto i : all) v.push_back(chattering(ControllerType::of<RobustNnBackstepping>(), i));
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  EXPECT_LE(*hi / *lo, 1.10) << *lo << " to " << *hi;
}

}  // namespace
}  // namespace ehs
