#include "ehs/core/sim/sim_config.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "ehs/core/sim/scenario.hpp"

namespace ehs {
namespace {

TEST(SimConfig, PaperDefaultsGiveIntegerCounts) {
  const SimConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.num_steps(), 4'000'000u);  // 40 s / 1e-5 s
  EXPECT_EQ(c.output_stride(), 100u);    // 1e-3 s / 1e-5 s
  EXPECT_EQ(c.substeps(), 10u);         // T_s = 1e-4 s
}

TEST(SimConfig, IntegerRatio) {
  EXPECT_EQ(integer_ratio(1e-3, 1e-5), 100u);
  EXPECT_EQ(integer_ratio(40.0, 5e-6), 8'000'000u);
  EXPECT_EQ(integer_ratio(1.5e-5, 1e-5), 0u);
  EXPECT_EQ(integer_ratio(1e-6, 1e-5), 0u);
  EXPECT_EQ(integer_ratio(1.0, 0.0), 0u);
  // regression: with a tolerance relative to the count, any long horizon passed
  // (40.000004 s / 1e-5 s = 4000000.4 steps must be rejected)
  EXPECT_EQ(integer_ratio(40.000004, 1e-5), 0u);
  EXPECT_EQ(integer_ratio(400.0, 1e-6), 400'000'000u);
}

TEST(SimConfig, RejectsInconsistentSteps) {
  SimConfig c;
  c.output_interval_s = 1.5e-5;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.output_interval_s = 1.5e-05"), std::string::npos) << e.what();
  }
  SimConfig d;
  d.dt_s = -1.0;
  EXPECT_THROW(d.validate(), std::invalid_argument);
  SimConfig s;
  s.mode = SimMode::sampled;
  s.sample_time_s = 2.5e-5;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s.mode = SimMode::continuous;  // T_s is ignored in continuous mode
  EXPECT_NO_THROW(s.validate());
}

TEST(SimConfig, ParsesModes) {
  EXPECT_EQ(parse_sim_mode("sampled"), SimMode::sampled);
  EXPECT_EQ(to_string(SimMode::continuous), "continuous");
  EXPECT_THROW((void)parse_sim_mode("discrete"), std::invalid_argument);
}

TEST(Scenario, PaperScenarioIsValidAndWindowsAreChecked) {
  Scenario s = paper_scenario(true);
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.name, "proposed");
  EXPECT_TRUE(s.config<RobustNnConfig>().nn_enabled);
  EXPECT_FALSE(paper_scenario(false).config<RobustNnConfig>().nn_enabled);
  ASSERT_EQ(s.windows.size(), 1u);
  EXPECT_EQ(s.windows[0].t0_s, 22.0);
  s.windows.push_back({30.0, 41.0});
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s.windows.back() = {3.0, 2.0};
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace ehs
