#include "ehs/core/analysis/metrics.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace ehs {
namespace {

constexpr double kPi = std::numbers::pi;

Metrics sine_metrics(std::size_t n) {
  // e(t) = 1e-3 sin t over one period [0, 2π], n intervals.
  MetricsAccumulator acc({{kPi / 2, kPi}, {0.0, kPi / 4}});
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = 2 * kPi * static_cast<double>(i) / static_cast<double>(n);
    acc.add(t, 1e-3 * std::sin(t), false);
  }
  return acc.result();
}

TEST(Metrics, SineByHand) {
  const Metrics m = sine_metrics(200000);
  // max |e| = 1e-3; RMS = 1e-3/√2; IAE = 1e-3·∫|sin| = 4e-3;
  // ITAE = 1e-3·∫₀^{2π} t|sin t| dt = 1e-3·(π + 3π) = 4π·1e-3
  //   (∫₀^π t sin t = π; ∫_π^{2π} −t sin t = [t cos t − sin t]_π^{2π} = 2π + π = 3π)
  EXPECT_NEAR(m.max_abs_error_m, 1e-3, 1e-12);
  EXPECT_NEAR(m.rms_error_m, 1e-3 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(m.iae_m_s, 4e-3, 1e-11);
  EXPECT_NEAR(m.itae_m_s2, 4 * kPi * 1e-3, 1e-10);
  EXPECT_NEAR(m.duration_s, 2 * kPi, 1e-12);
  EXPECT_EQ(m.saturation_time_fraction, 0.0);
  EXPECT_EQ(m.saturation_entries, 0u);
  // Window [π/2, π]: max = 1e-3 (at π/2), RMS² = (2/π)∫_{π/2}^{π} sin² = (2/π)(π/4) = 1/2
  ASSERT_EQ(m.windows.size(), 2u);
  EXPECT_NEAR(m.windows[0].max_abs_error_m, 1e-3, 1e-12);
  EXPECT_NEAR(m.windows[0].rms_error_m, 1e-3 / std::sqrt(2.0), 1e-9);
  // Window [0, π/4]: max = sin(π/4)·1e-3; RMS² = (4/π)(π/8 − 1/4) = 1/2 − 1/π
  EXPECT_NEAR(m.windows[1].max_abs_error_m, 1e-3 * std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(m.windows[1].rms_error_m, 1e-3 * std::sqrt(0.5 - 1 / kPi), 1e-9);
}

TEST(Metrics, TrapezoidConvergesAtSecondOrder) {
  const double e1 = std::abs(sine_metrics(100).itae_m_s2 - 4 * kPi * 1e-3);
  const double e2 = std::abs(sine_metrics(200).itae_m_s2 - 4 * kPi * 1e-3);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.1);
}

TEST(Metrics, SaturationTimeAndEntries) {
  // u outside its limits on [1, 2) and [3, 3.5) of [0, 4], sampled every 1e-3 s:
  // fraction = 1.5/4 = 0.375 (to one sample), entries = 2.
  MetricsAccumulator acc;
  for (int i = 0; i <= 4000; ++i) {
    const double t = 1e-3 * i;
    const bool sat = (t >= 1.0 && t < 2.0 - 1e-9) || (t >= 3.0 && t < 3.5 - 1e-9);
    acc.add(t, 0.0, sat);
  }
  const Metrics m = acc.result();
  EXPECT_NEAR(m.saturation_time_fraction, 0.375, 1e-3 / 4);
  EXPECT_EQ(m.saturation_entries, 2u);
}

TEST(Metrics, StartingSaturatedCountsAsAnEntry) {
  MetricsAccumulator acc;
  acc.add(0.0, 0.0, true);
  acc.add(1.0, 0.0, true);
  EXPECT_EQ(acc.result().saturation_entries, 1u);
  EXPECT_NEAR(acc.result().saturation_time_fraction, 1.0, 1e-15);
}

TEST(Metrics, EmptyIsZero) {
  const Metrics m = MetricsAccumulator({{0.0, 1.0}}).result();
  EXPECT_EQ(m.samples, 0u);
  EXPECT_EQ(m.max_abs_error_m, 0.0);
  EXPECT_EQ(m.windows[0].samples, 0u);
}

}  // namespace
}  // namespace ehs

