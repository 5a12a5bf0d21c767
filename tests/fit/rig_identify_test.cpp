// Identification of a rig's physics (rig_model.hpp): the second-order spool driven by the
// command, the two chambers of an asymmetric cylinder, Stribeck friction and the end stops.
//  - The Jacobian the fit differentiates (dual numbers through RK4) is the finite differences'
//    one on a log that crosses every non-smooth term: the friction's reversal at ẏ = 0 (its
//    tanh), the spool in its sleeve (the contact switches on at the limit, the metering clamp
//    holds it) and the orifices' switch of edges at x_v = 0. Where a difference straddles a
//    switch, a shorter one does not. A friction law with a true sgn(ẏ) in place of the tanh
//    fails it (tried).
//  - A rig's own log (simulated with a finer step than the fit's) gives back its numbers to
//    within their intervals, from a prior 15-30 % off.
//  - What cannot be fitted is refused before the fit: a number of a component the prior does
//    not have, a spool with dynamics and no command logged.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/validation.hpp"
#include "ehs/fit/excitation.hpp"
#include "ehs/fit/fit_parameters.hpp"
#include "ehs/fit/identify.hpp"
#include "ehs/fit/plant_response.hpp"
#include "synthetic_log.hpp"

namespace ehs::fit {
namespace {

using testing::multisine;
using testing::rig_log;
using testing::rig_truth;

TEST(RigIdentify, AutomaticJacobianIsTheFiniteDifferencesOneThroughTheNonSmoothTerms) {
  const Scenario truth = rig_truth();
  // Square steps to 97 % of the spool's limits and back: the second-order spool overshoots
  // them by 4.6 % into the sleeve, the piston reverses with each, the spool crosses 0 on every
  // edge. (Commanded to the limit itself, the spool would rest against the sleeve, where the
  // clamp's slope is 1 on one side and 0 on the other: no derivative, for the fit either.)
  ExcitationSpec spec;
  spec.kind = ExcitationKind::steps;
  spec.amplitude_m = 0.97 * truth.plant.spool.upper_m;
  spec.f_max_hz = 10.0;
  spec.duration_s = 0.2;
  spec.sample_rate_hz = 1000.0;
  const Excitation e = make_excitation(spec);
  const MeasuredLog log = rig_log(truth, e, 1e-5);
  // The log crosses what it should: x_v held at the limit (in the sleeve), ẏ changing sign.
  const PlantResponse r = simulate_response(truth.plant, truth.load, truth.sim.initial_state, e.t_s, log.command_m,
                                            InputHold::zero_order, 1e-5);
  const auto at_limit = std::count_if(r.x_v_m.begin(), r.x_v_m.end(),
                                      [&](double x) { return std::abs(x) == truth.plant.spool.upper_m; });
  EXPECT_GE(at_limit, 4);
  int reversals = 0;
  for (std::size_t i = 1; i < r.y_dot_m_s.size(); ++i) reversals += (r.y_dot_m_s[i] > 0) != (r.y_dot_m_s[i - 1] > 0);
  EXPECT_GE(reversals, 3);

  Scenario prior = truth;
  prior.plant.valve_natural_frequency_hz *= 0.8;
  prior.plant.static_friction_n *= 1.2;
  const auto keys = parse_estimate_keys(
      "plant.mass_kg,plant.damping_n_s_m,plant.area_b_m2,plant.dead_volume_a_m3,plant.internal_leakage_m3_s_pa,"
      "valve.natural_frequency_hz,valve.damping_ratio,friction.static_force_n,friction.coulomb_force_n,"
      "friction.stribeck_velocity_m_s",
      prior);
  IdentifyOptions o;
  o.segment_s = 0.1;
  o.max_substep_s = 1e-5;
  const ShootingJacobian a = shooting_jacobian(log, prior, keys, o);
  // y, ẏ, p_A, p_B, x_v, ẋ_v per segment, two segments, after the ten numbers.
  ASSERT_EQ(a.point.size(), keys.size() + 2 * 6);
  const std::size_t cols = a.point.size();
  std::size_t one_sided = 0;
  for (std::size_t c = 0; c < cols; ++c) {
    // A step of 1e-4 in the search's coordinates (log-scaled numbers, states in their scales):
    // at 1e-6 the rounding of residuals of some 400 noise levels already shows in the 4th digit.
    const double h = 1e-4 * std::max(1.0, std::abs(a.point[c]));
    std::vector<double> plus = a.point, minus = a.point;
    plus[c] += h;
    minus[c] -= h;
    const ShootingJacobian rp = shooting_jacobian(log, prior, keys, o, &plus);
    const ShootingJacobian rm = shooting_jacobian(log, prior, keys, o, &minus);
    double scale = 0.0;
    for (std::size_t i = 0; i < a.residuals.size(); ++i) scale = std::max(scale, std::abs(a.jacobian[i][c]));
    ASSERT_GT(scale, 0.0) << "column " << c << " moves no residual";
    std::vector<double> short_plus, short_minus;  // the residuals a hundredth of h either side
    for (std::size_t i = 0; i < a.residuals.size(); ++i) {
      const double fd = (rp.residuals[i] - rm.residuals[i]) / (2.0 * h);
      // A law switched inside an RK4 step (the sleeve's contact, the orifice's side) makes the
      // residuals piecewise smooth in the coordinates: where a difference straddles no switch
      // it agrees with the dual numbers to its own truncation, some 1e-5 of the column here.
      if (std::abs(a.jacobian[i][c] - fd) <= 1e-4 * scale + 1e-9) continue;
      // Where it straddles one (the spool meeting its sleeve, where the metering clamps x_v,
      // within h of a row), the dual numbers carry the slope of the side the point is on: a
      // difference a hundred times shorter no longer straddles it and agrees.
      const double h2 = 1e-2 * h;
      if (short_plus.empty()) {
        std::vector<double> plus2 = a.point, minus2 = a.point;
        plus2[c] += h2;
        minus2[c] -= h2;
        short_plus = shooting_jacobian(log, prior, keys, o, &plus2).residuals;
        short_minus = shooting_jacobian(log, prior, keys, o, &minus2).residuals;
      }
      const double r_plus = short_plus[i];
      const double r_minus = short_minus[i];
      const double tol = 1e-3 * scale + 1e-9;
      const double central2 = (r_plus - r_minus) / (2.0 * h2);
      const double forward2 = (r_plus - a.residuals[i]) / h2;
      const double backward2 = (a.residuals[i] - r_minus) / h2;
      ASSERT_TRUE(std::abs(a.jacobian[i][c] - central2) <= tol || std::abs(a.jacobian[i][c] - forward2) <= tol ||
                  std::abs(a.jacobian[i][c] - backward2) <= tol)
          << "row " << i << ", column " << c << ": dual " << a.jacobian[i][c] << ", central " << fd << " (h), "
          << central2 << " (h/100), forward " << forward2 << ", backward " << backward2;
      ++one_sided;
    }
  }
  // Switches are met at a few rows (and what follows them), not throughout: 3.5 % of the
  // entries here.
  EXPECT_LT(one_sided, a.residuals.size() * cols / 20) << one_sided << " entries needed the shorter difference";
}

TEST(RigIdentify, ARigsOwnLogGivesBackItsNumbers) {
  const Scenario truth = rig_truth();
  // 1 s of a multisine from 1 to 30 Hz at ±5 mm of spool (2.4 mm of travel: a shorter or
  // smaller one leaves b, F_C and m barely apart), simulated at 2e-6 s (the fit steps 1e-5 s).
  const MeasuredLog log = rig_log(truth, multisine(1.0, 5e-3, 30.0), 2e-6);
  Scenario prior = truth;
  prior.plant.mass_kg *= 1.2;
  prior.plant.damping_n_s_m *= 1.3;
  prior.plant.valve_natural_frequency_hz *= 0.8;
  prior.plant.valve_damping_ratio *= 1.25;
  prior.plant.coulomb_friction_n *= 0.85;
  const auto keys = parse_estimate_keys(
      "plant.mass_kg,plant.damping_n_s_m,valve.natural_frequency_hz,valve.damping_ratio,friction.coulomb_force_n",
      prior);
  IdentifyOptions o;
  o.segment_s = 0.5;
  o.max_substep_s = 1e-5;
  const IdentifyResult r = identify(log, prior, keys, o);
  ASSERT_EQ(r.status, FitStatus::converged) << r.message;
  // The fit compares y, p_A, p_B and x_v.
  ASSERT_EQ(r.channels.size(), 4u);
  EXPECT_EQ(r.channels[1].name, "p_A");
  EXPECT_EQ(r.channels[3].name, "x_v");
  for (const auto& e : r.estimates) {
    const double truth_value = plant_quantity(truth.plant, e.parameter.index);
    EXPECT_NEAR(e.value / truth_value, 1.0, 0.01) << e.parameter.key;
    EXPECT_TRUE(e.identifiable) << e.parameter.key;
  }
  // The identified scenario holds them, and its plant reproduces the log.
  EXPECT_NEAR(r.identified.plant.valve_natural_frequency_hz / 43.6, 1.0, 0.01);
  double worst = 0.0;
  for (std::size_t i = 0; i < log.rows(); ++i) worst = std::max(worst, std::abs(r.simulated.y_m[i] - log.y_m[i]));
  EXPECT_LT(worst, 1e-6);
}

TEST(RigIdentify, WhatThePriorCannotSeeIsRefused) {
  Scenario paper;
  // A number of a component the prior's plant does not have.
  try {
    (void)parse_estimate_keys("plant.mass_kg,valve.time_constant_s", paper);
    FAIL() << "valve.time_constant_s was accepted for valve.dynamics = none";
  } catch (const ArgumentError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("valve.dynamics = \"first_order\""), std::string::npos) << what;
    EXPECT_NE(what.find("--set valve.dynamics=first_order"), std::string::npos) << what;
  }
  EXPECT_THROW((void)parse_estimate_keys("friction.coulomb_force_n", paper), ArgumentError);
  EXPECT_THROW((void)parse_estimate_keys("plant.area_b_m2", paper), ArgumentError);
  const Scenario truth = rig_truth();
  EXPECT_NO_THROW((void)parse_estimate_keys("valve.natural_frequency_hz,plant.area_b_m2,friction.coulomb_force_n", truth));
  // A spool with dynamics and only its position logged: nothing drives it.
  MeasuredLog log = rig_log(truth, multisine(0.2, 2e-3, 40.0), 1e-5);
  log.command_m.clear();
  const auto keys = parse_estimate_keys("valve.natural_frequency_hz", truth);
  try {
    (void)identify(log, truth, keys);
    FAIL() << "a spool with dynamics was fitted without its command";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("log the command too"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ehs::fit
