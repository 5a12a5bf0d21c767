// The log reader: what it accepts, and every refusal naming its line and column.
#include "ehs/fit/measured_log.hpp"

#include <algorithm>
#include <string>

#include <fmt/format.h>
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
  EXPECT_NE(error_of(good_log(120, "t,cmd,y")).find("log.csv:1:1: the header has no spool signal: no column "
                                                    "\"u_sat\" (u_sat, the spool position the valve got), \"x_v\""),
            std::string::npos);
  EXPECT_NE(error_of(good_log(120, "t,u_sat,pos")).find("log.csv:1:1: the header has no column \"y\""),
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
  // The initial state alone once aborted the process in a Ceres CHECK (an empty block).
  EXPECT_THROW((void)parse_estimate_keys("initial_state.y_m", prior), std::invalid_argument);
  EXPECT_THROW((void)parse_estimate_keys("initial_state.y_m,initial_state.p_L_pa", prior), std::invalid_argument);
  // A key outside eqs. (1)-(2) says so, not "the spool limits".
  try {
    (void)parse_estimate_keys("plant.stroke_m", prior);
    ADD_FAILURE() << "plant.stroke_m accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).find("spool limits"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not enter the model"), std::string::npos) << e.what();
  }
}

// The channels a rig logs: the command u (in % of the spool limit) saturated to give u_sat,
// a measured spool x_v clamped within the sensor's tolerance, the two chamber pressures whose
// difference is p_L; a measured spool, where logged, is the input whatever else is.
TEST(MeasuredLog, ARigsChannelsGiveTheSpoolAndTheLoadPressure) {
  const SpoolLimits spool;  // ±7.9 mm
  LogColumns c;
  c.apply("u=cmd:%,p_A=pA:bar,p_B=pB:bar");
  std::string text = "t,cmd,y,pA,pB\n";
  for (int i = 0; i < 100; ++i) text += std::to_string(1e-3 * i) + (i % 2 ? ",150," : ",-50,") + "0.01,30,10\n";
  const MeasuredLog log = parse_log(text, "rig.csv", c, spool);
  EXPECT_EQ(log.spool_from, kU);
  EXPECT_EQ(log.spool_column(), "cmd");
  EXPECT_DOUBLE_EQ(log.u_m[1], 1.5 * 7.9e-3);      // the command as logged: 150 % of u_u
  EXPECT_DOUBLE_EQ(log.u_sat_m[1], 7.9e-3);        // sat(u) of eq. (2)
  EXPECT_DOUBLE_EQ(log.u_sat_m[0], -0.5 * 7.9e-3);
  EXPECT_TRUE(log.p_L_from_chambers);
  EXPECT_DOUBLE_EQ(log.p_A_pa[0], 30e5);
  EXPECT_DOUBLE_EQ(log.p_L_pa[0], 20e5);           // 30 bar − 10 bar
  // A measured spool: 2 % of the span past u_u is a sensor's offset (clamped); 10 % is refused.
  const double span = 2 * 7.9e-3;
  const auto x_v_log = [&](double last) {
    std::string t = "t,x_v,y\n";
    for (int i = 0; i < 100; ++i) t += fmt::format("{},{},0.01\n", 1e-3 * i, i == 99 ? last : 1e-3);
    return t;
  };
  const MeasuredLog xv = parse_log(x_v_log(7.9e-3 + 0.02 * span), "xv.csv", {}, spool);
  EXPECT_EQ(xv.spool_from, kXv);
  EXPECT_DOUBLE_EQ(xv.x_v_m[99], 7.9e-3 + 0.02 * span);
  EXPECT_DOUBLE_EQ(xv.u_sat_m[99], 7.9e-3);
  EXPECT_NE(error_of(x_v_log(7.9e-3 + 0.1 * span)).find("log.csv:101:"), std::string::npos);
  EXPECT_NE(error_of(x_v_log(7.9e-3 + 0.1 * span)).find("by more than 5 % of their span"), std::string::npos);
  // A measured spool first, then u_sat, then the command.
  std::string all = "t,u_sat,x_v,u,y\n";
  for (int i = 0; i < 100; ++i) all += fmt::format("{},0.001,0.002,0.02,0.01\n", 1e-3 * i);
  const MeasuredLog first = parse_log(all, "all.csv", {}, spool);
  EXPECT_EQ(first.spool_from, kXv);
  EXPECT_DOUBLE_EQ(first.u_sat_m[0], 0.002);
  LogColumns no_x_v;
  no_x_v.apply("x_v=absent");
  const MeasuredLog second = parse_log(all, "all.csv", no_x_v, spool);
  EXPECT_EQ(second.spool_from, kUSat);
  EXPECT_DOUBLE_EQ(second.u_sat_m[0], 0.001);
  // p_L logged beside the chambers is the one used.
  std::string both = "t,u_sat,y,p_L,p_A,p_B\n";
  for (int i = 0; i < 100; ++i) both += fmt::format("{},{},0.01,1e5,3e6,1e6\n", 1e-3 * i, i % 2 ? 1e-3 : -1e-3);
  const MeasuredLog pl = parse_log(both, "both.csv", {}, spool);
  EXPECT_FALSE(pl.p_L_from_chambers);
  EXPECT_DOUBLE_EQ(pl.p_L_pa[0], 1e5);
}

