// ehs::freq against independent computations: the poles and Bode of linear models whose
// answers are known in closed form; Welch's H1, coherence and densities on a discrete filter
// sampled exactly; and `frf`'s estimate of the paper's loop beside `linearize`'s model.
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/analysis/linearize.hpp"
#include "ehs/core/sim/operating_point.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/freq/frf.hpp"
#include "ehs/freq/report.hpp"
#include "ehs/freq/state_space.hpp"
#include "ehs/freq/welch.hpp"

namespace ehs::freq {
namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

// The companion form of (s + 2)(s + 300)(s² + 2ζω s + ω²), ζ = 0.1, ω = 50: known poles, and
// G(s) = 1/den(s) from its single input to x0.
LinearModel companion() {
  const double z = 0.1, w = 50.0;
  // den = (s² + 302 s + 600)(s² + 10 s + 2500) = s⁴ + a3 s³ + a2 s² + a1 s + a0
  const double a3 = 302.0 + 2.0 * z * w, a2 = 600.0 + 302.0 * 2.0 * z * w + w * w,
               a1 = 600.0 * 2.0 * z * w + 302.0 * w * w, a0 = 600.0 * w * w;
  LinearModel m;
  m.states = {{"x0", "-", 1.0}, {"x1", "-", 1.0}, {"x2", "-", 1.0}, {"x3", "-", 1.0}};
  m.inputs = {{"u", "-", 1.0}};
  m.input_derivative_order = {0};
  m.outputs = {{"y", "-", 1.0}};
  m.a = {0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, -a0, -a1, -a2, -a3};
  m.b = {0, 0, 0, 1};
  m.c = {1, 0, 0, 0};
  m.d = {0};
  return m;
}

TEST(StateSpace, PolesOfAKnownPolynomial) {
  const auto p = poles(companion());
  ASSERT_EQ(p.size(), 4u);
  EXPECT_NEAR(p[0].value.real(), -2.0, 1e-9);
  EXPECT_NEAR(p[1].value.real(), -5.0, 1e-9);  // −ζω
  EXPECT_NEAR(std::abs(p[1].value.imag()), 50.0 * std::sqrt(1.0 - 0.01), 1e-9);
  EXPECT_NEAR(p[1].damping_ratio, 0.1, 1e-12);
  EXPECT_NEAR(p[1].natural_frequency_rad_s, 50.0, 1e-9);
  EXPECT_NEAR(p[3].value.real(), -300.0, 1e-8);
  EXPECT_NEAR(p[3].damping_ratio, 1.0, 1e-12);
}

TEST(StateSpace, BodeOfAKnownPolynomial) {
  const LinearModel m = companion();
  const std::vector<double> f = log_grid(0.01, 1000.0, 10);
  const auto g = frequency_response(m, f);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const cd s(0.0, 2.0 * kPi * f[i]);
    const cd want = 1.0 / ((s + 2.0) * (s + 300.0) * (s * s + 10.0 * s + 2500.0));
    EXPECT_LT(std::abs(g[i] - want), 1e-9 * std::abs(want)) << f[i];
  }
}

// A closed-loop model's derivative inputs: x' = −x + u' , so G = s/(s + 1) from the signal.
TEST(StateSpace, DerivativeInputsEnterWithTheirPowerOfJw) {
  LinearModel m;
  m.states = {{"x", "-", 1.0}};
  m.inputs = {{"r", "-", 1.0}, {"r_dot", "-", 1.0}};
  m.input_derivative_order = {0, 1};
  m.outputs = {{"x", "-", 1.0}};
  m.a = {-1.0};
  m.b = {0.0, 1.0};
  m.c = {1.0};
  m.d = {0.0, 0.0};
  const auto g = frequency_response(m, {0.5});
  const cd s(0.0, kPi);
  EXPECT_LT(std::abs(g[0] - s / (s + 1.0)), 1e-14);
}

