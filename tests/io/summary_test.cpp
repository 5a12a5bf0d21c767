#include "ehs/io/summary.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace ehs::io {
namespace {

TEST(Summary, FollowsTheOutputContract) {
  CaseSummary c;
  c.name = "proposed";
  c.controller = "robust_nn_backstepping";
  c.scenario = paper_scenario(true);
  c.timeseries = "timeseries.csv";
  MetricsAccumulator acc(c.scenario.windows);
  acc.add(22.0, 1e-3, false);
  acc.add(22.5, -2e-3, true);
  acc.add(23.0, 0.0, false);
  c.outcome.metrics = acc.result();
  const auto j = nlohmann::json::parse(summary_json({c}));
  ASSERT_EQ(j["cases"].size(), 1u);
  const auto& jc = j["cases"][0];
  EXPECT_EQ(jc["name"], "proposed");
  EXPECT_EQ(jc["controller"], "robust_nn_backstepping");
  EXPECT_EQ(jc["status"], "ok");
  EXPECT_EQ(j["status"], "ok");
  const auto& m = jc["metrics"];
  EXPECT_DOUBLE_EQ(m["max_abs_error_m"].get<double>(), 2e-3);
  // IAE by trapezoid: 0.5·0.5·(1e-3 + 2e-3) + 0.5·0.5·(2e-3 + 0) = 7.5e-4 + 5e-4 = 1.25e-3
  EXPECT_NEAR(m["iae_m_s"].get<double>(), 1.25e-3, 1e-15);
  // saturated at the middle sample only: 0.5·(0.5·1 + 0.5·1) = 0.5 s of 1 s
  EXPECT_NEAR(m["saturation_time_fraction"].get<double>(), 0.5, 1e-15);
  EXPECT_TRUE(m.contains("rms_error_m"));
  ASSERT_EQ(m["windows"].size(), 1u);
  EXPECT_EQ(m["windows"][0]["t0"], 22.0);
  EXPECT_EQ(m["windows"][0]["t1"], 23.0);
  EXPECT_DOUBLE_EQ(m["windows"][0]["max_abs_error_m"].get<double>(), 2e-3);
  // The resolved scenario travels with the result; no projection is written as null.
  EXPECT_EQ(jc["scenario"]["controller"]["k_r"], 8e7);
  EXPECT_TRUE(jc["scenario"]["controller"]["weight_bound"].is_null());
  EXPECT_EQ(jc["scenario"]["valve"]["law"], "signed");
  EXPECT_EQ(jc["scenario"]["metrics"]["windows_s"][0][1], 23.0);
}

TEST(Summary, DivergedCaseIsMarked) {
  CaseSummary c;
  c.name = std::string("x");  // not = "x": GCC 12 warns falsely on that inlined copy (-Wrestrict)
  c.controller = "robust_nn_backstepping";
  c.outcome.sim.status = SimStatus::diverged;
  c.outcome.sim.t_end_s = 1.25;
  const auto j = nlohmann::json::parse(summary_json({c}));
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_EQ(j["cases"][0]["diverged_at_s"], 1.25);
}

}  // namespace
}  // namespace ehs::io