// A chamber's pressure beyond the supply, or below a vacuum, is refused with its line.
TEST(MeasuredLog, AChamberPressureBeyondTheSupplyIsRefused) {
  std::string text = "t,u_sat,y,p_A,p_B\n";
  for (int i = 0; i < 100; ++i) {
    text += fmt::format("{},{},{},{},1e6\n", 1e-3 * i, i % 2 ? 1e-3 : -1e-3, 0.01 + 1e-6 * i, i == 50 ? 4.5e6 : 2e6);
  }
  const MeasuredLog log = parse_log(text, "chambers.csv", {}, SpoolLimits{});
  try {
    check_log_against_plant(log, 0.058, 4e6);
    ADD_FAILURE() << "p_A = 45 bar on a 40 bar supply was accepted";
  } catch (const LogError& e) {
    EXPECT_EQ(e.line(), 52u);
    EXPECT_NE(std::string(e.what()).find("p_A = 4.5e+06 Pa lies outside [−1 bar, p_s + 10 %]"), std::string::npos)
        << e.what();
  }
}

// A spreadsheet's UTF-8 byte-order mark before the header is not part of the name "t".
TEST(MeasuredLog, ByteOrderMarkIsIgnored) {
  const MeasuredLog log = parse_log("\xEF\xBB\xBF" + good_log(), "bom.csv", {}, {});
  EXPECT_EQ(log.rows(), 120u);
}

// Units per column: each cell becomes SI as it is read.
TEST(MeasuredLog, ColumnsCarryUnits) {
  LogColumns c;
  c.apply("t=time:ms,y=pos:mm,p_L=:bar,u_sat=spool:%");
  EXPECT_EQ(c.p_L, "p_L");  // ":bar" alone keeps the name
  EXPECT_EQ(c.text(), "t=time:ms,u_sat=spool:%,y=pos:mm,p_L=p_L:bar,y_dot=y_dot:m/s,u=u:m,p_A=p_A:Pa,p_B=p_B:Pa,"
                      "x_v=x_v:m");
  std::string text = "time,spool,pos,p_L\n";
  for (int i = 0; i < 100; ++i) text += std::to_string(i) + ",-50,12.5,2.5\n";
  text += "100,50,12.5,2.5\n";
  SpoolLimits spool;  // ±7.9 mm
  const MeasuredLog log = parse_log(text, "units.csv", c, spool);
  EXPECT_DOUBLE_EQ(log.t_s[7], 7e-3);
  EXPECT_DOUBLE_EQ(log.y_m[0], 12.5e-3);
  EXPECT_DOUBLE_EQ(log.p_L_pa[0], 2.5e5);
  EXPECT_DOUBLE_EQ(log.u_sat_m[0], -0.5 * 7.9e-3);  // 50 % of the lower limit's 7.9 mm
  EXPECT_DOUBLE_EQ(log.u_sat_m[100], 0.5 * 7.9e-3);
  // 120 % of the spool limit is beyond it.
  LogColumns pc;
  pc.apply("u_sat=:%");
  std::string over = "t,u_sat,y\n";
  for (int i = 0; i < 100; ++i) over += std::to_string(i) + (i == 50 ? ",120" : ",10") + ",0.01\n";
  EXPECT_NE(error_of(over, pc).find("log.csv:52:"), std::string::npos) << error_of(over, pc);
  EXPECT_THROW(c.apply("y=pos:furlong"), std::invalid_argument);
  EXPECT_THROW(c.apply("t=time:mm"), std::invalid_argument);  // a length is not a time
}

