#include "ehs/io/csv_writer.hpp"

#include <sys/resource.h>

#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "temp_dir.hpp"

namespace ehs::io {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

Sample sample_at(double t) {
  Sample s;
  s.t_s = t;
  s.x = {0.001, 0.002, 12345.5};
  s.ref.y_m = 0.0035;
  s.signals.e_m = 0.0025;
  s.signals.u_m = 0.01;
  s.u_sat_m = 0.0079;
  s.signals.p_Ld_pa = 2.5e5;
  s.signals.z_pa = -1e5;
  s.signals.r_m_s = 1e-3;
  s.signals.w_hat = -5.25;
  return s;
}

// The paper's plant's header, written out: the contract's eleven first, the extras after, as
// the output contract has them (a new column of the table must come after these).
constexpr std::string_view kPaperHeader = "t,y,y_d,e,u,u_sat,p_L,p_Ld,z,r,w_hat,y_dot,sigma,delta_hat,theta_z0";

TEST(TimeseriesCsv, HeaderHasTheContractColumnsFirst) {
  std::string header;
  for (const auto name : timeseries_columns({})) header.append(header.empty() ? "" : ",").append(name);
  EXPECT_EQ(header, kPaperHeader);
  RigColumns rig;
  rig.spool = rig.chambers = true;
  EXPECT_EQ(timeseries_columns(rig).size(), 18u);
  EXPECT_EQ(timeseries_columns(rig).back(), "p_B");
}

// Every column of the table (sim/timeseries_columns.hpp) is written, by its name and its
// getter, in CSV and npy alike; each getter reads its own field (the expected values are the
// fields set by hand, one distinct number each).
TEST(TimeseriesColumns, EveryColumnOfTheTableIsWrittenWithItsOwnField) {
  Sample s;
  s.t_s = 1.0;
  s.x = {2.0, 12.0, 7.0};
  s.ref.y_m = 3.0;
  s.signals.e_m = 4.0;
  s.signals.u_m = 5.0;
  s.u_sat_m = 6.0;
  s.signals.p_Ld_pa = 8.0;
  s.signals.z_pa = 9.0;
  s.signals.r_m_s = 10.0;
  s.signals.w_hat = 11.0;
  s.signals.sigma = 13.0;
  s.signals.delta_hat = 14.0;
  s.signals.theta_z0 = 15.0;
  s.rig.x_v_m = 16.0;
  s.rig.p_A_pa = 17.0;
  s.rig.p_B_pa = 18.0;
  s.signals.own = {19.0, 20.0, 21.0, 22.0};  // the PID's own signals (pid.hpp's kSignals)
  const std::vector<std::pair<std::string_view, double>> expected{
      {"t", 1},      {"y", 2},      {"y_d", 3},      {"e", 4},          {"u", 5},         {"u_sat", 6},
      {"p_L", 7},    {"p_Ld", 8},   {"z", 9},        {"r", 10},         {"w_hat", 11},    {"y_dot", 12},
      {"sigma", 13}, {"delta_hat", 14}, {"theta_z0", 15}, {"x_v", 16}, {"p_A", 17}, {"p_B", 18},
      {"pid_p", 19}, {"pid_i", 20}, {"pid_d", 21}, {"pid_ff", 22}};
  // The PID's own signals stand for every law's: each law's are read from ControlSignals::own
  // in its kSignals' order (ALawsOwnSignalsAreReadFromItsOwnFields below).
  std::size_t other_laws_signals = 0;
  for (const ControllerType law : kAllControllers) {
    if (law.name() != "pid") other_laws_signals += law.info().signals.size();
  }
  ASSERT_EQ(kNumTimeseriesColumns, expected.size() + other_laws_signals)
      << "a column was added: give it a field above";
  RigColumns rig;
  rig.spool = rig.chambers = true;
  rig.law = parse_controller_type("pid").index();
  const testing::TempDir tmp;
  {
    TimeseriesCsvWriter w(tmp.path() / "all.csv", rig);
    w(s);
    w.commit();
  }
  const auto ls = lines(tmp.path() / "all.csv");
  ASSERT_EQ(ls.size(), 2u);
  std::string header, row;
  for (const auto& [name, value] : expected) {
    header.append(header.empty() ? "" : ",").append(name);
    row.append(row.empty() ? "" : ",").append(fmt::format("{}", value));
  }
  EXPECT_EQ(ls[0], header);
  EXPECT_EQ(ls[1], row);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(select_columns(expected[i].first, rig), std::vector<std::size_t>{i}) << expected[i].first;
    EXPECT_EQ(gnuplot_column(expected[i].first), static_cast<int>(i) + 1);
  }
  {
    TimeseriesCsvWriter w(tmp.path() / "all.npy", rig, {}, TimeseriesEncoding::npy);
    w(s);
    w.commit();
  }
  std::string bytes(fs::file_size(tmp.path() / "all.npy"), '\0');
  std::ifstream(tmp.path() / "all.npy", std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  for (const auto& [name, value] : expected) {
    EXPECT_NE(bytes.find("('" + std::string(name) + "', '<f8')"), std::string::npos) << name;
  }
}

// A NaN in any column is refused, the rig's among them, and nothing is written.
TEST(TimeseriesColumns, ANonFiniteValueInAnyColumnIsRefused) {
  const std::vector<std::pair<std::string_view, void (*)(Sample&)>> poison{
      {"t", [](Sample& s) { s.t_s = NAN; }},
      {"y", [](Sample& s) { s.x.y_m = NAN; }},
      {"y_d", [](Sample& s) { s.ref.y_m = NAN; }},
      {"e", [](Sample& s) { s.signals.e_m = NAN; }},
      {"u", [](Sample& s) { s.signals.u_m = NAN; }},
      {"u_sat", [](Sample& s) { s.u_sat_m = NAN; }},
      {"p_L", [](Sample& s) { s.x.p_L_pa = NAN; }},
      {"p_Ld", [](Sample& s) { s.signals.p_Ld_pa = NAN; }},
      {"z", [](Sample& s) { s.signals.z_pa = NAN; }},
      {"r", [](Sample& s) { s.signals.r_m_s = NAN; }},
      {"w_hat", [](Sample& s) { s.signals.w_hat = NAN; }},
      {"y_dot", [](Sample& s) { s.x.v_m_s = NAN; }},
      {"sigma", [](Sample& s) { s.signals.sigma = NAN; }},
      {"delta_hat", [](Sample& s) { s.signals.delta_hat = NAN; }},
      {"theta_z0", [](Sample& s) { s.signals.theta_z0 = NAN; }},
      {"x_v", [](Sample& s) { s.rig.x_v_m = NAN; }},
      {"p_A", [](Sample& s) { s.rig.p_A_pa = NAN; }},
      {"p_B", [](Sample& s) { s.rig.p_B_pa = NAN; }},
      {"pid_p", [](Sample& s) { s.signals.own[0] = NAN; }},
      {"pid_i", [](Sample& s) { s.signals.own[1] = NAN; }},
      {"pid_d", [](Sample& s) { s.signals.own[2] = NAN; }},
      {"pid_ff", [](Sample& s) { s.signals.own[3] = NAN; }}};
  std::size_t other_laws_signals = 0;
  for (const ControllerType law : kAllControllers) {
    if (law.name() != "pid") other_laws_signals += law.info().signals.size();
  }
  ASSERT_EQ(poison.size() + other_laws_signals, kNumTimeseriesColumns);
  RigColumns rig;
  rig.spool = rig.chambers = true;
  rig.law = parse_controller_type("pid").index();
  const testing::TempDir tmp;
  for (const auto& [name, set_nan] : poison) {
    Sample s = sample_at(0.0);
    set_nan(s);
    {
      TimeseriesCsvWriter w(tmp.path() / "bad.csv", rig);
      EXPECT_THROW(w(s), std::runtime_error) << name;
    }
    EXPECT_FALSE(fs::exists(tmp.path() / "bad.csv")) << name;
  }
}

// A law's own signals are columns of its runs only, after the plant's.
TEST(TimeseriesColumns, ALawsOwnSignalsAreColumnsOfItsRunsAlone) {
  const auto names = [](ControllerType law) {
    RigColumns rig;
    rig.law = law.index();
    std::string header;
    for (const auto name : timeseries_columns(rig)) header.append(header.empty() ? "" : ",").append(name);
    return header;
  };
  EXPECT_EQ(names(parse_controller_type("pid")), std::string(kPaperHeader) + ",pid_p,pid_i,pid_d,pid_ff");
  EXPECT_EQ(names(parse_controller_type("adrc")),
            std::string(kPaperHeader) + ",adrc_feedback,adrc_disturbance,adrc_observer_error");
  EXPECT_EQ(names(parse_controller_type("cf_backstepping")),
            std::string(kPaperHeader) + ",cf_x_vd,cf_x_c,cf_x_v_hat,cf_xi,cf_f_r_hat,cf_f_z_hat");
  for (const ControllerType law : kAllControllers) {
    if (law.info().signals.empty()) {
      EXPECT_EQ(names(law), kPaperHeader) << law.name();
    }
  }
}

// Each law's own columns hold ControlSignals::own in its kSignals' order, whatever law comes
// before it in the registry.
TEST(TimeseriesColumns, ALawsOwnSignalsAreReadFromItsOwnFields) {
  for (const ControllerType law : kAllControllers) {
    const auto signals = law.info().signals;
    if (signals.empty()) continue;
    Sample s = sample_at(0.0);
    for (std::size_t i = 0; i < signals.size(); ++i) s.signals.own[i] = 100.0 + static_cast<double>(i);
    RigColumns rig;
    rig.law = law.index();
    const testing::TempDir tmp;
    {
      TimeseriesCsvWriter w(tmp.path() / "own.csv", rig);
      w(s);
      w.commit();
    }
    const auto ls = lines(tmp.path() / "own.csv");
    ASSERT_EQ(ls.size(), 2u);
    std::string tail_names, tail_values;
    for (std::size_t i = 0; i < signals.size(); ++i) {
      tail_names.append(",").append(signals[i].name);
      tail_values.append(fmt::format(",{}", 100 + i));
    }
    EXPECT_TRUE(ls[0].ends_with(tail_names)) << law.name() << ": " << ls[0];
    EXPECT_TRUE(ls[1].ends_with(tail_values)) << law.name() << ": " << ls[1];
  }
}

TEST(TimeseriesCsv, WritesRowsThatReadBackExactly) {
  const testing::TempDir tmp;
  const fs::path& d = tmp.path();
  {
    TimeseriesCsvWriter w(d / "ts.csv");
    for (int i = 0; i < 5000; ++i) w(sample_at(1e-3 * i));  // crosses the 64 KiB flush
    w.commit();
    EXPECT_EQ(w.rows(), 5000u);
  }
  const auto ls = lines(d / "ts.csv");
  ASSERT_EQ(ls.size(), 5001u);
  EXPECT_EQ(ls[0], kPaperHeader);
  // Shortest round-trip text: 1e-3·3 prints as 0.003 and parses back to the same double.
  EXPECT_EQ(ls[4].substr(0, ls[4].find(',')), "0.003");
  EXPECT_EQ(std::stod(ls[4].substr(0, ls[4].find(','))), 1e-3 * 3);
  EXPECT_NE(ls[1].find(",12345.5,"), std::string::npos);
  EXPECT_NE(ls[1].find(",-5.25,"), std::string::npos);
  std::size_t commas = 0;
  for (char c : ls[1]) commas += c == ',';
  EXPECT_EQ(commas, 14u);
}

// The widest values a double prints as, in every column at once: each row is formatted into
// a fixed stack line first (csv_writer.cpp), which must hold 15 of them with their commas.
// −2.2250738585072014e-308 is 24 characters, the most a shortest round-trip double takes.
TEST(TimeseriesCsv, WidestValuesInEveryColumnReadBackExactly) {
  const testing::TempDir tmp;
  const fs::path& d = tmp.path();
  for (const double v : {-2.2250738585072014e-308, -1.7976931348623157e308, -0.00012345678901234567}) {
    Sample s;
    s.t_s = s.x.y_m = s.ref.y_m = s.signals.e_m = s.signals.u_m = s.u_sat_m = s.x.p_L_pa = v;
    s.signals.p_Ld_pa = s.signals.z_pa = s.signals.r_m_s = s.signals.w_hat = s.x.v_m_s = v;
    s.signals.sigma = s.signals.delta_hat = s.signals.theta_z0 = v;
    {
      TimeseriesCsvWriter w(d / "wide.csv");
      w(s);
      w.commit();
    }
    const auto ls = lines(d / "wide.csv");
    ASSERT_EQ(ls.size(), 2u);
    std::size_t fields = 0, pos = 0;
    for (;;) {
      const std::size_t next = ls[1].find(',', pos);
      EXPECT_EQ(std::stod(ls[1].substr(pos, next - pos)), v) << "field " << fields << " of " << ls[1];
      ++fields;
      if (next == std::string::npos) break;
      pos = next + 1;
    }
    EXPECT_EQ(fields, 15u);
  }
}

TEST(TimeseriesCsv, NonFiniteValueThrowsAndLeavesNoFile) {
  const testing::TempDir tmp;
  const fs::path& d = tmp.path();
  try {
    TimeseriesCsvWriter w(d / "ts.csv");
    w(sample_at(0.0));
    Sample bad = sample_at(1e-3);
    bad.x.p_L_pa = std::nan("");
    w(bad);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("t = 0.001"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(d));
}

// Past the first block the rows are formatted on the writer thread; the file must be the
// same as the calling thread writes it, whatever the number of rows against the block size.
TEST(TimeseriesCsv, RowsPastOneBlockAreTheSameAsWithinOne) {
  const testing::TempDir tmp;
  const fs::path& d = tmp.path();
  const std::size_t block = TimeseriesCsvWriter::kBlockRows;
  for (const std::size_t n : {block - 1, block, block + 1, 4 * block, 9 * block + 17}) {
    {
      TimeseriesCsvWriter w(d / "ts.csv", {}, {3, 0});
      for (std::size_t i = 0; i < n; ++i) {
        Sample s = sample_at(1e-3 * static_cast<double>(i));
        s.signals.e_m = std::sin(0.37 * static_cast<double>(i)) * 1e-3;
        w(s);
      }
      w.commit();
      EXPECT_EQ(w.rows(), n);
    }
    const auto ls = lines(d / "ts.csv");
    ASSERT_EQ(ls.size(), n + 1);
    EXPECT_EQ(ls[0], "e,t");
    for (std::size_t i = 0; i < n; ++i) {
      const double e = std::sin(0.37 * static_cast<double>(i)) * 1e-3;
      ASSERT_EQ(ls[i + 1], fmt::format("{},{}", e, 1e-3 * static_cast<double>(i))) << "row " << i << " of " << n;
    }
  }
}

// Rows come far faster than they format, so the ring fills and the caller formats blocks too;
// the file must still hold every row once, in order. Each row's text is fmt's own, made here.
TEST(TimeseriesCsv, BlocksTheCallerFormatsLandInOrder) {
  const testing::TempDir tmp;
  const fs::path& d = tmp.path();
  const std::size_t n = 64 * TimeseriesCsvWriter::kBlockRows + 123;
  std::size_t by_caller = 0;
  {
    TimeseriesCsvWriter w(d / "ts.csv", {}, {0, 3, 10});
    for (std::size_t i = 0; i < n; ++i) {
      Sample s = sample_at(1e-3 * static_cast<double>(i));
      s.signals.e_m = std::exp(-1e-4 * static_cast<double>(i)) / 3.0;  // 16-17 digits each
      s.signals.w_hat = std::sqrt(static_cast<double>(i) + 0.5);
      w(s);
    }
    w.commit();
    by_caller = w.blocks_formatted_by_caller();
  }
  EXPECT_GT(by_caller, 0u) << "the caller never formatted a block: the test proves nothing of the sharing";
  const auto ls = lines(d / "ts.csv");
  ASSERT_EQ(ls.size(), n + 1);
  EXPECT_EQ(ls[0], "t,e,w_hat");
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 1e-3 * static_cast<double>(i);
    const double e = std::exp(-1e-4 * static_cast<double>(i)) / 3.0;
    const double w_hat = std::sqrt(static_cast<double>(i) + 0.5);
    ASSERT_EQ(ls[i + 1], fmt::format("{},{},{}", t, e, w_hat)) << "row " << i << " of " << n;
  }
}

TEST(TimeseriesCsv, NonFiniteValueWhileTheWriterThreadRunsLeavesNoFile) {
  const testing::TempDir tmp;
  const fs::path& d = tmp.path();
  try {
    TimeseriesCsvWriter w(d / "ts.csv");
    for (std::size_t i = 0; i < 3 * TimeseriesCsvWriter::kBlockRows; ++i) w(sample_at(1e-3 * static_cast<double>(i)));
    Sample bad = sample_at(5.0);
    bad.signals.sigma = std::numeric_limits<double>::infinity();
    w(bad);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite value in"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("t = 5 s; the run is not written"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(d));
}

// A write that fails on the writer thread (here: the file-size limit, EFBIG) reaches the caller
// as the same std::runtime_error, and the file is discarded.
TEST(TimeseriesCsv, WriteFailureOnTheWriterThreadReachesTheCaller) {
  const testing::TempDir tmp;
  const fs::path& d = tmp.path();
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 100 * 1024;
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string what;
  try {
    TimeseriesCsvWriter w(d / "ts.csv");
    for (std::size_t i = 0; i < 20 * TimeseriesCsvWriter::kBlockRows; ++i) w(sample_at(1e-3 * static_cast<double>(i)));
    w.commit();
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(what.find("cannot write"), std::string::npos) << what;
  EXPECT_TRUE(fs::is_empty(d));
}

}  // namespace
}  // namespace ehs::io

namespace ehs::io {
namespace {

// NumPy's format 1.0, read back by hand: the magic "\x93NUMPY", version 1.0, a 2-byte
// little-endian header length, the dict, then the records, starting at a multiple of 64.
TEST(TimeseriesNpy, WritesNumpysFormatWithTheCsvsColumnsAndValues) {
  const testing::TempDir tmp;
  const fs::path& d = tmp.path();
  const std::size_t n = 3 * TimeseriesCsvWriter::kBlockRows + 7;  // through the writer thread
  {
    TimeseriesCsvWriter w(d / "ts.npy", {}, select_columns("t,y,e,w_hat", {}), TimeseriesEncoding::npy);
    for (std::size_t i = 0; i < n; ++i) w(sample_at(1e-3 * static_cast<double>(i)));
    w.commit();
  }
  std::string bytes(fs::file_size(d / "ts.npy"), '\0');
  std::ifstream(d / "ts.npy", std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_GT(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t header_len =
      static_cast<unsigned char>(bytes[8]) + 256u * static_cast<unsigned char>(bytes[9]);
  const std::size_t data = 10 + header_len;
  EXPECT_EQ(data % 64, 0u);
  const std::string dict = bytes.substr(10, header_len);
  EXPECT_EQ(dict.back(), '\n');
  EXPECT_EQ(dict.rfind("{'descr': [('t', '<f8'), ('y', '<f8'), ('e', '<f8'), ('w_hat', '<f8')], "
                       "'fortran_order': False, 'shape': (3079,",
                       0),
            0u)
      << dict;
  // 4 doubles a record: t, y = 0.001, e = 0.0025, w_hat = −5.25 (sample_at).
  ASSERT_EQ(bytes.size(), data + n * 4 * sizeof(double));
  for (std::size_t i : {std::size_t{0}, std::size_t{1500}, n - 1}) {
    double rec[4];
    std::memcpy(rec, bytes.data() + data + i * sizeof rec, sizeof rec);
    EXPECT_EQ(rec[0], 1e-3 * static_cast<double>(i)) << i;
    EXPECT_EQ(rec[1], 0.001);
    EXPECT_EQ(rec[2], 0.0025);
    EXPECT_EQ(rec[3], -5.25);
  }
}

TEST(TimeseriesNpy, ANonFiniteValueWritesNothing) {
  const testing::TempDir tmp;
  {
    TimeseriesCsvWriter w(tmp.path() / "ts.npy", {}, {}, TimeseriesEncoding::npy);
    w(sample_at(0.0));
    Sample bad = sample_at(1e-3);
    bad.signals.w_hat = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(w(bad), std::runtime_error);
  }
  EXPECT_TRUE(fs::is_empty(tmp.path()));
}

}  // namespace
}  // namespace ehs::io