// The first-order lag y[n] = a y[n−1] + (1 − a) x[n] sampled exactly: H(e^{jωT}) =
// (1 − a)/(1 − a e^{−jωT}). Welch's H1 on white noise through it must match within
// 0.1 dB and 0.5° (the bias of Welch's segments cutting the lag's 20-sample memory, O(τ/L)),
// with coherence 1 (noise-free).
TEST(Welch, H1OfAnExactDiscreteFilter) {
  const double fs = 1000.0, a = 0.95;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  std::vector<double> x(40000), y(x.size());
  double prev = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = n01(rng);
    prev = a * prev + (1.0 - a) * x[i];
    y[i] = prev;
  }
  const Spectra s = welch(x, y, fs, 16);
  const auto e = h1_estimate(s);
  EXPECT_EQ(s.segments, 16u);
  EXPECT_EQ(s.segment_length, 2 * (x.size() / 17));
  EXPECT_NEAR(s.resolution_hz, fs / static_cast<double>(s.segment_length), 1e-12);
  for (std::size_t b = 1; b < e.f_hz.size() - 1; b += 7) {
    const double w = 2.0 * kPi * e.f_hz[b] / fs;
    const cd want = (1.0 - a) / (1.0 - a * std::exp(cd(0.0, -w)));
    EXPECT_NEAR(20.0 * std::log10(std::abs(e.h[b]) / std::abs(want)), 0.0, 0.1) << e.f_hz[b];
    EXPECT_NEAR(std::arg(e.h[b] / want) * 180.0 / kPi, 0.0, 0.5) << e.f_hz[b];
    EXPECT_GT(e.coherence[b], 0.999) << e.f_hz[b];
  }
}

// One-sided densities: white noise of variance σ² has P_xx = 2σ²/f_s, and Σ P_xx Δf = σ²
// (Parseval): what a wrong window normalisation (Σw² vs (Σw)², a factor 2) breaks.
TEST(Welch, DensitiesKeepParseval) {
  const double fs = 200.0, sigma = 0.3;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, sigma);
  std::vector<double> x(60000);
  for (auto& v : x) v = n(rng);
  for (const Window w : {Window::hann, Window::rectangular}) {
    const Spectra s = welch(x, x, fs, 30, w);
    double total = 0.0, mid = 0.0;
    std::size_t count = 0;
    for (std::size_t b = 0; b < s.pxx.size(); ++b) {
      total += s.pxx[b] * s.resolution_hz;
      if (b > 0 && b + 1 < s.pxx.size()) {
        mid += s.pxx[b];
        ++count;
      }
    }
    EXPECT_NEAR(total, sigma * sigma, 0.03 * sigma * sigma);
    EXPECT_NEAR(mid / static_cast<double>(count), 2.0 * sigma * sigma / fs, 0.03 * 2.0 * sigma * sigma / fs);
  }
}

// Independent noise added to the output lowers the coherence to S_lin/(S_lin + S_noise).
TEST(Welch, CoherenceFallsWithIndependentNoise) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  std::vector<double> x(50000), y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = n01(rng);
    y[i] = 2.0 * x[i] + 2.0 * n01(rng);  // S_lin = 4, S_noise = 4: γ² = 0.5
  }
  const auto e = h1_estimate(welch(x, y, 100.0, 40));
  double mean = 0.0;
  for (std::size_t b = 1; b + 1 < e.coherence.size(); ++b) mean += e.coherence[b];
  mean /= static_cast<double>(e.coherence.size() - 2);
  EXPECT_NEAR(mean, 0.5, 0.03);
  EXPECT_NEAR(std::abs(e.h[10]), 2.0, 0.3);
}

TEST(Welch, RefusesTooShortSegments) {
  EXPECT_THROW((void)welch(std::vector<double>(20), std::vector<double>(20), 1.0, 8), std::invalid_argument);
  EXPECT_THROW((void)welch(std::vector<double>(20), std::vector<double>(21), 1.0, 1), std::invalid_argument);
  EXPECT_THROW((void)parse_window("hamming"), std::invalid_argument);
}

// The agreement: `frf` on the small chirp (scenarios/small_chirp.toml, built here) against
// `linearize --at y=0.028,v=0`. Tolerance 1 dB and 5° on every bin with coherence > 0.99 in the
// sweep's band: the chirp's 10 µm keeps the valve's root within 0.6 % of √p_s (0.05 dB) and r
// inside eq. (18)'s layer; the rest is Welch's leakage on a swept input, a few tenths of a dB.
Scenario small_chirp() {
  Scenario s = paper_scenario(true);
  s.name = "small_chirp";
  s.reference.type = parse_reference_type("chirp");
  auto& c = s.reference.params_of<Chirp>();
  c.offset_m = 0.028;
  c.amplitude_m = 1e-5;
  c.start_frequency_hz = 0.5;
  c.end_frequency_hz = 40.0;
  c.sweep_duration_s = 8.0;
  c.phase_rad = 0.0;
  s.sim.initial_state.y_m = 0.028;
  s.sim.duration_s = 8.0;
  s.windows = {{7.0, 8.0}};
  return s;
}

