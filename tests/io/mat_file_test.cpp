// MAT-file tables: every column of the CSV comes back from the MAT file under its name, numbers
// bit for bit, text as a cell array of strings (read back with matio's reader).
#include "ehs/io/mat_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <matio.h>

namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ehs_mat_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(MatFile, ColumnsComeBackUnderTheirNames) {
  const fs::path d = temp_dir("columns");
  std::ofstream(d / "t.csv") << "t,y,u_sat,controller,2nd col\n0,0.0034999999999999996,inf,pid,1\n"
                                "0.001,2.2186942707367584e-06,-0.0079,robust_nn_backstepping,2\n";
  ehs::io::write_mat_from_csv(d / "t.csv", d / "t.mat");
  mat_t* m = Mat_Open((d / "t.mat").c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(Mat_GetVersion(m), MAT_FT_MAT5);
  matvar_t* y = Mat_VarRead(m, "y");
  ASSERT_NE(y, nullptr);
  ASSERT_EQ(y->class_type, MAT_C_DOUBLE);
  ASSERT_EQ(y->dims[0], 2U);
  ASSERT_EQ(y->dims[1], 1U);
  const auto* yv = static_cast<const double*>(y->data);
  EXPECT_EQ(yv[0], 0.0034999999999999996);  // the shortest round-trip text is exact
  EXPECT_EQ(yv[1], 2.2186942707367584e-06);
  Mat_VarFree(y);
  matvar_t* u = Mat_VarRead(m, "u_sat");
  ASSERT_NE(u, nullptr);
  EXPECT_TRUE(std::isinf(static_cast<const double*>(u->data)[0]));
  Mat_VarFree(u);
  matvar_t* c = Mat_VarRead(m, "controller");
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(c->class_type, MAT_C_CELL);
  matvar_t* second = Mat_VarGetCell(c, 1);
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(std::string(static_cast<const char*>(second->data), second->dims[1]), "robust_nn_backstepping");
  Mat_VarFree(c);
  // "2nd col" is no MATLAB identifier: a letter first, '_' for the space.
  matvar_t* odd = Mat_VarRead(m, "c4_2nd_col");
  ASSERT_NE(odd, nullptr);
  EXPECT_EQ(static_cast<const double*>(odd->data)[1], 2.0);
  Mat_VarFree(odd);
  Mat_Close(m);
}

TEST(MatFile, FormatMatReplacesEveryCsvAndBothKeepsThem) {
  const fs::path d = temp_dir("format");
  fs::create_directories(d / "case");
  std::ofstream(d / "case" / "timeseries.csv") << "t,y\n0,1\n";
  std::ofstream(d / "table.csv") << "a\n1\n";
  ehs::io::apply_table_format(d, ehs::io::TableFormat::both);
  EXPECT_TRUE(fs::exists(d / "case" / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(d / "case" / "timeseries.mat"));
  ehs::io::apply_table_format(d, ehs::io::TableFormat::mat);
  EXPECT_FALSE(fs::exists(d / "case" / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(d / "table.csv"));
  EXPECT_TRUE(fs::exists(d / "table.mat"));
  EXPECT_EQ(ehs::io::table_file("timeseries", ehs::io::TableFormat::mat), "timeseries.mat");
  EXPECT_EQ(ehs::io::table_file("timeseries", ehs::io::TableFormat::both), "timeseries.csv");
  EXPECT_THROW((void)ehs::io::parse_table_format("xlsx"), std::invalid_argument);
}

}  // namespace
