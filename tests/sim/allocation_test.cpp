// Counts heap allocations across whole closed-loop runs (after set-up), in the manner of
// Drake's allocation-counting test around Simulator::AdvanceTo(). This executable replaces the
// global operator new, so it is built alone.
#include <atomic>
#include <cmath>
#include <string>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "ehs/core/reference/sinusoid.hpp"
#include "ehs/core/sim/integrator_registry.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

// GCC pairs the inlined malloc in operator new with free in operator delete and warns of a
// mismatch; the pairing is correct, since both replacements are ours.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace ehs {
namespace {

struct CountingScope {
  CountingScope() { g_allocations = 0; g_counting = true; }
  ~CountingScope() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

/// Counts the samples it is given, allocating nothing.
struct CountingSink {
  long n = 0;
  void operator()(const Sample&) noexcept { ++n; }
};

TEST(Allocations, CounterWorks) {
  // The counter must see an allocation, or the tests below prove nothing.
  CountingScope scope;
  // A direct call, since a new-expression paired with delete may be elided (C++14).
  void* p = ::operator new(sizeof(double));
  ::operator delete(p);
  EXPECT_EQ(scope.count(), 1);
}

// The program's own path (ScenarioRunner: recorder + metrics), over the paper's whole 40 s.
void expect_no_allocations(const Scenario& s) {
  ScenarioRunner runner(s);
  CountingSink sink;
  SimResult r;
  {
    CountingScope scope;
    r = runner.run(sink);
    EXPECT_EQ(scope.count(), 0) << "heap allocations during the " << to_string(s.sim.mode) << " run";
  }
  EXPECT_EQ(r.status, SimStatus::ok);
  EXPECT_EQ(sink.n, static_cast<int>(std::lround(s.sim.duration_s / s.sim.output_interval_s)) + 1);  // every 1 ms
}

TEST(Allocations, NoneDuringTheContinuousPaperRun) { expect_no_allocations(paper_scenario(true)); }

TEST(Allocations, NoneDuringTheDopri5PaperRun) {
  Scenario s = paper_scenario(true);
  s.sim.integrator = integrator_of<Dopri5Integrator>();
  expect_no_allocations(s);
}

TEST(Allocations, NoneDuringTheBs3PaperRun) {
  Scenario s = paper_scenario(true);
  s.sim.integrator = integrator_of<Bs3Integrator>();
  expect_no_allocations(s);
}

TEST(Allocations, NoneDuringTheRos34pw2PaperRun) {
  Scenario s = paper_scenario(true);
  s.sim.integrator = integrator_of<Ros34pw2Integrator>();
  expect_no_allocations(s);
}

TEST(Allocations, NoneDuringTheSampledPaperRun) {
  Scenario s = paper_scenario(true);
  s.sim.mode = SimMode::sampled;
  s.sim.sample_time_s = 1e-4;
  expect_no_allocations(s);
}

// Every other controller, with a harder reference, a load step and (sampled) a noisy,
// quantised, delayed sensor: dopri5 and ros34pw2 continuous, and sampled.
TEST(Allocations, NoneForEveryControllerReferenceAndSensor) {
  for (const auto type : kAllControllers) {
    for (const auto ref : {ReferenceType::of<MultiSine>(), ReferenceType::of<SCurve>(), ReferenceType::of<Chirp>()}) {
      Scenario s = paper_scenario(true);
      s.controller_type = type;
      s.reference.type = ref;
      s.reference.params_of<Chirp>().amplitude_m = 0.01;
      s.load.type = LoadType::step;
      s.load.step_n = 100.0;
      s.load.step_time_s = 2.0;
      s.sim.duration_s = 5.0;  // long enough for moves, the load step and saturation
      s.windows = {{1.0, 2.0}};
      s.sim.integrator = integrator_of<Dopri5Integrator>();
      SCOPED_TRACE(std::string(to_string(type)) + ", " + std::string(to_string(ref)));
      expect_no_allocations(s);
      s.sim.integrator = integrator_of<Ros34pw2Integrator>();
      expect_no_allocations(s);
      s.sim.mode = SimMode::sampled;
      s.sensor.noise_y_m = 1e-6;
      s.sensor.quantum_p_L_pa = 100.0;
      s.sensor.delay_samples = 1;
      expect_no_allocations(s);
    }
  }
}

TEST(Allocations, NoneInEveryUpdate) {
  const Scenario s = paper_scenario(true);
  Pid pid(s.config<PidConfig>(), s.plant.spool);
  Backstepping bs(s.config<BacksteppingConfig>(), s.plant);
  AuxBackstepping aux(s.config<BacksteppingConfig>(), s.config<AuxBacksteppingConfig>(), s.plant);
  const Sinusoid ref(SinusoidParams{});
  CountingScope scope;
  for (int i = 0; i < 10000; ++i) {
    const auto r = ref.sample(1e-4 * i);
    (void)pid.update({0.01, 0.0, 1e5}, r, 1e-4);
    (void)bs.update({0.01, 0.0, 1e5}, r, 1e-4);
    (void)aux.update({0.01, 0.0, 1e5}, r, 1e-4);
  }
  EXPECT_EQ(scope.count(), 0);
}

TEST(Allocations, NoneInUpdate) {
  RobustNnBackstepping ctrl(paper_scenario(true).config<RobustNnConfig>(), paper_scenario(true).nominal());
  const Sinusoid ref(SinusoidParams{});
  CountingScope scope;
  for (int i = 0; i < 100000; ++i) (void)ctrl.update({0.01, 0.0, 1e5}, ref.sample(1e-4 * i), 1e-4);
  EXPECT_EQ(scope.count(), 0);
}

}  // namespace
}  // namespace ehs