TEST(Agreement, FrfOfTheSmallChirpMatchesTheLinearModel) {
  const Scenario s = small_chirp();
  const Linearization lin = linearize_scenario(s, LinearizeAt{LinearizeAt::Kind::position, 0.028});
  const FrfSignals sig = record_frf_signals(s, 0.0);
  ASSERT_EQ(sig.sim.status, SimStatus::ok);
  const FrfResult r = estimate_frf(sig, FrfOptions{});
  std::size_t compared_plant = 0, compared_cl = 0;
  double worst_db = 0.0, worst_deg = 0.0;
  for (const auto* est : {&r.plant, &r.closed_loop}) {
    const LinearModel& model = est == &r.plant ? lin.plant : lin.closed_loop;
    for (std::size_t b = 0; b < est->frf.f_hz.size(); ++b) {
      const double f = est->frf.f_hz[b];
      if (!est->valid[b] || f < 0.5 || f > 40.0) continue;
      const cd g = frequency_response(model, {f})[0];
      const cd h = est->frf.h[b];
      const double ddb = 20.0 * std::log10(std::abs(h) / std::abs(g));
      const double ddeg = std::arg(h / g) * 180.0 / kPi;
      worst_db = std::max(worst_db, std::abs(ddb));
      worst_deg = std::max(worst_deg, std::abs(ddeg));
      EXPECT_LT(std::abs(ddb), 1.0) << est->name << " at " << f << " Hz";
      EXPECT_LT(std::abs(ddeg), 5.0) << est->name << " at " << f << " Hz";
      (est == &r.plant ? compared_plant : compared_cl)++;
    }
  }
  EXPECT_GT(compared_plant, 40u);
  EXPECT_GT(compared_cl, 40u);
  std::printf("agreement: %zu plant bins, %zu closed-loop bins, worst %.3f dB, %.3f deg\n", compared_plant,
              compared_cl, worst_db, worst_deg);
}

}  // namespace
}  // namespace ehs::freq

namespace ehs::freq {
namespace {

// A request the library refuses names its argument in each front-end's spelling, with one
// problem text for both (ArgumentError).
TEST(Requests, ARefusedArgumentIsSpelledByEachFrontEnd) {
  const Scenario s = paper_scenario();
  try {
    (void)run_linearize(s, {"y=0.5", 0.01, 1e6, 20});
    FAIL() << "y = 0.5 m is past the 58 mm stroke";
  } catch (const ArgumentError& e) {
    EXPECT_EQ(e.shown(FrontEnd::command_line), "--at y=0.5: Y must be in [0, plant.stroke_m = 0.058] m");
    EXPECT_EQ(std::string(e.what()), "at=y=0.5: Y must be in [0, plant.stroke_m = 0.058] m");
  }
  try {
    (void)run_linearize(s, {"y=0.028,v=0", 10.0, 1.0, 20});
    FAIL() << "f_min above f_max";
  } catch (const ArgumentError& e) {
    EXPECT_EQ(e.shown(FrontEnd::command_line),
              "--f-min 10 Hz, --f-max 1 Hz: need 1e-09 Hz <= the lower < the upper <= 1e+15 Hz");
    EXPECT_EQ(std::string(e.what()), "f_min_hz=10 Hz, f_max_hz=1 Hz: need 1e-09 Hz <= the lower < the upper <= 1e+15 Hz");
  }
  EXPECT_THROW((void)run_linearize(s, {"x=3", 0.01, 1e6, 20}), ArgumentError);
  EXPECT_THROW((void)run_linearize(s, {"t=100", 0.01, 1e6, 20}), ArgumentError);
  // A valid request is the linearisation itself: the paper's plant at rest has the three poles
  // of eqs. (1)-(2), whatever the front-end.
  const LinearizationReport r = run_linearize(s, {"y=0.028,v=0", 0.1, 10.0, 5});
  EXPECT_EQ(r.plant_poles.size(), 3U);
  EXPECT_EQ(r.f_hz.size(), 11U);  // two decades at 5 a decade, both ends included
}

}  // namespace
}  // namespace ehs::freq
