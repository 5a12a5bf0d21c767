// The log's effects (log_effects.hpp): an input delay and the sensors' offsets, estimated beside
// the plant's numbers.
//  - The delayed input is the input shifted in time: a delay of a whole sample gives the
//    response to the log's column moved down one row (made here by moving it, not by the delay
//    code), for the held input and for straight lines; a fractional delay lies between.
//  - A log whose plant got its input one sample late and whose pressure sensor reads 2 bar high
//    gives back the delay, the offset and the plant, each inside its interval; the same log
//    without a delay gives a delay of 0 inside the search, not on its bound.
//  - An offset of a channel the fit does not compare is refused.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/fit/identify.hpp"
#include "synthetic_log.hpp"

namespace ehs::fit {
namespace {

using testing::open_loop_log;
using testing::perturbed_plant;
using testing::true_value;

// The log's input column one row later: the plant gets at row i what the log holds at row i − 1.
std::vector<double> one_row_late(const std::vector<double>& u) {
  std::vector<double> out = u;
  std::copy(u.begin(), u.end() - 1, out.begin() + 1);
  return out;
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

TEST(LogEffects, AWholeSampleOfDelayIsTheColumnMovedDownARow) {
  const Scenario s = paper_scenario();
  const MeasuredLog log = open_loop_log(s, 0.3, 1000.0, 0.0, 0.0, 1, 1e-5);
  const std::vector<double> late = one_row_late(log.u_sat_m);
  for (const InputHold hold : {InputHold::zero_order, InputHold::linear}) {
    LogEffects one_sample;
    one_sample.input_delay_s = 1e-3;
    const PlantResponse delayed =
        simulate_response(s.plant, s.load, s.sim.initial_state, log.t_s, log.u_sat_m, hold, 1e-5, one_sample);
    const PlantResponse moved = simulate_response(s.plant, s.load, s.sim.initial_state, log.t_s, late, hold, 1e-5);
    const PlantResponse prompt =
        simulate_response(s.plant, s.load, s.sim.initial_state, log.t_s, log.u_sat_m, hold, 1e-5);
    // The same to rounding (the sub-steps' windows meet the rows' edges within 1e-19 s), where
    // the delay itself moves y by micrometres.
    const double moved_by = max_abs_difference(prompt.y_m, moved.y_m);
    EXPECT_GT(moved_by, 1e-6);
    EXPECT_LT(max_abs_difference(delayed.y_m, moved.y_m), 1e-9 * moved_by);
    EXPECT_LT(max_abs_difference(delayed.p_L_pa, moved.p_L_pa), 1e-9 * max_abs_difference(prompt.p_L_pa, moved.p_L_pa));
    // Half a sample: the held input switches halfway between rows. Made independently on a log
    // of twice the rows, each row's value from the middle of its interval on.
    if (hold != InputHold::zero_order) continue;
    std::vector<double> t2, u2;
    for (std::size_t i = 0; i < log.rows(); ++i) {
      t2.push_back(log.t_s[i]);
      u2.push_back(i == 0 ? log.u_sat_m[0] : log.u_sat_m[i - 1]);
      t2.push_back(log.t_s[i] + 0.5e-3);
      u2.push_back(log.u_sat_m[i]);
    }
    LogEffects half;
    half.input_delay_s = 0.5e-3;
    const PlantResponse mid =
        simulate_response(s.plant, s.load, s.sim.initial_state, log.t_s, log.u_sat_m, hold, 1e-5, half);
    const PlantResponse fine = simulate_response(s.plant, s.load, s.sim.initial_state, t2, u2, hold, 1e-5);
    std::vector<double> fine_at_rows;
    for (std::size_t i = 0; i < log.rows(); ++i) fine_at_rows.push_back(fine.y_m[2 * i]);
    EXPECT_LT(max_abs_difference(mid.y_m, fine_at_rows), 1e-9 * moved_by);
  }
}

TEST(LogEffects, ADelayAndAPressureOffsetAreFoundBesideThePlant) {
  const Scenario prior = paper_scenario();
  const Scenario truth = perturbed_plant(prior);
  // The plant got the input a sample late; the p_L sensor reads 2 bar high; noise of 1 µm and
  // 0.05 bar.
  MeasuredLog made = open_loop_log(truth, 1.5, 1000.0, 0.0, 0.0, 1);
  MeasuredLog log = made;
  {
    // open_loop_log drove the plant with the column as it is: re-simulate on the column moved
    // down a row, and log the original column.
    const PlantResponse r = simulate_response(truth.plant, truth.load, truth.sim.initial_state, made.t_s,
                                              one_row_late(made.u_sat_m), InputHold::zero_order, 2e-6);
    log.y_m = r.y_m;
    log.p_L_pa = r.p_L_pa;
    add_white_noise(log.y_m, 1e-6, 3);
    add_white_noise(log.p_L_pa, 5e3, 4);
    for (double& p : log.p_L_pa) p += 2e5;
  }
  const auto keys = parse_estimate_keys(std::string(kDefaultEstimateKeys) + ",log.input_delay_s,log.p_L_offset_pa", prior);
  IdentifyOptions o;
  o.segment_s = 0.5;
  const IdentifyResult r = identify(log, prior, keys, o);
  ASSERT_EQ(r.status, FitStatus::converged) << r.message;
  for (const auto& e : r.estimates) {
    EXPECT_TRUE(e.identifiable) << e.parameter.key;
    if (e.parameter.log_effect) {
      const double t = e.parameter.index == kInputDelay ? 1e-3 : 2e5;
      EXPECT_LE(e.lower95, t) << e.parameter.key << " = " << e.value << " in [" << e.lower95 << ", " << e.upper95 << "]";
      EXPECT_GE(e.upper95, t) << e.parameter.key << " = " << e.value << " in [" << e.lower95 << ", " << e.upper95 << "]";
    } else {
      // Within 10 %, not within the intervals: at a whole-sample delay the cost has a kink in
      // the delay, and the Gauss-Newton covariance from the secant across it is too narrow for
      // the numbers correlated with it (m and β_e here: the truth outside their intervals in 2
      // of 4 noise seeds, 2-8 % off; docs/identification.md).
      EXPECT_NEAR(e.value / true_value(truth, e.parameter), 1.0, 0.1) << e.parameter.key << " = " << e.value;
    }
  }
  // The delay to a few hundredths of a sample, the offset to 0.01 bar.
  EXPECT_NEAR(r.log_effects.input_delay_s, 1e-3, 3e-5);
  EXPECT_NEAR(r.log_effects.p_L_offset_pa, 2e5, 1e3);
  // And the response fit.csv draws is the log's: delayed and offset.
  EXPECT_LT(std::abs(std::accumulate(r.simulated.p_L_pa.begin(), r.simulated.p_L_pa.end(), 0.0) -
                     std::accumulate(log.p_L_pa.begin(), log.p_L_pa.end(), 0.0)) /
                static_cast<double>(log.rows()),
            1e3);

  // The same plant without the delay: the estimate is 0 within its interval, inside the search.
  MeasuredLog prompt = open_loop_log(truth, 1.5, 1000.0, 1e-6, 5e3, 5);
  const IdentifyResult r0 =
      identify(prompt, prior, parse_estimate_keys(std::string(kDefaultEstimateKeys) + ",log.input_delay_s", prior), o);

  ASSERT_EQ(r0.status, FitStatus::converged) << r0.message;
  const ParameterEstimate& d = r0.estimates.back();
  EXPECT_LE(d.lower95, 0.0);
  EXPECT_GE(d.upper95, 0.0);
  // Resolved to half the fit's sub-step (3.1e-5 s here, the prior's resolving one): the
  // estimate's kink at a whole sample (identify.cpp), and in its standard error.
  EXPECT_LT(std::abs(d.value), 0.5 * r0.substep_s);
  EXPECT_GE(d.numerical_error, 0.5 * r0.substep_s);
}

TEST(LogEffects, AnOffsetOfAChannelNotComparedIsRefused) {
  const Scenario prior = paper_scenario();
  const MeasuredLog log = open_loop_log(prior, 0.5, 1000.0, 0.0, 0.0, 1, 1e-5);
  try {
    (void)identify(log, prior, parse_estimate_keys("plant.mass_kg,log.p_A_offset_pa", prior));
    FAIL() << "an offset of p_A was fitted to a log and plant without p_A";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("log.p_A_offset_pa"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("compares y, p_L"), std::string::npos) << e.what();
  }
  // The log.* keys alone are not a fit of the plant.
  EXPECT_THROW((void)parse_estimate_keys("log.input_delay_s", prior), ArgumentError);
}

}  // namespace
}  // namespace ehs::fit
