// The projection |ŵ| ≤ w̄ of the paper's controller (robust_nn_backstepping.hpp, weight_bound),
// in the closed loop of every integrator and in the sampled-data loop.
//
// weight_rate() alone does not keep ŵ inside the bound: it drops the outward rate only once
// |ŵ| ≥ w̄, so the step that crosses the bound ends past it, by up to h·|dŵ/dt| (some 1e-5
// here). What holds ŵ to [−w̄, w̄] is the clamp, RobustNnBackstepping::project, which each loop
// applies after each step or update: then ŵ reaches ±w̄ exactly and never passes it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "ehs/core/sim/closed_loop.hpp"
#include "ehs/core/sim/integrator_registry.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs {
namespace {

// Over the first 0.5 s of the paper run without a bound, ŵ falls steadily to about −0.33
// (z stays near −2e4 to −4e4 Pa while the piston follows the reference, and σz > 0 drives ŵ
// down by eq. 27). A bound of 0.1 is reached near t = 0.24 s and then held.
constexpr double kDuration = 0.5;
constexpr double kBound = 0.1;

Scenario short_paper_run(double bound) {
  Scenario s = paper_scenario(true);
  s.sim.duration_s = kDuration;
  s.windows.clear();
  s.config<RobustNnConfig>().weight_bound = bound;
  return s;
}

struct WeightRange {
  double max_abs = 0.0;   // max |ŵ| over every step
  double time_at_bound = 0.0;  // how long |ŵ| = w̄ was held (at steps with |ŵ| ≥ w̄)
  std::size_t samples = 0;
};

/// max |ŵ| over every step the loop reports (not only the output times).
WeightRange run_continuous(Integrator integrator, double bound) {
  const Scenario s = short_paper_run(bound);
  const Actuator plant(s.plant, s.load);
  const RobustNnBackstepping ctrl(s.config<RobustNnConfig>(), s.nominal());
  const Sinusoid ref(s.reference.params_of<Sinusoid>());
  WeightRange range;
  double t_prev = 0.0;
  bool at_bound_prev = false;
  auto observe = [&](const Sample& x) {
    const double a = std::abs(x.signals.w_hat);
    range.max_abs = std::max(range.max_abs, a);
    const bool at_bound = a >= bound;
    if (at_bound && at_bound_prev) range.time_at_bound += x.t_s - t_prev;
    at_bound_prev = at_bound;
    t_prev = x.t_s;
    ++range.samples;
  };
  const SimResult res = visit_integrator(integrator, [&](auto method) {
    return decltype(method)::type::simulate(plant, ctrl, ref, s.sim, observe);
  });
  EXPECT_EQ(res.status, SimStatus::ok);
  return range;
}

/// The sampled-data loop at T_s = 1e-4 s (10 sub-steps of dt); ŵ as each update leaves it.
WeightRange run_sampled(double bound) {
  Scenario s = short_paper_run(bound);
  s.sim.mode = SimMode::sampled;
  s.sim.sample_time_s = 1e-4;
  const Actuator plant(s.plant, s.load);
  RobustNnBackstepping ctrl(s.config<RobustNnConfig>(), s.nominal());
  const Sinusoid ref(s.reference.params_of<Sinusoid>());
  WeightRange range;
  const std::size_t m = s.sim.substeps();
  double t_prev = 0.0;
  bool at_bound_prev = false;
  auto observe = [&](const Sample& x) {
    if (x.step % m != 0) return;
    // Sample::w_hat is ŵ(t_k) used by this update; the controller holds the one it produced.
    const double a = std::max(std::abs(x.signals.w_hat), std::abs(ctrl.w_hat()));
    range.max_abs = std::max(range.max_abs, a);
    const bool at_bound = a >= bound;
    if (at_bound && at_bound_prev) range.time_at_bound += x.t_s - t_prev;
    at_bound_prev = at_bound;
    t_prev = x.t_s;
    ++range.samples;
  };
  const SimResult res = simulate_sampled(plant, ctrl, ref, s.sim, observe);
  EXPECT_EQ(res.status, SimStatus::ok);
  return range;
}

void expect_held_at_the_bound(const WeightRange& bounded, const WeightRange& free) {
  // The run is a test of the projection: without it, ŵ would go well past w̄…
  EXPECT_GT(free.max_abs, 2.0 * kBound);
  // …with it, ŵ reaches w̄, to the bit (the clamp), is held there a while, and never passes it.
  EXPECT_EQ(bounded.max_abs, kBound);
  EXPECT_GT(bounded.time_at_bound, 0.2);
  EXPECT_GT(bounded.samples, 100u);
}

TEST(WeightProjection, HoldsTheWeightInTheBoundWithRk4) {
  expect_held_at_the_bound(run_continuous(integrator_of<Rk4Integrator>(), kBound),
                           run_continuous(integrator_of<Rk4Integrator>(), std::numeric_limits<double>::infinity()));
}

TEST(WeightProjection, HoldsTheWeightInTheBoundWithEveryEmbeddedPair) {
  for (const Integrator integrator : {integrator_of<Dopri5Integrator>(), integrator_of<Bs3Integrator>(), integrator_of<Ros34pw2Integrator>()}) {
    SCOPED_TRACE(std::string(to_string(integrator)));
    expect_held_at_the_bound(run_continuous(integrator, kBound),
                             run_continuous(integrator, std::numeric_limits<double>::infinity()));
  }
}

TEST(WeightProjection, HoldsTheWeightInTheBoundInTheSampledLoop) {
  expect_held_at_the_bound(run_sampled(kBound), run_sampled(std::numeric_limits<double>::infinity()));
}

}  // namespace
}  // namespace ehs
