// Held-out validation: the score is MATLAB compare's NRMSE fit, checked by hand; the plant that
// made a log (simulated by the closed loop's own integrator, not by the fit's RK4) predicts it
// to 100 % from an estimated initial state, in motion or at rest, a plant 20-40 % off it does
// not; sensor noise costs the fit what its share of the signal is.
#include "ehs/fit/validation.hpp"
#include "ehs/fit/identify_report.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <limits>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "synthetic_log.hpp"

namespace ehs::fit {
namespace {

using testing::closed_loop_log;
using testing::perturbed_plant;

// identify's residual spectrum (identify_report.hpp): a sinusoid of amplitude a on a bin
// (k fs/L, here L = 1024 at 1 kHz) reads a; halfway between two bins, no less than the Hann
// window's scalloping allows (−1.42 dB: 0.849 a); white noise of σ reads flat at
// 2σ √(Σw²)/Σw = 2σ √(3/(2L)) (Σw = L/2, Σw² = 3L/8), far below the sinusoid.
TEST(ResidualSpectrum, ReadsASinusoidsAmplitudeAndNoiseFlat) {
  const std::size_t n = 8001;
  const double fs = 1000.0;
  std::vector<double> t(n), x(n), noise(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) / fs;
  const double bin = fs / 1024.0;
  for (std::size_t i = 0; i < n; ++i) x[i] = 3e-6 * std::sin(2.0 * std::numbers::pi * 60.0 * bin * t[i] + 0.3);
  const ehs::fit::AmplitudeSpectrum on = ehs::fit::amplitude_spectrum(t, x);
  ASSERT_EQ(on.f_hz.size(), 512u);
  EXPECT_NEAR(on.f_hz[59], 60.0 * bin, 1e-9);
  EXPECT_NEAR(on.amplitude[59], 3e-6, 3e-6 * 1e-9);
  // Halfway between bins 60 and 61: the two nearest read within the scalloping.
  for (std::size_t i = 0; i < n; ++i) x[i] = 3e-6 * std::sin(2.0 * std::numbers::pi * 60.5 * bin * t[i]);
  const auto off = ehs::fit::amplitude_spectrum(t, x);
  EXPECT_NEAR(off.amplitude[59], 0.8488 * 3e-6, 0.01 * 3e-6);
  EXPECT_NEAR(off.amplitude[60], 0.8488 * 3e-6, 0.01 * 3e-6);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1e-6);
  for (double& v : noise) v = g(rng);
  const auto flat = ehs::fit::amplitude_spectrum(t, noise);
  double mean_power = 0.0;
  for (std::size_t k = 10; k < 500; ++k) mean_power += flat.amplitude[k] * flat.amplitude[k] / 490.0;
  const double expected = 2.0 * 1e-6 * std::sqrt(3.0 / (2.0 * 1024.0));
  EXPECT_NEAR(std::sqrt(mean_power) / expected, 1.0, 0.05);
  EXPECT_TRUE(ehs::fit::amplitude_spectrum({0.0, 1.0}, {1.0, 2.0}).f_hz.empty());
}

TEST(Validation, FitPercentIsCompareNrmseByHand) {
  // measured 0, 1, 2, 3: mean 1.5, ‖x − x̄‖² = 2.25 + 0.25 + 0.25 + 2.25 = 5; the prediction
  // misses the last row by 1: ‖x − x̂‖² = 1, fit = 100 (1 − √(1/5)) = 55.278640 %.
  EXPECT_NEAR(fit_percent({0, 1, 2, 3}, {0, 1, 2, 4}), 100.0 * (1.0 - std::sqrt(0.2)), 1e-12);
  EXPECT_NEAR(fit_percent({0, 1, 2, 3}, {0, 1, 2, 4}), 55.27864045, 1e-8);
  EXPECT_DOUBLE_EQ(fit_percent({0, 1, 2, 3}, {0, 1, 2, 3}), 100.0);    // exact
  EXPECT_DOUBLE_EQ(fit_percent({0, 1, 2, 3}, {1.5, 1.5, 1.5, 1.5}), 0.0);  // the mean itself
  EXPECT_DOUBLE_EQ(fit_percent({0, 1, 2, 3}, {3, 2, 1, 0}), 100.0 * (1.0 - std::sqrt(20.0 / 5.0)));  // −100 %
  EXPECT_DOUBLE_EQ(fit_percent({2, 2, 2}, {2, 2, 2}), 100.0);
  EXPECT_EQ(fit_percent({2, 2, 2}, {2, 2, 2.5}), -std::numeric_limits<double>::infinity());
}

TEST(Validation, ThePlantThatMadeTheLogPredictsItAndAnotherDoesNot) {
  const Scenario prior = paper_scenario();
  const Scenario truth = perturbed_plant(prior);
  MeasuredLog log = closed_loop_log(truth, 1.0, 0.0, 0.0, 3);
  // Rows 200 on: the held-out log starts in motion, from its own first row.
  for (auto* v : {&log.t_s, &log.u_sat_m, &log.y_m, &log.p_L_pa}) v->erase(v->begin(), v->begin() + 200);
  const Validation good = validate(log, truth, InputHold::zero_order, 1e-5);
  ASSERT_EQ(good.channels.size(), 2u);
  EXPECT_EQ(good.channels[0].name, "y");
  EXPECT_EQ(good.channels[1].name, "p_L");
  EXPECT_EQ(good.rows, log.rows());
  // The estimated initial state is the log's own (noise-free: its first y and p_L are exact).
  EXPECT_NEAR(good.initial_state.y_m, log.y_m.front(), 1e-9);
  EXPECT_NEAR(good.initial_state.p_L_pa, log.p_L_pa.front(), 1.0);
  // The closed loop's integrator and the fit's RK4 differ by their discretisation only.
  for (const auto& c : good.channels) EXPECT_GT(c.fit_percent, 99.99) << c.name;
  const Validation bad = validate(log, prior, InputHold::zero_order, 1e-5);
  EXPECT_LT(bad.channels[0].fit_percent, good.channels[0].fit_percent - 1.0);
  EXPECT_GT(bad.channels[0].rms_error, 10.0 * good.channels[0].rms_error);
  // White noise of σ on a signal of spread s: the best prediction scores about 100 (1 − σ/s).
  MeasuredLog noisy = log;
  add_white_noise(noisy.y_m, 1e-6, 5);
  const Validation with_noise = validate(noisy, truth, InputHold::zero_order, 1e-5);
  double mean = 0.0, spread = 0.0;
  for (const double y : log.y_m) mean += y / static_cast<double>(log.rows());
  for (const double y : log.y_m) spread += (y - mean) * (y - mean) / static_cast<double>(log.rows());
  EXPECT_NEAR(with_noise.channels[0].fit_percent, 100.0 * (1.0 - 1e-6 / std::sqrt(spread)), 0.5);
  EXPECT_NEAR(with_noise.channels[0].rms_error, 1e-6, 0.1e-6);
  // validation.csv holds both, row for row.
  const std::string csv = validation_csv(log, good);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,u_sat,y,y_sim,p_L,p_L_sim");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), log.rows() + 1);
}

TEST(Validation, ASimulationThatDivergesIsNotScored) {
  const Scenario prior = paper_scenario();
  MeasuredLog log = closed_loop_log(prior, 0.5, 0.0, 0.0, 3);
  // A plant 100 times stiffer in p_L (β_e × 100) has a mode near −3e5 1/s: RK4 on the log's own
  // rows (a sub-step of dt = 1 ms, |hλ| ≈ 300 > 2.8) runs away, and that is what a wildly wrong
  // identified plant does to the held-out log.
  Scenario stiff = prior;
  stiff.plant.bulk_modulus_pa *= 100.0;
  const Validation v = validate(log, stiff, InputHold::zero_order, 1.0);
  ASSERT_TRUE(v.diverged());
  EXPECT_TRUE(v.channels.empty());
  EXPECT_LT(*v.diverged_row, log.rows());
  EXPECT_DOUBLE_EQ(v.diverged_at_s, log.t_s[*v.diverged_row]);
  EXPECT_NE(v.diverged_text().find(fmt::format("row {}", *v.diverged_row + 1)), std::string::npos) << v.diverged_text();
  // Every row before it is finite, and the one at it is not.
  for (std::size_t i = 0; i < *v.diverged_row; ++i) ASSERT_TRUE(std::isfinite(v.simulated.y_m[i])) << i;
  // The same plant resolved (a sub-step of 1e-6 s) stays finite and is scored.
  const Validation resolved = validate(log, stiff, InputHold::zero_order, 1e-6);
  EXPECT_FALSE(resolved.diverged());
  EXPECT_EQ(resolved.channels.size(), 2u);
}

}  // namespace
}  // namespace ehs::fit
