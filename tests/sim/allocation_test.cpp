// Counts heap allocations across whole closed-loop runs (after set-up), in the manner of
// Drake's allocation-counting test around Simulator::AdvanceTo(). This executable replaces the
// global operator new, so it is built alone.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "ehs/core/analysis/metrics.hpp"
#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/reference/sinusoid.hpp"
#include "ehs/core/sim/closed_loop.hpp"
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

TEST(Allocations, CounterWorks) {
  // The counter must see an allocation, or the tests below prove nothing.
  CountingScope scope;
  // A direct call, since a new-expression paired with delete may be elided (C++14).
  void* p = ::operator new(sizeof(double));
  ::operator delete(p);
  EXPECT_EQ(scope.count(), 1);
}

TEST(Allocations, NoneDuringContinuousRun) {
  Scenario s = paper_scenario(true);
  s.sim.duration_s = 4.0;  // covers a saturation episode near t = 2.5 s
  s.windows = {{2.0, 3.0}};
  const Actuator plant(s.plant);
  const RobustNnBackstepping ctrl(s.controller);
  const Sinusoid ref(s.reference);
  MetricsAccumulator metrics(s.windows);
  NullSink sink;
  Recorder<NullSink> rec(s.sim.output_stride(), sink);
  long samples = 0;
  SimResult r;
  {
    CountingScope scope;
    r = simulate_continuous(plant, ctrl, ref, s.sim, [&](const Sample& x) {
      metrics.add(x.t_s, x.signals.e_m, x.saturated);
      rec(x);
      ++samples;
    });
    EXPECT_EQ(scope.count(), 0) << "heap allocations in the continuous loop";
  }
  EXPECT_EQ(r.status, SimStatus::ok);
  EXPECT_EQ(samples, 400001);
}

TEST(Allocations, NoneDuringSampledRunOrUpdate) {
  Scenario s = paper_scenario(true);
  s.sim.duration_s = 4.0;
  s.windows = {{2.0, 3.0}};
  s.sim.mode = SimMode::sampled;
  const Actuator plant(s.plant);
  RobustNnBackstepping ctrl(s.controller);
  const Sinusoid ref(s.reference);
  {
    CountingScope scope;
    const auto r = simulate_sampled(plant, ctrl, ref, s.sim, NullSink{});
    EXPECT_EQ(r.status, SimStatus::ok);
    for (int i = 0; i < 1000; ++i) (void)ctrl.update({0.01, 0.0, 1e5}, ref.sample(0.001 * i), 1e-3);
    EXPECT_EQ(scope.count(), 0) << "heap allocations in the sampled loop or update()";
  }
}

}  // namespace
}  // namespace ehs