namespace ehs {
namespace {

TEST(Metrics, ControlEnergyChatteringAndFinalCycleByHand) {
  // u = ±2 mm alternating at the output samples t = 0, 1, 2, 3 (all outputs), e = t mm.
  // ∫u² dt by the trapezoid: u² = 4e-6 throughout → 4e-6·3 = 1.2e-5 m²·s.
  // Δu = ∓4 mm three times: L2[Δu]/L2[u] = √(3·16e-6)/√(4·4e-6) = √3.
  // Final cycle [2, 3]: max |e| = 3 mm.
  MetricsAccumulator acc({}, TimeWindow{2.0, 3.0});
  for (int k = 0; k < 4; ++k) acc.add(k, 1e-3 * k, k % 2 == 0 ? 2e-3 : -2e-3, false, true);
  const Metrics m = acc.result();
  EXPECT_NEAR(m.control_energy_m2_s, 1.2e-5, 1e-20);
  EXPECT_NEAR(m.chattering_index, std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(m.final_cycle.max_abs_error_m, 3e-3, 1e-18);
  EXPECT_EQ(m.final_cycle.samples, 2u);
}

TEST(Metrics, ChatteringUsesOnlyOutputSamples) {
  // Steps between outputs do not count: u jumps at t = 0.5 (not an output) and is back at 1.
  MetricsAccumulator acc;
  acc.add(0.0, 0.0, 1e-3, false, true);
  acc.add(0.5, 0.0, -1e-3, false, false);
  acc.add(1.0, 0.0, 1e-3, false, true);
  EXPECT_EQ(acc.result().chattering_index, 0.0);
}

// The chattering index's anti-aliasing filter ω_a²/(s + ω_a)², ω_a = π/Δt (Δt = 1 ms here).
// u = U sin(ω₀ t) fed every `step` s, an output sample every 1 ms, over `periods` whole periods.
double sine_chattering(double step, double chatter_amplitude, double output_interval_s = 1e-3) {
  const double w0 = 2 * kPi * 2.0;  // 2 Hz
  MetricsAccumulator acc({}, {}, output_interval_s);
  const auto n = static_cast<long>(std::llround(4.0 / step));  // 8 periods
  const auto per_output = static_cast<long>(std::llround(1e-3 / step));
  for (long i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) * step;
    // An optional chatter of ± chatter_amplitude, switching every step (as a relay stepped by
    // an explicit integrator does), on top of the slow sine; it starts with the run (at t = 0
    // the spool is the sine's 0, where the filter starts at rest).
    const double chatter = i == 0 ? 0.0 : (i % 2 == 0 ? 1.0 : -1.0) * chatter_amplitude;
    acc.add(t, 0.0, 1e-3 * (std::sin(w0 * t) + chatter), false, i % per_output == 0);
  }
  return acc.result().chattering_index;
}

TEST(Metrics, ChatteringOfASlowSineIsItsSampledDerivative) {
  // Past the filter's transient (it starts at rest on u = 0 = the sine's start, and its gain
  // and lag cancel in the ratio), a sine sampled Δt apart has L2[Δū]/L2[ū] = 2 sin(ω₀Δt/2):
  // Δ of A sin(ω₀ t − φ) is 2A sin(ω₀Δt/2) cos(ω₀(t + Δt/2) − φ), and both mean squares are
  // taken over whole periods. 2 sin(2π·2·1e-3/2) = 0.0125660.
  const double want = 2 * std::sin(2 * kPi * 2.0 * 1e-3 / 2);
  EXPECT_NEAR(sine_chattering(1e-5, 0.0), want, 2e-5);
  // The same from steps 100 times longer: exact for u linear between steps, up to how well
  // a line through 1 ms steps follows the sine (a relative 1e-5 here).
  EXPECT_NEAR(sine_chattering(1e-3, 0.0), want, 2e-5);
}

TEST(Metrics, ChatteringFasterThanTheOutputGridIsFilteredNotAliased) {
  // A ±0.2 relay chatter at 50 kHz (switching every 1e-5 s step) on the sine: the output
  // samples land on one sign of it every time (1 ms is an even number of steps), so without
  // the filter it adds a constant the index cannot see, and a 1 ms grid of 101 steps would
  // land on alternating signs and see nothing else. Through ω_a = π/1e-3 it is attenuated
  // by (ω_a/ω_chatter)² ≈ (3.14e3/3.14e5)² = 1e-4: the index stays the sine's to 1 %.
  const double clean = sine_chattering(1e-5, 0.0);
  EXPECT_NEAR(sine_chattering(1e-5, 0.2), clean, 0.01 * clean);
  // Unfiltered (Δt = 0 turns the filter off) with an odd number of steps per output, the
  // chatter's sign alternates at the samples and dominates: Δu ≈ ±0.4 mm against u's 0.7 mm.
  MetricsAccumulator raw;
  for (int i = 0; i <= 4000; ++i) {
    const double t = 1e-3 * i;
    raw.add(t, 0.0, 1e-3 * (std::sin(2 * kPi * 2.0 * t) + (i % 2 == 0 ? 0.2 : -0.2)), false, true);
  }
  EXPECT_GT(raw.result().chattering_index, 0.5);
}

}  // namespace
}  // namespace ehs
