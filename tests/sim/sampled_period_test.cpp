// The sampled-data loop (closed_loop.hpp, simulate_sampled) advances the controller's states
// over the control period T_s, not over the plant's sub-step dt: between the updates at t_k and
// t_{k+1} = t_k + T_s the weight moves by explicit Euler,
//   ŵ_{k+1} = Proj(ŵ_k + T_s · dŵ/dt(x(t_k), y_d(t_k), ŵ_k)),
// with dŵ/dt the law's evaluate() (eq. 27). Checked here with T_s = 10 dt, where a loop that
// passed dt would move ŵ ten times too little, and on the whole run against the continuous
// loop, which the sampled one follows to O(T_s).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/sim/closed_loop.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs {
namespace {

Scenario sampled_paper_run(double duration_s, double ts) {
  Scenario s = paper_scenario(true);
  s.sim.duration_s = duration_s;
  s.windows.clear();
  s.sim.mode = SimMode::sampled;
  s.sim.sample_time_s = ts;
  return s;
}

struct Update {
  double t_s;
  State x;
  ReferenceSample ref;
  double w_hat;  // ŵ(t_k), the one this update used
};

TEST(SampledPeriod, EachUpdateAdvancesTheWeightByTheControlPeriod) {
  const Scenario s = sampled_paper_run(0.01, 1e-4);
  ASSERT_EQ(s.sim.substeps(), 10u);  // T_s = 10 dt
  const Actuator plant(s.plant, s.load);
  RobustNnBackstepping ctrl(s.config<RobustNnConfig>(), s.nominal());
  const Sinusoid ref(s.reference.params_of<Sinusoid>());
  std::vector<Update> updates;
  const std::size_t m = s.sim.substeps();
  auto observe = [&](const Sample& x) {
    if (x.step % m == 0) updates.push_back({x.t_s, x.x, x.ref, x.signals.w_hat});
  };
  ASSERT_EQ(simulate_sampled(plant, ctrl, ref, s.sim, observe).status, SimStatus::ok);
  ASSERT_EQ(updates.size(), 101u);  // t = 0, T_s, …, 0.01 s

  // The same law, evaluated by hand at each update's inputs.
  const RobustNnBackstepping law(s.config<RobustNnConfig>(), s.nominal());
  const double ts = s.sim.sample_time_s;
  double largest_step = 0.0;
  for (std::size_t k = 0; k + 1 < updates.size(); ++k) {
    const Update& u = updates[k];
    EXPECT_NEAR(u.t_s, static_cast<double>(k) * ts, 1e-15);
    RobustNnBackstepping::StateVector rate{};
    ControlSignals sig;
    law.evaluate(measure(u.x), u.ref, {u.w_hat}, rate, sig);
    const double want = law.project({u.w_hat + ts * rate[0]})[0];
    const double got = updates[k + 1].w_hat;
    EXPECT_NEAR(got, want, 1e-12 * std::max(1.0, std::abs(want))) << "update " << k << " at t = " << u.t_s;
    largest_step = std::max(largest_step, std::abs(want - u.w_hat));
  }
  // Not vacuous: the weight moves by far more than the tolerance (at t = 0, z = −2.9e5 Pa and
  // dŵ/dt = −28 /s, a step of −2.8e-3; over the 10 ms, to −7e-3).
  EXPECT_GT(largest_step, 1e-3);
  EXPECT_LT(updates.back().w_hat, -0.005);
}

// Over 1 s the weight of the sampled loop (T_s = 10 dt = 1e-4 s) follows the continuous
// loop's to 1 % of its excursion (to about −1.19; it stays near 0.1 %): the hold is first
// order in T_s. Advanced over dt instead, ŵ would lag by a factor near 10.
TEST(SampledPeriod, TheSampledWeightFollowsTheContinuousOne) {
  const Scenario s = sampled_paper_run(1.0, 1e-4);
  Scenario c = s;
  c.sim.mode = SimMode::continuous;
  const Actuator plant(s.plant, s.load);
  const Sinusoid ref(s.reference.params_of<Sinusoid>());
  // ŵ at every dt step of each loop: both report at n·dt.
  std::vector<double> w_sampled, w_continuous;
  RobustNnBackstepping sampled_ctrl(s.config<RobustNnConfig>(), s.nominal());
  const std::size_t m = s.sim.substeps();
  auto keep_sampled = [&](const Sample& x) {
    if (x.step % m == 0) w_sampled.push_back(x.signals.w_hat);
  };
  auto keep_continuous = [&](const Sample& x) {
    if (x.step % m == 0) w_continuous.push_back(x.signals.w_hat);
  };
  ASSERT_EQ(simulate_sampled(plant, sampled_ctrl, ref, s.sim, keep_sampled).status, SimStatus::ok);
  const RobustNnBackstepping continuous_ctrl(c.config<RobustNnConfig>(), c.nominal());
  ASSERT_EQ(simulate_continuous(plant, continuous_ctrl, ref, c.sim, keep_continuous).status, SimStatus::ok);
  ASSERT_EQ(w_sampled.size(), w_continuous.size());
  ASSERT_EQ(w_sampled.size(), 10001u);
  double gap = 0.0, excursion = 0.0;
  for (std::size_t k = 0; k < w_sampled.size(); ++k) {
    gap = std::max(gap, std::abs(w_sampled[k] - w_continuous[k]));
    excursion = std::max(excursion, std::abs(w_continuous[k]));
  }
  EXPECT_GT(excursion, 1.0);
  EXPECT_LT(gap, 0.01 * excursion) << "max |ŵ_sampled − ŵ_continuous| = " << gap << ", max |ŵ| = " << excursion;
  std::cout << "max |ŵ_sampled − ŵ_continuous| = " << gap << ", max |ŵ| = " << excursion << "\n";
}

}  // namespace
}  // namespace ehs
