// What every run must satisfy (ehs/core/sim/run.hpp), and the inputs that once broke it:
// adaptive loops that stopped at t = 0 when the horizon was not a multiple of the output
// interval, and non-finite references or controller outputs taken for a valid run.
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/integrator_registry.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs {
namespace {

struct Rows {
  std::vector<double> t;
  void operator()(const Sample& s) { t.push_back(s.t_s); }
};

Scenario short_paper(double duration_s, Integrator integ, SimMode mode = SimMode::continuous) {
  Scenario s = paper_scenario(true);
  s.sim.duration_s = duration_s;
  s.sim.integrator = integ;
  s.sim.mode = mode;
  s.windows.clear();
  return s;
}

TEST(OutputTimes, EveryMultipleOfTheIntervalThenTheHorizon) {
  SimConfig c;
  c.duration_s = 40.0;
  c.output_interval_s = 0.003;
  // ⌊40/0.003⌋ = 13333 whole intervals (39.999 s), then 40 s itself: 13334 times after 0.
  EXPECT_EQ(c.output_count(), 13334u);
  EXPECT_DOUBLE_EQ(c.output_time(13333), 13333 * 0.003);
  EXPECT_EQ(c.output_time(13334), 40.0);
  c.output_interval_s = 1e-3;  // 40 000 intervals exactly: no extra time
  EXPECT_EQ(c.output_count(), 40000u);
  c.duration_s = 1.0005;  // 1000 whole intervals, then 1.0005
  EXPECT_EQ(c.output_count(), 1001u);
  EXPECT_EQ(c.output_time(1001), 1.0005);
  c.duration_s = 0.0005;  // shorter than one interval: t = 0 and the horizon
  EXPECT_EQ(c.output_count(), 1u);
  EXPECT_EQ(floor_ratio(40.0, 0.003), 13333u);
  EXPECT_EQ(floor_ratio(0.3, 0.1), 3u);  // 0.3/0.1 = 2.9999999999999996 is taken as 3
}

// The loops' copy (ratios taken once) gives SimConfig's times, bit for bit, on the cases above
// and on the 0.3 s / 0.1 s one whose ratio is 2.9999999999999996.
TEST(OutputTimes, TheLoopsCopyGivesTheConfigsTimes) {
  for (const auto& [duration, interval] : {std::pair{40.0, 0.003}, std::pair{40.0, 1e-3}, std::pair{1.0005, 1e-3},
                                          std::pair{0.0005, 1e-3}, std::pair{0.3, 0.1}}) {
    SimConfig c;
    c.duration_s = duration;
    c.output_interval_s = interval;
    const OutputTimes times(c);
    ASSERT_EQ(times.count(), c.output_count()) << duration << " / " << interval;
    for (std::size_t k = 0; k <= c.output_count(); ++k) {
      ASSERT_EQ(times.time(k), c.output_time(k)) << "k = " << k << ", " << duration << " / " << interval;
    }
  }
  SimConfig c;
  c.duration_s = 1.0005;
  EXPECT_EQ(OutputTimes(c).time(1000), 1000 * 1e-3);
  EXPECT_EQ(OutputTimes(c).time(1001), 1.0005);
}

// Every integrator and both modes run the whole horizon and record one row per output time,
// whatever the interval; before the fix dopri5, bs3 and ros34pw2 stopped at t = 0.
TEST(RunInvariants, EveryLoopReachesAHorizonThatIsNotAMultipleOfTheOutputInterval) {
  for (const auto integ : {integrator_of<Rk4Integrator>(), integrator_of<Dopri5Integrator>(), integrator_of<Bs3Integrator>(), integrator_of<Ros34pw2Integrator>()}) {
    for (const auto& [duration, interval] : std::vector<std::pair<double, double>>{{0.2, 0.003}, {0.1005, 1e-3}}) {
      Scenario s = short_paper(duration, integ);
      s.sim.output_interval_s = interval;
      Rows rows;
      const auto out = run_scenario(s, rows);
      SCOPED_TRACE(std::string(to_string(integ)) + " T = " + std::to_string(duration));
      ASSERT_EQ(out.sim.status, SimStatus::ok);
      EXPECT_NEAR(out.sim.t_end_s, duration, 1e-12);
      ASSERT_EQ(rows.t.size(), s.sim.output_count() + 1);
      EXPECT_EQ(rows.t.back(), duration);
      for (std::size_t k = 0; k + 1 < rows.t.size(); ++k) EXPECT_NEAR(rows.t[k], static_cast<double>(k) * interval, 1e-12);
    }
  }
  Scenario s = short_paper(0.1005, integrator_of<Rk4Integrator>(), SimMode::sampled);
  Rows rows;
  const auto out = run_scenario(s, rows);
  ASSERT_EQ(out.sim.status, SimStatus::ok);
  EXPECT_EQ(rows.t.size(), 102u);  // 0, 1 ms … 100 ms, then 100.5 ms
  EXPECT_NEAR(rows.t.back(), 0.1005, 1e-15);
}

// A reference whose derivatives overflow (ω³ = (2π·1e103)³ = inf) is a fault at t = 0 that
// names the signal, in every loop; it used to give e = u = 0 and "ok".
TEST(RunInvariants, ANonFiniteReferenceIsAFaultNamingTheSignal) {
  for (const auto integ : {integrator_of<Rk4Integrator>(), integrator_of<Dopri5Integrator>(), integrator_of<Bs3Integrator>(), integrator_of<Ros34pw2Integrator>()}) {
    for (const auto mode : {SimMode::continuous, SimMode::sampled}) {
      Scenario s = short_paper(0.05, integ, mode);
      s.reference.params_of<Sinusoid>().frequency_hz = 1e103;
      Rows rows;
      const auto out = run_scenario(s, rows);
      EXPECT_EQ(out.sim.status, SimStatus::fault);
      ASSERT_NE(out.sim.fault_signal, nullptr);
      EXPECT_EQ(std::string(out.sim.fault_signal), "d3y_d/dt3");
      EXPECT_EQ(out.sim.t_end_s, 0.0);
      EXPECT_TRUE(rows.t.empty());  // nothing non-finite is recorded
    }
  }
}

// k_r = 1e300 makes the virtual control overflow: a fault, not a saturated "ok" run.
TEST(RunInvariants, AnOverflowingControllerIsAFault) {
  for (const auto mode : {SimMode::continuous, SimMode::sampled}) {
    Scenario s = short_paper(0.05, integrator_of<Rk4Integrator>(), mode);
    s.config<RobustNnConfig>().k_r = 1e300;
    Rows rows;
    const auto out = run_scenario(s, rows);
    EXPECT_EQ(out.sim.status, SimStatus::fault) << to_string(mode);
    ASSERT_NE(out.sim.fault_signal, nullptr);
  }
}

TEST(RunInvariants, TheCheckRefusesWhatNoRunMayReport) {
  SimConfig c;
  c.duration_s = 1.0;
  SimResult r;
  r.status = SimStatus::ok;
  r.t_end_s = 1.0;
  EXPECT_NO_THROW(check_run_invariants(c, r, 1001, 0));
  EXPECT_THROW(check_run_invariants(c, r, 1000, 0), InvariantError);  // a row missing
  EXPECT_THROW(check_run_invariants(c, r, 1001, 1), InvariantError);  // a non-finite row
  r.t_end_s = 0.0;  // "ok" at t = 0: the bug of the adaptive loops
  EXPECT_THROW(check_run_invariants(c, r, 1, 0), InvariantError);
  r.status = SimStatus::fault;  // a fault must name its signal
  EXPECT_THROW(check_run_invariants(c, r, 1, 0), InvariantError);
  r.fault_signal = "u";
  EXPECT_NO_THROW(check_run_invariants(c, r, 1, 0));
  r.status = SimStatus::diverged;
  r.t_end_s = 2.0;  // beyond the horizon
  EXPECT_THROW(check_run_invariants(c, r, 1, 0), InvariantError);
}

}  // namespace
}  // namespace ehs
