// The log reader: what it accepts, and every refusal naming its line and column.
#include "ehs/fit/measured_log.hpp"

#include <string>

#include <gtest/gtest.h>

#include "ehs/fit/fit_parameters.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs::fit {
namespace {

// A header and `rows` rows of a slow ramp: t, u_sat, y, p_L.
std::string good_log(std::size_t rows = 120, const std::string& header = "t,u_sat,y,p_L") {
  std::string s = header + "\n";
  for (std::size_t i = 0; i < rows; ++i) {
    s += std::to_string(1e-3 * static_cast<double>(i)) + ",0.001," + std::to_string(1e-6 * static_cast<double>(i)) +
         ",1000\n";
  }
  return s;
}

// The error's "file:line:column: text", or "" when the log is accepted.
std::string error_of(const std::string& text, const LogColumns& c = {}) {
  try {
    (void)parse_log(text, "log.csv", c, SpoolLimits{});
  } catch (const LogError& e) {
    return e.what();
  }
  return "";
}

TEST(MeasuredLog, ReadsTheSignalsAndIgnoresOtherColumns) {
  const MeasuredLog log = parse_log(good_log(120, "t,u_sat,y,p_L"), "log.csv", {}, {});
  EXPECT_EQ(log.rows(), 120u);
  EXPECT_TRUE(log.has_p_L());
  EXPECT_FALSE(log.has_y_dot());
  EXPECT_EQ(log.lines.front(), 2u);
  EXPECT_DOUBLE_EQ(log.y_m[10], 1e-5);
  // ehsctl run's timeseries.csv: t,y,y_d,e,u,u_sat,p_L,... reads with the default names.
  std::string ts = "t,y,y_d,e,u,u_sat,p_L\r\n";
  for (int i = 0; i < 100; ++i) ts += std::to_string(i) + ",0,0,0,0.02,0.0079,0\r\n";
  EXPECT_EQ(parse_log(ts, "ts.csv", {}, {}).rows(), 100u);
}

TEST(MeasuredLog, ColumnsAreRenamed) {
  LogColumns c;
  c.apply("t=time, y=pos_m,u_sat=spool");
  const MeasuredLog log = parse_log(good_log(100, "time,spool,pos_m,pressure"), "log.csv", c, {});
  EXPECT_EQ(log.rows(), 100u);
  EXPECT_FALSE(log.has_p_L());
  EXPECT_THROW(c.apply("x=foo"), std::invalid_argument);
  EXPECT_THROW(c.apply("t"), std::invalid_argument);
}

TEST(MeasuredLog, EveryRefusalNamesTheLineAndColumn) {
  EXPECT_EQ(error_of(""), "log.csv: holds no header and no rows; a log is a header row, then rows of t, u_sat, y");
  EXPECT_NE(error_of("0,0.001,0\n" + good_log()).find("log.csv:1:1: the first line is data"), std::string::npos);
  EXPECT_NE(error_of(good_log(120, "t,u,y")).find("log.csv:1:1: the header has no column \"u_sat\""),
            std::string::npos);
  std::string text = good_log();
  // Line 6 is the fifth row: "0.004000,0.001,0.000004,1000".
  auto replace_line = [](std::string s, std::size_t line, const std::string& with) {
    std::size_t pos = 0;
    for (std::size_t l = 1; l < line; ++l) pos = s.find('\n', pos) + 1;
    return s.replace(pos, s.find('\n', pos) - pos, with);
  };
  EXPECT_NE(error_of(replace_line(text, 6, "0.004,0.001,abc,1000")).find("log.csv:6:13: y = \"abc\" (column 3)"),
            std::string::npos)
      << error_of(replace_line(text, 6, "0.004,0.001,abc,1000"));
  EXPECT_NE(error_of(replace_line(text, 6, "0.004,0.001,nan,1000")).find("log.csv:6:13: y = nan (column 3) must be "
                                                                         "a finite number"),
            std::string::npos);
  EXPECT_NE(error_of(replace_line(text, 6, "0.001,0.001,0,1000")).find("log.csv:6:1: t = 0.001 is not after"),
            std::string::npos);
  EXPECT_NE(error_of(replace_line(text, 6, "0.004,0.02,0,1000")).find("log.csv:6:7: u_sat = 0.02 m lies beyond"),
            std::string::npos);
  EXPECT_NE(error_of(replace_line(text, 6, "0.004,0.001,0")).find("log.csv:6:14: the row has 3 cells"),
            std::string::npos);
  EXPECT_NE(error_of(good_log(99)).find("log.csv:100:1: holds 99 rows of data; identification needs at least 100"),
            std::string::npos);
}

TEST(MeasuredLog, EstimateKeysAreCheckedAgainstThePlant) {
  const Scenario prior = paper_scenario();
  EXPECT_EQ(parse_estimate_keys(kDefaultEstimateKeys, prior).size(), 5u);
  EXPECT_THROW((void)parse_estimate_keys("", prior), std::invalid_argument);
  EXPECT_THROW((void)parse_estimate_keys("controller.k_e", prior), std::invalid_argument);
  EXPECT_THROW((void)parse_estimate_keys("plant.mass", prior), std::invalid_argument);
  EXPECT_THROW((void)parse_estimate_keys("valve.spool_upper_m", prior), std::invalid_argument);
  EXPECT_THROW((void)parse_estimate_keys("plant.mass_kg,plant.mass_kg", prior), std::invalid_argument);
  const auto p = parse_estimate_keys("plant.load_force_n,valve.discharge_coeff,initial_state.y_m", prior);
  EXPECT_EQ(p[0].transform, Transform::linear);
  EXPECT_EQ(p[1].transform, Transform::log);
  EXPECT_TRUE(p[2].initial_state);
}

}  // namespace
}  // namespace ehs::fit
