// Identification recovers a plant it has not been told: open-loop and closed-loop logs of
// a plant 20-40 % off the prior, with and without noise; its Jacobian is the finite
// differences' and its covariance the spread of fits on re-noised data.
#include "ehs/fit/identify.hpp"

#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "synthetic_log.hpp"

namespace ehs::fit {
namespace {

using testing::closed_loop_log;
using testing::open_loop_log;
using testing::perturbed_plant;
using testing::true_value;

std::vector<FitParameter> default_keys(const Scenario& prior) {
  return parse_estimate_keys(kDefaultEstimateKeys, prior);
}

IdentifyOptions short_segments() {
  IdentifyOptions o;
  o.segment_s = 0.5;
  return o;
}

TEST(Identify, NoiseFreeOpenLoopRecoversEveryParameterTo0p05Percent) {
  const Scenario prior = paper_scenario();
  const Scenario truth = perturbed_plant(prior);
  // The log's simulation takes sub-steps of 2e-6 s, the fit's of 1e-5 s.
  const MeasuredLog log = open_loop_log(truth, 1.5, 1000.0, 0.0, 0.0, 1);
  const auto keys = default_keys(prior);
  const IdentifyResult r = identify(log, prior, keys, short_segments());
  ASSERT_EQ(r.status, FitStatus::converged) << r.message;
  for (const auto& e : r.estimates) {
    const double t = true_value(truth, e.parameter);
    EXPECT_NEAR(e.value / t, 1.0, 5e-4) << e.parameter.key << " = " << e.value << ", truth " << t;
    EXPECT_TRUE(e.identifiable) << e.parameter.key;
    // Without noise the interval is what the simulation resolves, and still holds the truth.
    EXPECT_LE(e.lower95, t) << e.parameter.key << " in [" << e.lower95 << ", " << e.upper95 << "]";
    EXPECT_GE(e.upper95, t) << e.parameter.key << " in [" << e.lower95 << ", " << e.upper95 << "]";
    EXPECT_GT(e.numerical_error, 0.0) << e.parameter.key;
  }
}

TEST(Identify, NoisyOpenLoopHoldsTheTruthInsideEveryInterval) {
  const Scenario prior = paper_scenario();
  const Scenario truth = perturbed_plant(prior);
  // A position sensor of 1 µm and a pressure transducer of 0.05 bar.
  const MeasuredLog log = open_loop_log(truth, 1.5, 1000.0, 1e-6, 5e3, 11);
  const IdentifyResult r = identify(log, prior, default_keys(prior), short_segments());
  ASSERT_EQ(r.status, FitStatus::converged) << r.message;
  ASSERT_EQ(r.channels.size(), 2u);
  EXPECT_NEAR(r.channels[0].noise_sigma / 1e-6, 1.0, 0.1);  // the noise levels are found
  EXPECT_NEAR(r.channels[1].noise_sigma / 5e3, 1.0, 0.1);
  EXPECT_NEAR(r.covariance_inflation, 1.0, 0.1);            // white residuals: no widening
  for (const auto& e : r.estimates) {
    const double t = true_value(truth, e.parameter);
    EXPECT_LE(e.lower95, t) << e.parameter.key << " in [" << e.lower95 << ", " << e.upper95 << "]";
    EXPECT_GE(e.upper95, t) << e.parameter.key << " in [" << e.lower95 << ", " << e.upper95 << "]";
    EXPECT_LT(e.std_error / e.value, 0.15) << e.parameter.key;  // and the intervals mean something
  }
}

TEST(Identify, ClosedLoopSampledRunRecoversThePlant) {
  const Scenario prior = paper_scenario();
  const Scenario truth = perturbed_plant(prior);
  const MeasuredLog log = closed_loop_log(truth, 1.5, 0.0, 0.0, 3);
  const IdentifyResult r = identify(log, prior, default_keys(prior), short_segments());
  ASSERT_EQ(r.status, FitStatus::converged) << r.message;
  for (const auto& e : r.estimates) {
    const double t = true_value(truth, e.parameter);
    EXPECT_NEAR(e.value / t, 1.0, 5e-3) << e.parameter.key << " = " << e.value << ", truth " << t;
  }
}

TEST(Identify, InitialStateAndLoadAreEstimatedWhenAsked) {
  Scenario truth = perturbed_plant(paper_scenario());
  truth.plant.load_force_n = 150.0;
  truth.sim.initial_state = {0.02, 0.0, 3e4};
  Scenario prior = truth;  // known but for the mass, the load and where the log starts
  prior.plant.mass_kg = 3.0;
  prior.plant.load_force_n = 0.0;
  prior.sim.initial_state = {};
  const MeasuredLog log = open_loop_log(truth, 0.6, 1000.0, 0.0, 0.0, 5);
  const auto keys =
      parse_estimate_keys("plant.mass_kg,plant.load_force_n,initial_state.y_m,initial_state.p_L_pa", prior);
  const IdentifyResult r = identify(log, prior, keys, short_segments());
  ASSERT_EQ(r.status, FitStatus::converged) << r.message;
  ASSERT_EQ(r.estimates.size(), 4u);
  EXPECT_NEAR(r.estimates[0].value, truth.plant.mass_kg, 1e-3 * truth.plant.mass_kg);
  EXPECT_NEAR(r.estimates[1].value, 150.0, 0.5);
  EXPECT_NEAR(r.estimates[2].value, 0.02, 1e-7);
  EXPECT_NEAR(r.estimates[3].value, 3e4, 50.0);
  EXPECT_NEAR(r.identified.sim.initial_state.y_m, 0.02, 1e-7);
  EXPECT_NEAR(r.identified.plant.load_force_n, 150.0, 0.5);
}

TEST(Identify, WithoutPressureTheCombinationsAreNamedNotInverted) {
  // y alone gives three coefficients of a third-order transfer function: five parameters
  // cannot all be separated, and β_e against V_t never can.
  const Scenario truth = perturbed_plant(paper_scenario());
  Scenario prior = truth;  // the parameters not estimated are known exactly
  prior.plant.mass_kg = 3.0;
  prior.plant.bulk_modulus_pa = 7e8;
  MeasuredLog log = open_loop_log(truth, 1.0, 1000.0, 0.0, 0.0, 5);
  const auto keys = parse_estimate_keys("plant.mass_kg,plant.bulk_modulus_pa,plant.half_volume_m3", prior);
  log.p_L_pa.clear();
  const IdentifyResult r = identify(log, prior, keys, short_segments());
  bool named = false;
  for (const auto& w : r.warnings) {
    named = named || (w.find("plant.bulk_modulus_pa and plant.half_volume_m3") != std::string::npos &&
                      w.find("β_e / V_t") != std::string::npos);
  }
  EXPECT_TRUE(named) << (r.warnings.empty() ? std::string("no warning") : r.warnings.front());
  EXPECT_FALSE(r.estimates[1].identifiable);
  EXPECT_FALSE(r.estimates[2].identifiable);
  EXPECT_TRUE(std::isinf(r.estimates[1].std_error));
  // The ratio is still found, and the mass.
  const double ratio = r.estimates[1].value / r.estimates[2].value;
  EXPECT_NEAR(ratio / (truth.plant.bulk_modulus_pa / truth.plant.half_volume_m3), 1.0, 1e-3);
  EXPECT_TRUE(r.estimates[0].identifiable);
  EXPECT_NEAR(r.estimates[0].value / truth.plant.mass_kg, 1.0, 1e-3);
}

TEST(Identify, AutomaticJacobianIsTheFiniteDifferencesOne) {
  const Scenario prior = paper_scenario();
  const Scenario truth = perturbed_plant(prior);
  const MeasuredLog log = open_loop_log(truth, 0.3, 1000.0, 1e-6, 5e3, 2);
  const auto keys = default_keys(prior);
  IdentifyOptions o;
  o.segment_s = 0.1;
  const ShootingJacobian a = shooting_jacobian(log, prior, keys, o);
  o.derivatives = Derivatives::numeric;
  const ShootingJacobian n = shooting_jacobian(log, prior, keys, o);
  // And our own central differences of the residuals, coordinate by coordinate.
  o.derivatives = Derivatives::automatic;
  ASSERT_EQ(a.jacobian.size(), a.residuals.size());
  const std::size_t cols = a.point.size();
  for (std::size_t c = 0; c < cols; ++c) {
    const double h = 1e-6 * std::max(1.0, std::abs(a.point[c]));
    std::vector<double> plus = a.point, minus = a.point;
    plus[c] += h;
    minus[c] -= h;
    const ShootingJacobian rp = shooting_jacobian(log, prior, keys, o, &plus);
    const ShootingJacobian rm = shooting_jacobian(log, prior, keys, o, &minus);
    double scale = 0.0;
    for (std::size_t i = 0; i < a.residuals.size(); ++i) scale = std::max(scale, std::abs(a.jacobian[i][c]));
    for (std::size_t i = 0; i < a.residuals.size(); ++i) {
      const double fd = (rp.residuals[i] - rm.residuals[i]) / (2.0 * h);
      ASSERT_NEAR(a.jacobian[i][c], fd, 1e-5 * scale + 1e-9) << "row " << i << ", column " << c;
      ASSERT_NEAR(a.jacobian[i][c], n.jacobian[i][c], 1e-5 * scale + 1e-9) << "row " << i << ", column " << c;
    }
  }
}

TEST(Identify, CovarianceIsTheSpreadOfFitsOnReNoisedData) {
  // Fits of one plant on 40 noise draws (10 under the sanitizers, below): the spread of their
  // estimates and the reported standard error agree within 20 % for every parameter. Each fit starts at the truth (the
  // spread of the optimum does not depend on where the search starts, and the fits are the
  // faster for it).
  const Scenario truth = perturbed_plant(paper_scenario());
  const Scenario prior = truth;  // the parameters not estimated are known exactly
  const auto keys = parse_estimate_keys("plant.mass_kg,plant.damping_n_s_m,valve.discharge_coeff", prior);
  IdentifyOptions o;
  o.segment_s = 1.0;
  const MeasuredLog clean = open_loop_log(truth, 0.4, 1000.0, 0.0, 0.0, 1, 1e-5);
#if defined(__SANITIZE_ADDRESS__)
  // Under the sanitizers (the asan-ubsan preset) the test's job is the memory and UB checks of
  // the same path, and 40 fits take four minutes there: 10 fits, held to the tolerance of a
  // spread from 10 samples (its relative standard error is 1/√(2·9) ≈ 0.24).
  constexpr int kRuns = 10;
  constexpr double kTolerance = 0.5;
#else
  constexpr int kRuns = 40;
  constexpr double kTolerance = 0.2;
#endif
  std::vector<std::vector<double>> values(keys.size());
  std::vector<double> reported(keys.size(), 0.0);
  for (int k = 0; k < kRuns; ++k) {
    MeasuredLog log = clean;
    add_white_noise(log.y_m, 2e-6, 100 + static_cast<std::uint64_t>(k));
    add_white_noise(log.p_L_pa, 1e4, 900 + static_cast<std::uint64_t>(k));
    const IdentifyResult r = identify(log, prior, keys, o);
    ASSERT_EQ(r.status, FitStatus::converged);
    for (std::size_t j = 0; j < keys.size(); ++j) {
      values[j].push_back(r.estimates[j].value);
      reported[j] += r.estimates[j].std_error / kRuns;
    }
  }
  for (std::size_t j = 0; j < keys.size(); ++j) {
    const double mean = std::accumulate(values[j].begin(), values[j].end(), 0.0) / kRuns;
    double ss = 0.0;
    for (const double v : values[j]) ss += (v - mean) * (v - mean);
    const double spread = std::sqrt(ss / (kRuns - 1));
    EXPECT_NEAR(reported[j] / spread, 1.0, kTolerance) << keys[j].key << ": reported " << reported[j] << ", spread "
                                                << spread;
  }
}

TEST(Identify, SimulationIsThePlantOfTheLoops) {
  // The response the fit simulates is the one Actuator::derivatives gives, step for step:
  // integrate the same RK4 by hand with the plant and compare.
  const Scenario prior = paper_scenario();
  const Actuator plant(prior.plant, prior.load);
  const std::vector<double> t{0.0, 1e-3, 2e-3, 3e-3};
  const std::vector<double> u{2e-3, -3e-3, 9e-3, 1e-3};  // the third beyond the limit: sat applies
  const PlantResponse r = simulate_response(prior.plant, prior.load, State{}, t, u, InputHold::zero_order, 1e-4);
  Actuator::StateVector x{0.0, 0.0, 0.0};
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    for (int j = 0; j < 10; ++j) {
      const double h = (t[i + 1] - t[i]) / 10;
      const double t0 = t[i] + j * h;
      Actuator::StateVector k1, k2, k3, k4, s;
      plant.derivatives(t0, x, u[i], k1);
      for (std::size_t c = 0; c < 3; ++c) s[c] = x[c] + 0.5 * h * k1[c];
      plant.derivatives(t0 + 0.5 * h, s, u[i], k2);
      for (std::size_t c = 0; c < 3; ++c) s[c] = x[c] + 0.5 * h * k2[c];
      plant.derivatives(t0 + 0.5 * h, s, u[i], k3);
      for (std::size_t c = 0; c < 3; ++c) s[c] = x[c] + h * k3[c];
      plant.derivatives(t0 + h, s, u[i], k4);
      for (std::size_t c = 0; c < 3; ++c) x[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
    }
    EXPECT_NEAR(r.y_m[i + 1], x[0], 1e-15 + 1e-12 * std::abs(x[0]));
    EXPECT_NEAR(r.p_L_pa[i + 1], x[2], 1e-9 + 1e-12 * std::abs(x[2]));
  }
}

// A log the model cannot make is not "converged": the residuals are judged against the noise
// the log shows before the fit (the re-estimated noise level always equals the residual). A
// 20 µm, 7 Hz ripple on y (a sensor artefact, against 1 µm of noise) leaves a residual of about
// 20/√2 ≈ 14 µm, some 14 times the log's own 1 µm; the noise alone is explained.
TEST(Identify, ALogTheModelCannotMakeIsUnexplained) {
  const Scenario prior = paper_scenario();
  const Scenario truth = perturbed_plant(prior);
  MeasuredLog log = open_loop_log(truth, 1.5, 1000.0, 1e-6, 5e3, 11);
  const IdentifyResult ok = identify(log, prior, default_keys(prior), short_segments());
  ASSERT_EQ(ok.status, FitStatus::converged) << ok.message;
  EXPECT_NEAR(ok.channels[0].rms_residual / ok.channels[0].measured_noise, 1.0, 0.2);
  for (std::size_t i = 0; i < log.rows(); ++i) log.y_m[i] += 20e-6 * std::sin(2.0 * 3.141592653589793 * 7.0 * log.t_s[i]);
  const IdentifyResult bad = identify(log, prior, default_keys(prior), short_segments());
  EXPECT_EQ(bad.status, FitStatus::unexplained) << bad.message;
  EXPECT_EQ(to_string(bad.status), "unexplained");
  EXPECT_NE(bad.message.find("the residual in y is"), std::string::npos) << bad.message;
  EXPECT_GT(bad.channels[0].rms_residual, kExplainedFactor * bad.channels[0].measured_noise);
}

// What cannot be fitted is refused before the solver starts, never aborting the process: the
// initial state alone (Ceres CHECKs an empty parameter block), a sub-step that would take
// more than kMaxFitSubsteps a pass (1e-12 s over 1.5 s is 1.5e12), a log outside the stroke.
TEST(Identify, WhatCannotBeFittedIsRefusedUpFront) {
  const Scenario prior = paper_scenario();
  const MeasuredLog log = open_loop_log(perturbed_plant(prior), 1.5, 1000.0, 1e-6, 5e3, 11);
  auto keys = parse_estimate_keys("initial_state.y_m,plant.mass_kg", prior);
  keys.pop_back();  // what parse_estimate_keys refuses, a caller could still build
  EXPECT_THROW((void)identify(log, prior, keys, short_segments()), std::invalid_argument);
  IdentifyOptions tiny = short_segments();
  tiny.max_substep_s = 1e-12;
  EXPECT_THROW((void)identify(log, prior, default_keys(prior), tiny), std::invalid_argument);
  MeasuredLog far = log;
  for (double& y : far.y_m) y += 5.0;
  far.lines.resize(far.rows());
  std::iota(far.lines.begin(), far.lines.end(), std::size_t{2});
  EXPECT_THROW((void)identify(far, prior, default_keys(prior), short_segments()), LogError);
}

}  // namespace
}  // namespace ehs::fit
