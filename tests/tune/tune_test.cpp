// ehs/tune: the metric expressions (values by hand), the gain space (its maps and its
// refusals), and the search against a brute-force grid of the same objective.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ehs/core/sim/run.hpp"
#include "ehs/tune/gain_space.hpp"
#include "ehs/tune/metric_expression.hpp"
#include "ehs/tune/tuner.hpp"
#include "ehs/freq/report.hpp"

namespace ehs::tune {
namespace {

Metrics with(double rms, double chattering = 0.0, std::size_t windows = 0) {
  Metrics m;
  m.rms_error_m = rms;
  m.chattering_index = chattering;
  for (std::size_t k = 0; k < windows; ++k) m.windows.push_back({0.0, 1.0, rms * 2.0 + static_cast<double>(k), rms, 10});
  return m;
}

double value(const std::string& text, const std::vector<Metrics>& plants, std::size_t windows = 0) {
  return MetricExpression(text, windows).evaluate(plants);
}

// The column an ExpressionError names, or 0 when the text parses.
std::size_t error_column(const std::string& text, std::size_t windows = 0) {
  try {
    (void)MetricExpression(text, windows);
  } catch (const ExpressionError& e) {
    return e.column();
  }
  return 0;
}

std::string error_text(const std::string& text, std::size_t windows = 0) {
  try {
    (void)MetricExpression(text, windows);
  } catch (const ExpressionError& e) {
    return e.what();
  }
  return "";
}

TEST(MetricExpression, ArithmeticByHand) {
  const std::vector<Metrics> one = {with(0.002, 0.25)};
  EXPECT_DOUBLE_EQ(value("rms_error_m", one), 0.002);
  EXPECT_DOUBLE_EQ(value("rms_error_m * 1000 + 2", one), 4.0);          // 2 + 2
  EXPECT_DOUBLE_EQ(value("1000 * rms_error_m - chattering", one), 1.75);  // 2 − 0.25
  EXPECT_DOUBLE_EQ(value("-(rms_error_m * 500) / 2", one), -0.5);         // −1/2
  EXPECT_DOUBLE_EQ(value("2 + 3 * 4", one), 14.0);                        // precedence
  EXPECT_DOUBLE_EQ(value("(2 + 3) * 4", one), 20.0);
  EXPECT_DOUBLE_EQ(value("10 - 4 - 3", one), 3.0);                        // left to right
  EXPECT_DOUBLE_EQ(value("chattering_index + chattering", one), 0.5);     // alias
  EXPECT_DOUBLE_EQ(value("1e-3", one), 1e-3);
}

TEST(MetricExpression, AggregatesOverPlants) {
  std::vector<Metrics> plants;
  for (int k = 0; k <= 20; ++k) plants.push_back(with(static_cast<double>(k)));
  // 0, 1, ..., 20: mean 10, max 20, min 0; the 95th percentile of type 7 is at h = 0.95·20 = 19.
  EXPECT_DOUBLE_EQ(value("mean(rms_error_m)", plants), 10.0);
  EXPECT_DOUBLE_EQ(value("rms_error_m", plants), 10.0);  // a bare metric is the mean
  EXPECT_DOUBLE_EQ(value("max(rms_error_m)", plants), 20.0);
  EXPECT_DOUBLE_EQ(value("worst(rms_error_m)", plants), 20.0);
  EXPECT_DOUBLE_EQ(value("min(rms_error_m)", plants), 0.0);
  EXPECT_DOUBLE_EQ(value("p95(rms_error_m)", plants), 19.0);
  EXPECT_DOUBLE_EQ(value("p50(rms_error_m)", plants), 10.0);
  EXPECT_DOUBLE_EQ(value("p97.5(rms_error_m)", plants), 19.5);  // h = 19.5: halfway between 19 and 20
  // The aggregate is of the expression per plant: max of (2·rms − 1) is 39.
  EXPECT_DOUBLE_EQ(value("max(2 * rms_error_m - 1)", plants), 39.0);
  // 1, 2, 3: sample standard deviation 1.
  const std::vector<Metrics> three = {with(1.0), with(2.0), with(3.0)};
  EXPECT_DOUBLE_EQ(value("std(rms_error_m)", three), 1.0);
  EXPECT_DOUBLE_EQ(value("std(rms_error_m)", {with(5.0)}), 0.0);
  EXPECT_DOUBLE_EQ(value("p95(rms_error_m)", {with(5.0)}), 5.0);  // one plant: itself
}

TEST(MetricExpression, Windows) {
  const std::vector<Metrics> one = {with(0.001, 0.0, 2)};
  EXPECT_DOUBLE_EQ(value("windows[0].max_abs_error_m", one, 2), 0.002);
  EXPECT_DOUBLE_EQ(value("windows[1].max_abs_error_m", one, 2), 1.002);
  EXPECT_DOUBLE_EQ(value("windows[1].rms_error_m", one, 2), 0.001);
  EXPECT_EQ(error_column("windows[2].max_abs_error_m", 2), 1u);
  EXPECT_NE(error_text("windows[0].max_abs_error_m", 0).find("has 0 metrics windows"), std::string::npos);
  EXPECT_NE(error_text("windows[0].bogus", 1).find("windows[K].max_abs_error_m"), std::string::npos);
}

TEST(MetricExpression, RefusalsSayWhere) {
  EXPECT_EQ(error_column("rms_eror_m"), 1u);
  EXPECT_NE(error_text("rms_eror_m").find("did you mean rms_error_m?"), std::string::npos);
  EXPECT_EQ(error_column("2 * rms_eror_m"), 5u);
  EXPECT_EQ(error_column("rms_error_m +"), 14u);  // ends where a term was expected
  EXPECT_EQ(error_column("(rms_error_m"), 1u);    // the unclosed '('
  EXPECT_EQ(error_column("rms_error_m )"), 13u);
  EXPECT_EQ(error_column("rms_error_m $"), 13u);
  EXPECT_EQ(error_column("max(p95(rms_error_m))"), 5u);  // nested aggregate
  EXPECT_EQ(error_column("median(rms_error_m)"), 1u);     // unknown function
  EXPECT_EQ(error_column("p101(rms_error_m)"), 1u);
  EXPECT_EQ(error_column(""), 1u);
  EXPECT_EQ(error_column("rms_error_m"), 0u);
}

TEST(MetricExpression, StepMetricsAreTheWorstMove) {
  // Two moves by hand: the first rises in 0.05 s, overshoots 2 % and settles in 0.3 s with
  // 1 mm left; the second (1 s to 3 s) never reaches 90 % nor settles, 4 mm short. A move
  // that never rose or settled counts its whole length, 2 s, worse than the first's.
  Metrics m;
  MoveMetrics a;
  a.t_start_s = 0.0;
  a.t_end_s = 1.0;
  a.rise_time_s = 0.05;
  a.overshoot_percent = 2.0;
  a.settling_time_s = 0.3;
  a.steady_state_error_m = 0.001;
  MoveMetrics b;
  b.t_start_s = 1.0;
  b.t_end_s = 3.0;
  b.steady_state_error_m = -0.004;
  m.moves = {a, b};
  const std::vector<Metrics> one{m};
  const MetricScope moves(0, true);
  EXPECT_DOUBLE_EQ(MetricExpression("rise_time_s", moves).evaluate(one), 2.0);
  EXPECT_DOUBLE_EQ(MetricExpression("settling_time_s", moves).evaluate(one), 2.0);
  EXPECT_DOUBLE_EQ(MetricExpression("overshoot_percent", moves).evaluate(one), 2.0);
  EXPECT_DOUBLE_EQ(MetricExpression("steady_state_error_m", moves).evaluate(one), 0.004);
  m.moves = {a};
  EXPECT_DOUBLE_EQ(MetricExpression("settling_time_s + rise_time_s", moves).evaluate(std::vector<Metrics>{m}), 0.35);
  // Without moves the names are refused, saying why.
  EXPECT_NE(error_text("overshoot_percent <= 5").find("reference of moves"), std::string::npos)
      << error_text("overshoot_percent <= 5");
  EXPECT_EQ(error_column("1 + settling_time_s"), 5u);
  EXPECT_FALSE(MetricExpression("settling_time_s", moves).needs_loop());
}

TEST(MetricExpression, LoopMetricsReadTheLoopFigures) {
  const Metrics m = with(0.01);
  const LoopFigures f{6.5, 47.0, 0.8, 1.6, 1.2, 30.0};
  const std::vector<PlantFigures> one{{&m, &f}};
  const MetricExpression pm("phase_margin_deg - 45", 0);
  EXPECT_TRUE(pm.needs_loop());
  EXPECT_DOUBLE_EQ(pm.evaluate(one), 2.0);
  EXPECT_DOUBLE_EQ(MetricExpression("gain_margin_db", 0).evaluate(one), 6.5);
  EXPECT_DOUBLE_EQ(MetricExpression("disk_margin", 0).evaluate(one), 0.8);
  EXPECT_DOUBLE_EQ(MetricExpression("peak_sensitivity * peak_complementary", 0).evaluate(one), 1.6 * 1.2);
  EXPECT_DOUBLE_EQ(MetricExpression("bandwidth_hz + rms_error_m", 0).evaluate(one), 30.01);
  EXPECT_TRUE(MetricConstraint("rms_error_m <= 0.01 * gain_margin_db", 0).needs_loop());
  EXPECT_FALSE(MetricConstraint("rms_error_m <= 0.01", 0).needs_loop());
  // Without figures a loop metric is NaN, never a number that could pass a constraint.
  EXPECT_TRUE(std::isnan(pm.evaluate(std::vector<Metrics>{m})));
  EXPECT_FALSE(MetricConstraint("phase_margin_deg >= 45", 0).violation(std::vector<Metrics>{m}) <= 0.0);
}

TEST(MetricConstraint, SignAndSplit) {
  const std::vector<Metrics> one = {with(0.002, 0.25)};
  // g = lhs − rhs for <=, rhs − lhs for >=; ≤ 0 holds.
  EXPECT_DOUBLE_EQ(MetricConstraint("chattering <= 0.3", 0).violation(one), -0.05);
  EXPECT_DOUBLE_EQ(MetricConstraint("chattering < 0.2", 0).violation(one), 0.05);
  EXPECT_DOUBLE_EQ(MetricConstraint("chattering >= 0.2", 0).violation(one), -0.05);
  EXPECT_DOUBLE_EQ(MetricConstraint("0.3 >= chattering", 0).violation(one), -0.05);
  EXPECT_DOUBLE_EQ(MetricConstraint("chattering <= 0.5", 0).scale(one), 0.5);
  EXPECT_DOUBLE_EQ(MetricConstraint("chattering <= 0", 0).scale(one), 1.0);
  auto column = [](const std::string& t) -> std::size_t {
    try {
      (void)MetricConstraint(t, 0);
    } catch (const ExpressionError& e) {
      return e.column();
    }
    return 0;
  };
  EXPECT_EQ(column("chattering"), 1u);           // no comparison
  EXPECT_EQ(column("chattering = 0.1"), 12u);    // '=' alone
  EXPECT_EQ(column("0 <= chattering <= 1"), 17u);  // a second comparison
  EXPECT_EQ(column("chattering <= bogus"), 15u);   // columns of the right side, in the whole text
}

TEST(GainSpace, UnitMapsByHand) {
  const Scenario base = paper_scenario(true);
  const std::vector<GainRange> g = {make_gain_range("controller.k_e", 0.1, 1000.0, base, "test"),
                                    make_gain_range("controller.w_hat_initial", -2.0, 2.0, base, "test")};
  EXPECT_TRUE(g[0].log_scale);
  EXPECT_FALSE(g[1].log_scale);  // a lower bound ≤ 0 is searched linearly
  // log10: −1 … 3, so u = 0.5 is 10; linear −2 … 2, so u = 0.25 is −1.
  const auto x = from_unit(g, std::vector<double>{0.5, 0.25});
  EXPECT_NEAR(x[0], 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(x[1], -1.0);
  const auto u = to_unit(g, std::vector<double>{1.0, 2.0});  // 1 is a quarter of the decades
  EXPECT_NEAR(u[0], 0.25, 1e-15);
  EXPECT_DOUBLE_EQ(u[1], 1.0);
  // Outside the box: clamped onto it.
  EXPECT_DOUBLE_EQ(to_unit(g, std::vector<double>{1e6, -5.0})[0], 1.0);
  EXPECT_DOUBLE_EQ(to_unit(g, std::vector<double>{1e6, -5.0})[1], 0.0);
  Scenario s = base;
  write_gains(g, std::vector<double>{7.0, 0.5}, s);
  EXPECT_EQ(read_gains(g, s), (std::vector<double>{7.0, 0.5}));
  EXPECT_DOUBLE_EQ(s.config<RobustNnConfig>().k_e, 7.0);
}

std::string refusal(const std::string& text, const Scenario& base) {
  try {
    (void)parse_gain_range(text, base);
  } catch (const GainError& e) {
    return e.what();
  }
  return "";
}

TEST(GainSpace, Refusals) {
  const Scenario base = paper_scenario(true);
  EXPECT_NE(refusal("controller.k_ee=[1,2]", base).find("did you mean controller.k_e?"), std::string::npos);
  EXPECT_NE(refusal("pid.k_p=[1,2]", base).find("another controller"), std::string::npos);
  EXPECT_NE(refusal("plant.mass_kg=[1,2]", base).find("not a controller gain"), std::string::npos);
  EXPECT_NE(refusal("controller.k_e=[2,2]", base).find("empty interval"), std::string::npos);
  EXPECT_NE(refusal("controller.k_e=[3,2]", base).find("inverted"), std::string::npos);
  EXPECT_NE(refusal("controller.k_e=[0,2]", base).find("controller.k_e = 0 is not allowed"), std::string::npos);
  EXPECT_NE(refusal("controller.k_e=[1,inf]", base).find("must be finite"), std::string::npos);
  EXPECT_NE(refusal("controller.nn_enabled=[0,1]", base).find("a setting"), std::string::npos);
  EXPECT_NE(refusal("controller.k_e=1,2", base).find("KEY=[LOWER,UPPER]"), std::string::npos);
  EXPECT_NE(refusal("controller.k_e=[a,2]", base).find("'a' is not a number"), std::string::npos);
  EXPECT_EQ(refusal("controller.k_e=[ 0.5 , 2 ]", base), "");
}

TEST(GainSpace, EveryControllerHasValidDefaults) {
  for (const auto type : kAllControllers) {
    const auto gains = default_gains(type);  // make_gain_range throws on an invalid default
    EXPECT_FALSE(gains.empty()) << type.name();
    for (const auto& g : gains) {
      const auto& sections = type.info().sections;
      EXPECT_NE(std::find(sections.begin(), sections.end(), g.field->section), sections.end()) << g.key;
    }
  }
}

// A short scenario: PID on the paper's plant for 3 s, no window.
Scenario short_pid() {
  Scenario s = paper_scenario(true);
  s.controller_type = ControllerType::of<Pid>();
  s.sim.duration_s = 3.0;
  s.windows.clear();
  s.final_cycle_s = 0.0;
  return s;
}

TEST(Tuner, MatchesABruteForceGrid) {
  // One gain: the tuner's best must be at least as good as the best of a 61-point grid over the
  // same interval, scored by the same runs, and the grid's best must sit near the tuned value.
  const Scenario base = short_pid();
  TuneOptions o;
  o.gains = {make_gain_range("pid.k_i", 10.0, 1e5, base, "test")};
  o.objective = "rms_error_m";
  o.max_evals = 40;
  o.threads = 2;
  const auto r = tune(base, o);
  ASSERT_TRUE(r.best.feasible);
  const CandidateScorer scorer(base, o);
  double grid_best = 1e300;
  double grid_arg = 0.0;
  for (int k = 0; k <= 60; ++k) {
    const double ki = std::pow(10.0, 1.0 + 4.0 * k / 60.0);
    const auto e = scorer.score({ki}, 1.0);
    ASSERT_TRUE(e.ran);
    if (e.objective < grid_best) {
      grid_best = e.objective;
      grid_arg = ki;
    }
  }
  EXPECT_LE(r.best.objective, grid_best * (1.0 + 1e-9));
  // Neighbouring grid points are a factor 10^(4/60) = 1.166 apart.
  EXPECT_LT(std::abs(std::log10(r.best.gains[0] / grid_arg)), 2.0 * 4.0 / 60.0);
  EXPECT_LT(r.best.objective, r.before.objective);
  EXPECT_EQ(r.status, "improved");
  // The best is recomputed the same by a fresh run of its gains.
  EXPECT_DOUBLE_EQ(scorer.score(r.best.gains, 1.0).objective, r.best.objective);
}

TEST(Tuner, SameResultOnOneAndTwoThreads) {
  const Scenario base = short_pid();
  TuneOptions o;
  o.gains = default_gains(base.controller_type);
  o.constraints = {"saturation_time_fraction <= 0.5"};
  o.max_evals = 30;
  o.seed = 11;
  for (const auto global : {GlobalAlgorithm::crs2, GlobalAlgorithm::isres, GlobalAlgorithm::direct}) {
    o.global = global;
    o.threads = 1;
    const auto a = tune(base, o);
    o.threads = 2;
    const auto b = tune(base, o);
    ASSERT_EQ(a.history.size(), b.history.size()) << to_string(global);
    for (std::size_t k = 0; k < a.history.size(); ++k) {
      EXPECT_EQ(a.history[k].gains, b.history[k].gains) << to_string(global) << " evaluation " << k;
    }
    EXPECT_LE(a.history.size(), o.max_evals + 1);  // + the starting gains
  }
}

TEST(Tuner, ConstraintHolds) {
  // The unconstrained optimum (k_p ≈ 62) has the spool saturated 47 % of the run, and more
  // k_p saturates less (40 % at k_p = 1000): with at most 45 % allowed the best lies on the
  // constraint. It must satisfy it, and beat every feasible point of a grid.
  const Scenario base = short_pid();
  TuneOptions o;
  o.gains = {make_gain_range("pid.k_p", 1.0, 5000.0, base, "test")};
  o.constraints = {"saturation_time_fraction <= 0.45"};
  o.max_evals = 40;
  o.global = GlobalAlgorithm::isres;  // the constraint natively
  const auto r = tune(base, o);
  ASSERT_TRUE(r.best.feasible);
  EXPECT_LE(r.best.nominal.saturation_time_fraction, 0.45);
  EXPECT_GT(r.best.gains[0], 100.0);  // pushed off the unconstrained optimum
  const CandidateScorer scorer(base, o);
  for (int k = 0; k <= 30; ++k) {
    const double kp = std::pow(10.0, std::log10(5000.0) * k / 30.0);
    const auto e = scorer.score({kp}, 1.0);
    if (e.feasible) {
      EXPECT_LE(r.best.objective, e.objective * (1.0 + 1e-3)) << "grid k_p = " << kp;
    }
  }
}

// Proportional control alone: L(s) = k_p P(s), so the gain margin falls 20 log10(2) dB for each
// doubling of k_p, and past the margin the loop is unstable.
Scenario proportional_only() {
  Scenario s = short_pid();
  auto& p = s.config<PidConfig>();
  p.k_i = 0.0;
  p.k_d = 0.0;
  return s;
}

TEST(Tuner, LoopFiguresScaleWithTheLoopGain) {
  Scenario s = proportional_only();
  const std::string at = "y=0.02,v=0";
  s.config<PidConfig>().k_p = 50.0;
  const LoopFigures a = loop_figures(s, at);
  ASSERT_TRUE(std::isfinite(a.gain_margin_db)) << a.gain_margin_db;
  ASSERT_GT(a.gain_margin_db, 6.03);
  s.config<PidConfig>().k_p = 100.0;
  const LoopFigures b = loop_figures(s, at);
  EXPECT_NEAR(a.gain_margin_db - b.gain_margin_db, 20.0 * std::log10(2.0), 1e-6);
  // 1 % beyond the margin: unstable, no margins at all.
  s.config<PidConfig>().k_p = 50.0 * std::pow(10.0, a.gain_margin_db / 20.0) * 1.01;
  const LoopFigures c = loop_figures(s, at);
  EXPECT_EQ(c.gain_margin_db, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(c.peak_sensitivity, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(c.bandwidth_hz));  // so neither bandwidth_hz >= X nor <= X holds
  EXPECT_FALSE(MetricConstraint("bandwidth_hz >= 1", 0).violation(std::vector<PlantFigures>{{nullptr, &c}}) <= 0.0);
  // The figures are linearize's own.
  s.config<PidConfig>().k_p = 50.0;
  freq::LinearizeRequest request;
  request.at = at;
  const auto r = freq::run_linearize(s, request);
  EXPECT_EQ(a.phase_margin_deg, r.margins.phase_margin_deg);
  EXPECT_EQ(a.disk_margin, r.margins.disk_alpha);
  EXPECT_EQ(a.bandwidth_hz, r.closed_loop_bandwidth_hz);
}

TEST(Tuner, GainMarginConstraintHolds) {
  // The most aggressive loop (the least phase margin) with at least 12 dB of gain margin: the
  // phase margin falls as k_p rises, and the gain margin falls 20 dB per decade of k_p, so the
  // best is where the margin is 12 dB, k_p* = k₀ 10^((GM(k₀) − 12)/20).
  const Scenario base = proportional_only();
  TuneOptions o;
  o.gains = {make_gain_range("pid.k_p", 1.0, 5000.0, base, "test")};
  o.objective = "phase_margin_deg";
  o.constraints = {"gain_margin_db >= 12"};
  o.loop_at = "y=0.02,v=0";
  o.max_evals = 80;
  o.global = GlobalAlgorithm::isres;
  const auto r = tune(base, o);
  ASSERT_TRUE(r.best.feasible) << r.best.failure;
  ASSERT_TRUE(r.best.nominal_loop.has_value());
  EXPECT_EQ(r.loop_at, "y=0.02,v=0");
  EXPECT_GE(r.best.nominal_loop->gain_margin_db, 12.0);
  EXPECT_EQ(r.best.objective, r.best.nominal_loop->phase_margin_deg);
  Scenario s = base;
  s.config<PidConfig>().k_p = 10.0;
  const double expected = 10.0 * std::pow(10.0, (loop_figures(s, o.loop_at).gain_margin_db - 12.0) / 20.0);
  EXPECT_NEAR(r.best.gains[0] / expected, 1.0, 0.02) << r.best.gains[0] << " against " << expected;
  const CandidateScorer scorer(base, o);
  EXPECT_LT(scorer.score({expected * 1.05}, 1.0).objective, scorer.score({expected}, 1.0).objective);
  EXPECT_FALSE(scorer.score({expected * 1.05}, 1.0).feasible);
}

TEST(Tuner, StepRequirements) {
  // Settling as fast as it can with at most 3 % overshoot, on steps 10 → 15 → 12.5 mm, from
  // k_p = 5 (settling 0.93 s). Below k_p ≈ 30 the overshoot passes 3 %.
  Scenario base = short_pid();
  base.reference.type = ReferenceType::of<PrefilteredStep>();
  auto& step = base.reference.params_of<PrefilteredStep>();
  step.waypoints_m = {0.01, 0.015, 0.0125};
  step.dwell_s = 1.0;
  step.prefilter_bandwidth_rad_s = 200.0;
  base.sim.initial_state.y_m = 0.01;
  base.config<PidConfig>().k_p = 5.0;
  TuneOptions o;
  o.gains = {make_gain_range("pid.k_p", 1.0, 5000.0, base, "test")};
  o.objective = "settling_time_s";
  o.constraints = {"overshoot_percent <= 3"};
  o.max_evals = 80;
  o.global = GlobalAlgorithm::isres;
  const auto r = tune(base, o);
  ASSERT_TRUE(r.best.feasible) << r.best.failure;
  ASSERT_EQ(r.best.nominal.moves.size(), 2u);
  double worst_settling = 0.0;
  for (const auto& mv : r.best.nominal.moves) {
    EXPECT_LE(mv.overshoot_percent, 3.0);
    ASSERT_FALSE(std::isnan(mv.settling_time_s));
    worst_settling = std::max(worst_settling, mv.settling_time_s);
  }
  EXPECT_EQ(r.best.objective, worst_settling);
  EXPECT_EQ(r.status, "made_feasible");  // k_p = 5 overshoots 9 %
  const CandidateScorer scorer(base, o);
  for (int k = 0; k <= 30; ++k) {
    const double kp = std::pow(10.0, std::log10(5000.0) * k / 30.0);
    const auto e = scorer.score({kp}, 1.0);
    if (e.feasible) {
      EXPECT_LE(r.best.objective, e.objective * 1.02) << "grid k_p = " << kp;
    }
  }
}

TEST(Tuner, RunsThatFailAreInfeasibleNotFatal) {
  // Every run "diverges": the reference rises to 52 mm, and the divergence bound is 1 mm.
  Scenario base = short_pid();
  base.sim.divergence_position_m = 1e-3;
  TuneOptions o;
  o.gains = {make_gain_range("pid.k_p", 1.0, 5000.0, base, "test")};
  o.max_evals = 10;
  const auto r = tune(base, o);
  EXPECT_EQ(r.status, "infeasible");
  EXPECT_FALSE(r.best.ran);
  EXPECT_NE(r.best.failure.find("diverged"), std::string::npos) << r.best.failure;
}

TEST(Tuner, RobustPlantsAreTheMonteCarloDraws) {
  // Plant j of a robust tuning is the true plant of Monte Carlo run j with the same seed, so
  // the scorer's first plant reproduces that run exactly.
  Scenario base = short_pid();
  TuneOptions o;
  o.gains = default_gains(base.controller_type);
  o.robust = 3;
  o.seed = 5;
  EXPECT_THROW((void)CandidateScorer(base, o), std::invalid_argument);  // no [uncertainty]
  base.uncertainty.at("mass_kg") = parse_spread("uniform 20%");
  base.uncertainty.at("bulk_modulus_pa") = parse_spread("uniform 20%");
  const CandidateScorer scorer(base, o);
  const auto e = scorer.score(read_gains(o.gains, base), 1.0);
  ASSERT_TRUE(e.ran);
  Scenario run0 = base;
  RunStream stream(o.seed, 0);
  run0.nominal_plant = base.nominal();
  run0.plant = draw_plant(base.plant, base.uncertainty, stream);
  NullSink sink;
  const auto out = run_scenario(run0, sink, 0, o.seed);
  EXPECT_EQ(e.nominal.rms_error_m, out.metrics.rms_error_m);
  EXPECT_NE(out.metrics.rms_error_m, run_scenario(base, sink).metrics.rms_error_m);  // a different plant
}

}  // namespace
}  // namespace ehs::tune
