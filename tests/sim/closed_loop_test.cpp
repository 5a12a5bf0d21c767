#include "ehs/core/sim/closed_loop.hpp"
#include "ehs/core/sim/integrator_registry.hpp"

#include <algorithm>
#include <iostream>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/sim/run.hpp"

namespace ehs {
namespace {

/// Keeps what the tests compare.
struct Trace {
  std::vector<double> t, y, e, w_hat, delta_hat, u;
  void operator()(const Sample& s) {
    t.push_back(s.t_s);
    y.push_back(s.x.y_m);
    e.push_back(s.signals.e_m);
    w_hat.push_back(s.signals.w_hat);
    delta_hat.push_back(s.signals.delta_hat);
    u.push_back(s.signals.u_m);
  }
};

/// The paper scenario cut to `duration_s`, without the [22, 23] s window, on the reference
/// integrator (rk4 at its dt); a test of a fast path names it.
Scenario paper_for(double duration_s, bool nn = true) {
  Scenario s = paper_scenario(nn);
  s.sim.integrator = integrator_of<Rk4Integrator>();
  s.sim.duration_s = duration_s;
  s.windows.clear();
  return s;
}

Trace run(Scenario s) {
  Trace tr;
  const auto out = run_scenario(s, tr);
  EXPECT_EQ(out.sim.status, SimStatus::ok);
  return tr;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

TEST(ClosedLoop, RecorderDecimatesToTheOutputInterval) {
  const Scenario s = paper_for(1.0);
  const Trace tr = run(s);
  ASSERT_EQ(tr.t.size(), 1001u);  // t = 0, 1 ms, …, 1 s
  for (std::size_t k = 0; k < tr.t.size(); ++k) EXPECT_NEAR(tr.t[k], 1e-3 * static_cast<double>(k), 1e-12);
  EXPECT_EQ(tr.t.front(), 0.0);
  // e(0) = y_d(0) − y(0) = 3.5 mm − 0
  EXPECT_NEAR(tr.e.front(), 3.5e-3, 1e-15);
}

TEST(ClosedLoop, StepRefinementChangesYByLessThanOneMicrometre) {
  // docs/design.md §6: halving dt changes y(t) by well under 1 µm over the 40 s.
  Scenario coarse = paper_scenario(true);
  coarse.sim.integrator = integrator_of<Rk4Integrator>();
  Scenario fine = coarse;
  fine.sim.dt_s = 5e-6;
  const Trace a = run(coarse), b = run(fine);
  ASSERT_EQ(a.y.size(), 40001u);
  const double d = max_abs_diff(a.y, b.y);
  EXPECT_LT(d, 1e-6) << "max |y(dt=1e-5) − y(dt=5e-6)| = " << d << " m";
  RecordProperty("max_dy_m", std::to_string(d));
}

// The embedded pairs with error control: the fast paths.
constexpr Integrator kEmbeddedPairs[] = {integrator_of<Dopri5Integrator>(), integrator_of<Bs3Integrator>(), integrator_of<Ros34pw2Integrator>()};

// A fast path lands exactly on every output time, whatever its steps, so its CSV rows are at
// the same times as the fixed-step path's.
TEST(ClosedLoop, EmbeddedPairsReportExactlyTheOutputTimes) {
  for (const Integrator integrator : kEmbeddedPairs) {
    SCOPED_TRACE(std::string(to_string(integrator)));
    Scenario s = paper_for(1.0);
    s.sim.integrator = integrator;
    const Trace tr = run(s);
    ASSERT_EQ(tr.t.size(), 1001u);
    for (std::size_t k = 0; k < tr.t.size(); ++k) EXPECT_EQ(tr.t[k], 1e-3 * static_cast<double>(k)) << k;
  }
}

// A sink that throws (the CSV writer refusing a value or failing to write, Ctrl-C in Python)
// stops the run with its exception, on every path, the dense output's interpolated samples
// included. Before: those came from a noexcept function, and the exception was std::terminate.
TEST(ClosedLoop, ASinkThatThrowsStopsTheRunWithItsException) {
  struct Stop {};
  struct ThrowingSink {
    std::size_t left;
    void operator()(const Sample&) {
      if (left-- == 0) throw Stop{};
    }
  };
  for (const Integrator integrator : {integrator_of<Ros34pw2Integrator>(), integrator_of<Dopri5Integrator>(), integrator_of<Bs3Integrator>(), integrator_of<Rk4Integrator>()}) {
    SCOPED_TRACE(std::string(to_string(integrator)));
    Scenario s = paper_for(1.0);
    s.sim.integrator = integrator;
    for (const std::size_t at : {std::size_t{0}, std::size_t{1}, std::size_t{517}}) {
      ThrowingSink sink{at};
      EXPECT_THROW((void)run_scenario(s, sink), Stop) << at;
    }
  }
}

// Accuracy of the fast paths against a fine fixed-step solution, over the first 6 s: the
// transient, the first saturation (2-3 s) and the first velocity reversal (4.8-5.2 s, where
// the robust terms slide and the steps fall to their floor dt). Target of issue #5: 2 µm.
TEST(ClosedLoop, EmbeddedPairsMatchFineRk4WithinTwoMicrometres) {
  Scenario fine = paper_for(6.0);
  fine.sim.dt_s = 2e-6;
  const Trace a = run(fine);
  ASSERT_EQ(a.y.size(), 6001u);
  // …and the bound is not vacuous: a coarse fixed step misses by far more.
  Scenario coarse = paper_for(6.0);
  coarse.sim.dt_s = 5e-5;
  const double d_coarse = max_abs_diff(a.y, run(coarse).y);
  for (const Integrator integrator : kEmbeddedPairs) {
    Scenario fast = paper_for(6.0);
    fast.sim.integrator = integrator;
    const double d = max_abs_diff(a.y, run(fast).y);
    EXPECT_LT(d, 2e-6) << "max |y_" << to_string(integrator) << " − y_rk4(dt = 2e-6)| = " << d << " m";
    EXPECT_GT(d_coarse, 10.0 * d) << to_string(integrator);
  }
}

// Every controller, with a load step at 1 s, on every fast path, against rk4 at dt = 2e-6 over
// 3 s (the transient, the load step and, for the paper's law, the first saturation). The
// Rosenbrock step differences the Jacobian of whatever law it runs. The largest difference is
// a few tenths of the 0.5 µm bound (docs/performance.md), which is inside the 2 µm budget.
TEST(ClosedLoop, EveryControllerOnEveryFastPathMatchesFineRk4) {
  for (const auto type : kAllControllers) {
    Scenario s = paper_for(3.0);
    s.controller_type = type;
    s.load.type = LoadType::step;
    s.load.step_n = 100.0;
    s.load.step_time_s = 1.0;
    Scenario fine = s;
    fine.sim.dt_s = 2e-6;
    const Trace ref = run(fine);
    for (const Integrator integrator : kEmbeddedPairs) {
      SCOPED_TRACE(std::string(to_string(type)) + ", " + std::string(to_string(integrator)));
      Scenario fast = s;
      fast.sim.integrator = integrator;
      const double d = max_abs_diff(ref.y, run(fast).y);
      EXPECT_LT(d, 0.5e-6) << "max |Δy| = " << d << " m";
      std::cout << to_string(type) << ", " << to_string(integrator) << ": max |Δy| = " << d << " m\n";
    }
  }
}

// The fast paths take far fewer steps than the fixed one where the loop is smooth: over the
// saturated stretch [2, 3] s, fewer than 2000 (dopri5) or 4000 (bs3, a lower order) steps
// where rk4 takes 1e5. dopri5 and bs3 land on every output time, so take at least one step
// per output; ros34pw2, not held to the fast poles, steps across them (dense output) and
// takes fewer than 300 (144 when measured). Every path reports the 1000 output times.
TEST(ClosedLoop, EmbeddedPairsStepsAdaptToTheSolution) {
  for (const auto& [integrator, fewest, most] :
       {std::tuple{integrator_of<Dopri5Integrator>(), 1000u, 2000u}, std::tuple{integrator_of<Bs3Integrator>(), 1000u, 4000u},
        std::tuple{integrator_of<Ros34pw2Integrator>(), 1u, 300u}}) {
    SCOPED_TRACE(std::string(to_string(integrator)));
    Scenario s = paper_for(3.0);
    s.sim.integrator = integrator;
    std::size_t steps = 0, outputs = 0, last_step = 0;
    auto count = [&](const Sample& x) {
      if (x.t_s <= 2.0 || x.t_s > 3.0) return;
      outputs += x.at_output ? 1u : 0u;
      // an interpolated output carries the index of the step it lies in: count each step once
      if (x.step != last_step) ++steps;
      last_step = x.step;
    };
    const Actuator plant(s.plant);
    const RobustNnBackstepping ctrl(s.config<RobustNnConfig>(), s.nominal());
    const Sinusoid ref(s.reference.params_of<Sinusoid>());
    const auto res = integrator == integrator_of<Dopri5Integrator>() ? simulate_continuous_dopri5(plant, ctrl, ref, s.sim, count)
                     : integrator == integrator_of<Bs3Integrator>()  ? simulate_continuous_bs3(plant, ctrl, ref, s.sim, count)
                                                      : simulate_continuous_ros34pw2(plant, ctrl, ref, s.sim, count);
    EXPECT_EQ(res.status, SimStatus::ok);
    EXPECT_EQ(outputs, 1000u);
    EXPECT_GE(steps, fewest);
    EXPECT_LT(steps, most);
    RecordProperty(std::string(to_string(integrator)) + "_steps_in_2_3_s", std::to_string(steps));
    std::cout << to_string(integrator) << ": " << steps << " steps in (2, 3] s\n";
  }
}

// Over the first 6 s of the paper run (the transient, a saturation and a velocity reversal),
// bs3's steps are held to a few 1e-5 s by the loop's fast poles (docs/performance.md), while
// the L-stable ros34pw2 takes about the output interval outside the reversal, with about a
// quarter of bs3's steps. Without its ∂f/∂t terms, which carry the stiff coupling of ẏ_d(t)
// through ∂p_Ld/∂r = 1.6e10 Pa·s/m, it would take more steps than bs3.
TEST(ClosedLoop, Ros34pw2IsNotHeldToTheFastPoles) {
  Scenario s = paper_for(6.0);
  const Actuator plant(s.plant);
  const RobustNnBackstepping ctrl(s.config<RobustNnConfig>(), s.nominal());
  const Sinusoid ref(s.reference.params_of<Sinusoid>());
  const auto none = [](const Sample&) {};
  const SimResult ros = simulate_continuous_ros34pw2(plant, ctrl, ref, s.sim, none);
  const SimResult bs3 = simulate_continuous_bs3(plant, ctrl, ref, s.sim, none);
  ASSERT_EQ(ros.status, SimStatus::ok);
  EXPECT_LT(ros.steps, 40000u);
  EXPECT_GT(bs3.steps, 3 * ros.steps);
  std::cout << "first 6 s: ros34pw2 " << ros.steps << " steps, bs3 " << bs3.steps << "\n";
}

TEST(ClosedLoop, WithoutNnTheWeightStaysZero) {
  const Scenario s = paper_for(5.0, false);  // includes the first saturation near t = 2.5 s
  const Trace tr = run(s);
  EXPECT_TRUE(std::all_of(tr.w_hat.begin(), tr.w_hat.end(), [](double w) { return w == 0.0; }));
  EXPECT_TRUE(std::all_of(tr.delta_hat.begin(), tr.delta_hat.end(), [](double d) { return d == 0.0; }));
  // …and the case is not vacuous: the spool did saturate.
  EXPECT_GT(*std::max_element(tr.u.begin(), tr.u.end()), 7.9e-3);
}

TEST(ClosedLoop, WithNnTheWeightAdapts) {
  const Trace tr = run(paper_for(5.0));
  // z < 0 while the valve cannot deliver enough flow → σz > 0 → ŵ decreases (eq. 27).
  EXPECT_LT(*std::min_element(tr.w_hat.begin(), tr.w_hat.end()), -1.0);
}

TEST(ClosedLoop, SampledDataConvergesToContinuous) {
  const Scenario c = paper_for(5.0);
  const Trace ref = run(c);
  std::vector<double> err;
  for (double ts : {1e-3, 1e-4, 1e-5}) {
    Scenario s = c;
    s.sim.mode = SimMode::sampled;
    s.sim.sample_time_s = ts;
    err.push_back(max_abs_diff(run(s).y, ref.y));
  }
  // A zero-order hold is first order in T_s: each tenfold cut in T_s shrinks the gap.
  EXPECT_LT(err[1], err[0] / 3.0) << err[0] << " " << err[1];
  EXPECT_LT(err[2], err[1] / 3.0) << err[1] << " " << err[2];
  std::cout << "max |y_sampled − y_continuous|: " << err[0] << " " << err[1] << " " << err[2] << "\n";
  // Measured: 4.8 mm, 27 µm, 3.9 µm. At T_s = 1 ms the hold is slower than the loop itself
  // (the r-loop pole is near A_p k_r/m ≈ 5400 /s), hence the jump between the first two.
  EXPECT_LT(err[2], 1e-5) << "T_s = dt should agree with the continuous loop to < 10 µm";
}

TEST(ClosedLoop, DivergenceStopsTheRun) {
  Scenario s = paper_for(5.0);
  s.sim.divergence_position_m = 5e-3;  // the reference reaches 5 mm near t = 0.9 s
  Trace tr;
  const auto out = run_scenario(s, tr);
  EXPECT_EQ(out.sim.status, SimStatus::diverged);
  EXPECT_GT(out.sim.t_end_s, 0.5);
  EXPECT_LT(out.sim.t_end_s, 5.0);
  EXPECT_GT(std::abs(out.sim.final_state.y_m), 5e-3);
}

}  // namespace
}  // namespace ehs