// What a log of the plant cannot hold: each refusal names the line and, where the numbers fit
// one, the unit slip.
TEST(MeasuredLog, PlantChecksNameTheLineAndTheUnitSlip) {
  const Scenario prior = paper_scenario();  // stroke 58 mm, p_s = 40 bar
  const double stroke = prior.plant.stroke_m;
  const double p_s = prior.plant.supply_pressure_pa;
  // A log of 0 … 40 mm with p_L up to 30 bar (t, u_sat, y, p_L), rows 1 ms apart.
  const auto make = [](double y_scale, double y_offset, double p_scale, double dt) {
    MeasuredLog log;
    log.file = "rig.csv";
    for (int i = 0; i < 200; ++i) {
      log.t_s.push_back(dt * i);
      log.u_sat_m.push_back(i % 2 == 0 ? 1e-3 : -1e-3);
      log.y_m.push_back(y_offset + y_scale * 0.040 * i / 199.0);
      log.p_L_pa.push_back(p_scale * 30e5 * (i % 3 - 1));
      log.lines.push_back(static_cast<std::size_t>(i) + 2);
    }
    return log;
  };
  // As the command line shows it; what() is Python's (the hints say columns="..." there).
  const auto message = [&](const MeasuredLog& log) -> std::string {
    try {
      check_log_against_plant(log, stroke, p_s);
    } catch (const LogError& e) {
      return e.shown(FrontEnd::command_line);
    }
    return "";
  };
  const auto python_message = [&](const MeasuredLog& log) -> std::string {
    try {
      check_log_against_plant(log, stroke, p_s);
    } catch (const LogError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(make(1.0, 0.0, 1.0, 1e-3)), "");
  // y in millimetres: row i holds 0.040e3·i/199 = 0.201 i "m", so row 1 (line 3) is the first
  // beyond 110 % of 58 mm; read in mm every value fits.
  const std::string mm = message(make(1e3, 0.0, 1.0, 1e-3));
  EXPECT_NE(mm.find("rig.csv:3:1: y = 0.201005 m lies outside the stroke"), std::string::npos) << mm;
  EXPECT_NE(mm.find("y looks like millimetres: --columns y=y:mm"), std::string::npos) << mm;
  const std::string mm_python = python_message(make(1e3, 0.0, 1.0, 1e-3));
  EXPECT_NE(mm_python.find("y looks like millimetres: columns=\"y=y:mm\""), std::string::npos) << mm_python;
  EXPECT_EQ(mm_python.find("--columns"), std::string::npos) << mm_python;
  // An offset of 5 m is no unit slip: read in mm it would leave 0.04 µm of travel.
  const std::string off = message(make(1e-3, 5.0, 1.0, 1e-3));
  EXPECT_NE(off.find("rig.csv:2:1: y = 5 m lies outside"), std::string::npos) << off;
  EXPECT_EQ(off.find("looks like"), std::string::npos) << off;
  // p_L beyond 1.1 p_s at row 0 (line 2), where i % 3 − 1 = −1: −30 bar × 1.5 = −45 bar < −44.
  EXPECT_NE(message(make(1.0, 0.0, 1.5, 1e-3)).find("rig.csv:2:1: p_L = -4.5e+06 Pa is beyond the supply pressure"),
            std::string::npos)
      << message(make(1.0, 0.0, 1.5, 1e-3));
  EXPECT_EQ(message(make(1.0, 0.0, 1.4, 1e-3)), "");  // 42 bar: within 10 % of p_s
  // t scaled by 1e-9: rows 1e-12 s apart.
  EXPECT_NE(message(make(1.0, 0.0, 1.0, 1e-12)).find("rows are 1e-12 s apart"), std::string::npos);
  // Nothing excites it, or nothing moves.
  MeasuredLog still = make(1.0, 0.0, 1.0, 1e-3);
  std::fill(still.u_sat_m.begin(), still.u_sat_m.end(), 0.0);
  EXPECT_NE(message(still).find("u_sat is 0 m at every row"), std::string::npos) << message(still);
  still = make(0.0, 0.01, 1.0, 1e-3);
  EXPECT_NE(message(still).find("y is 0.01 m at every row"), std::string::npos) << message(still);
  // ẏ in mm/s.
  MeasuredLog fast = make(1.0, 0.0, 1.0, 1e-3);
  fast.y_dot_m_s.assign(fast.rows(), 0.0);
  fast.y_dot_m_s[10] = 250.0;
  EXPECT_NE(message(fast).find("rig.csv:12:1: y_dot = 250 m/s"), std::string::npos) << message(fast);
  EXPECT_NE(message(fast).find("--columns y_dot=y_dot:mm/s"), std::string::npos) << message(fast);
  // t in ms reads as rows 1 s apart: the hint a segment's refusal carries.
  EXPECT_NE(time_unit_hint(make(1.0, 0.0, 1.0, 1.0))
                .shown(FrontEnd::command_line)
                .find("t looks like milliseconds: --columns t=t:ms"),
            std::string::npos);
  EXPECT_NE(time_unit_hint(make(1.0, 0.0, 1.0, 1.0)).shown(FrontEnd::python).find("columns=\"t=t:ms\""),
            std::string::npos);
  EXPECT_TRUE(time_unit_hint(make(1.0, 0.0, 1.0, 1e-3)).empty());
}

}  // namespace
}  // namespace ehs::fit
