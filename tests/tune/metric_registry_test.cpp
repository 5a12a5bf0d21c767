// The metric registry (analysis/metric_registry.hpp) and its readers: summary.json, tune's
// expressions and the candidates' bytes between MPI ranks each see every registered metric.
// The expected values are set by hand, field by field, one distinct number each: a reader that
// skips a metric, or reads another's field, fails here.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ehs/core/analysis/metric_registry.hpp"
#include "ehs/io/summary.hpp"
#include "ehs/tune/evaluation_codec.hpp"
#include "ehs/tune/metric_expression.hpp"

namespace ehs::tune {
namespace {

Metrics hand_set() {
  Metrics m;
  m.max_abs_error_m = 1.5;
  m.rms_error_m = 2.5;
  m.iae_m_s = 3.5;
  m.itae_m_s2 = 4.5;
  m.saturation_time_fraction = 0.125;
  m.saturation_entries = 6;
  m.duration_s = 7.5;
  m.samples = 8;
  m.control_energy_m2_s = 9.5;
  m.chattering_index = 0.0625;
  m.final_cycle = {30.0, 40.0, 11.5, 12.5, 13};
  m.windows = {{1.0, 2.0, 14.5, 15.5, 16}, {3.0, 4.0, 17.5, 18.5, 19}};
  MoveMetrics v;
  v.t_start_s = 20.5;
  v.from_m = 21.5;
  v.to_m = 22.5;
  v.t_end_s = 23.5;
  v.rise_time_s = MoveMetrics::kNone;
  v.overshoot_percent = 24.5;
  v.peak_m = 25.5;
  v.peak_time_s = 26.5;
  v.settling_time_s = 27.5;
  v.steady_state_error_m = 28.5;
  v.samples = 29;
  m.moves = {v};
  return m;
}

// Every whole-run metric by its summary.json name, with hand_set()'s value.
const std::vector<std::pair<std::string, double>> kExpected{
    {"max_abs_error_m", 1.5},  {"rms_error_m", 2.5},          {"iae_m_s", 3.5},
    {"itae_m_s2", 4.5},        {"saturation_time_fraction", 0.125}, {"saturation_entries", 6},
    {"duration_s", 7.5},       {"samples", 8},                {"control_energy_m2_s", 9.5},
    {"chattering_index", 0.0625}};

TEST(MetricRegistry, ListsEveryFieldOfMetricsOnceWithAUnitAndADescription) {
  ASSERT_EQ(kNumRunMetrics, kExpected.size()) << "a metric was added: give it a value in hand_set()";
  const Metrics m = hand_set();
  for (std::size_t i = 0; i < kNumRunMetrics; ++i) {
    const RunMetric& r = kRunMetrics[i];
    EXPECT_EQ(r.name, kExpected[i].first);
    EXPECT_EQ(r.value(m), kExpected[i].second) << r.name;
    EXPECT_NE((r.real == nullptr), (r.count == nullptr)) << r.name << ": exactly one field";
    EXPECT_FALSE(r.description.empty()) << r.name;
    EXPECT_EQ(run_metric_index(r.name), i);
  }
  EXPECT_EQ(run_metric_index("no_such_metric"), kNumRunMetrics);
  static_assert(run_metric("rms_error_m").real == &Metrics::rms_error_m);
}

TEST(MetricRegistry, SummaryJsonHasEveryMetricWithItsValueAndCountsAsIntegers) {
  const auto j = nlohmann::json::parse(io::metrics_json(hand_set()));
  for (const auto& [name, value] : kExpected) {
    ASSERT_TRUE(j.contains(name)) << name;
    EXPECT_EQ(j[name].get<double>(), value) << name;
    const RunMetric& r = kRunMetrics[run_metric_index(name)];
    EXPECT_EQ(j[name].is_number_integer(), r.count != nullptr) << name;
  }
  // And the structured ones beside them: 10 registered + final_cycle, windows, moves.
  EXPECT_EQ(j.size(), kExpected.size() + 3);
  EXPECT_EQ(j["final_cycle"]["max_abs_error_m"].get<double>(), 11.5);
  EXPECT_EQ(j["windows"][1]["rms_error_m"].get<double>(), 18.5);
  EXPECT_TRUE(j["moves"][0]["rise_time_s"].is_null());
}

TEST(MetricRegistry, TuneExpressionsTakeEveryMetricAndItsAlias) {
  const std::vector<Metrics> plants{hand_set()};
  for (const auto& [name, value] : kExpected) {
    EXPECT_EQ(MetricExpression(name, 0).evaluate(plants), value) << name;
  }
  EXPECT_EQ(MetricExpression("chattering", 0).evaluate(plants), 0.0625);
  EXPECT_EQ(MetricExpression("control_energy", 0).evaluate(plants), 9.5);
  EXPECT_EQ(MetricExpression("final_cycle_error_m", 0).evaluate(plants), 11.5);
  EXPECT_EQ(MetricExpression("windows[1].max_abs_error_m", 2).evaluate(plants), 17.5);
  const auto& names = metric_names();
  for (const auto& [name, value] : kExpected) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
}

Evaluation evaluation() {
  Evaluation e;
  e.stage = "global";
  e.search = 3;
  e.gains = {1.0, 2.0};
  e.ran = true;
  e.feasible = false;
  e.failure = "";
  e.objective = 0.5;
  e.constraints = {-1.0, std::nan("")};
  e.merit = 0.75;
  e.nominal = hand_set();
  e.nominal_loop = LoopFigures{6.5, 47.0, 0.8, 1.6, 1.2, std::nan("")};
  return e;
}

// What an MPI rank receives is what the scoring rank had: every registered metric, the final
// cycle, the windows and the moves (the moves once did not travel).
TEST(EvaluationCodec, EveryMetricAndEveryMoveTravels) {
  const std::vector<Evaluation> sent{evaluation(), Evaluation{}};
  const auto got = unpack_evaluations(pack_evaluations(sent));
  ASSERT_EQ(got.size(), 2u);
  const Metrics& m = got[0].nominal;
  for (const auto& [name, value] : kExpected) {
    EXPECT_EQ(kRunMetrics[run_metric_index(name)].value(m), value) << name;
  }
  EXPECT_EQ(m.final_cycle.rms_error_m, 12.5);
  EXPECT_EQ(m.final_cycle.samples, 13u);
  ASSERT_EQ(m.windows.size(), 2u);
  EXPECT_EQ(m.windows[1].t1_s, 4.0);
  EXPECT_EQ(m.windows[1].samples, 19u);
  ASSERT_EQ(m.moves.size(), 1u);
  EXPECT_TRUE(std::isnan(m.moves[0].rise_time_s));
  EXPECT_EQ(m.moves[0].settling_time_s, 27.5);
  EXPECT_EQ(m.moves[0].steady_state_error_m, 28.5);
  EXPECT_EQ(m.moves[0].samples, 29u);
  EXPECT_EQ(got[0].stage, "global");
  EXPECT_EQ(got[0].search, 3u);
  EXPECT_EQ(got[0].gains, (std::vector<double>{1.0, 2.0}));
  EXPECT_TRUE(got[0].ran);
  EXPECT_FALSE(got[0].feasible);
  ASSERT_EQ(got[0].constraints.size(), 2u);
  EXPECT_TRUE(std::isnan(got[0].constraints[1]));
  EXPECT_EQ(got[0].merit, 0.75);
  EXPECT_TRUE(got[1].nominal.moves.empty());
  // The loop figures of a tuning with loop metrics travel too, and their absence.
  ASSERT_TRUE(got[0].nominal_loop.has_value());
  EXPECT_EQ(got[0].nominal_loop->gain_margin_db, 6.5);
  EXPECT_EQ(got[0].nominal_loop->phase_margin_deg, 47.0);
  EXPECT_EQ(got[0].nominal_loop->disk_margin, 0.8);
  EXPECT_EQ(got[0].nominal_loop->peak_sensitivity, 1.6);
  EXPECT_EQ(got[0].nominal_loop->peak_complementary, 1.2);
  EXPECT_TRUE(std::isnan(got[0].nominal_loop->bandwidth_hz));
  EXPECT_FALSE(got[1].nominal_loop.has_value());
}

TEST(EvaluationCodec, BytesCutShortOrToSpareAreRefused) {
  const std::string bytes = pack_evaluations({evaluation()});
  for (const std::size_t cut : {std::size_t{0}, std::size_t{7}, bytes.size() / 2, bytes.size() - 1}) {
    EXPECT_THROW((void)unpack_evaluations(bytes.substr(0, cut)), std::runtime_error) << cut;
  }
  EXPECT_THROW((void)unpack_evaluations(bytes + "x"), std::runtime_error);
  // A count that claims more than the bytes could hold is refused before anything is sized.
  std::string huge = bytes;
  huge[7] = '\x7f';
  EXPECT_THROW((void)unpack_evaluations(huge), std::runtime_error);
  const std::vector<std::string> parts{bytes, "", "abc"};
  EXPECT_EQ(unpack_strings(pack_strings(parts)), parts);
}

}  // namespace
}  // namespace ehs::tune
