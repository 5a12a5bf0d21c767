// A result table's cells as CSV (io/table.hpp): what sweep.csv's lines are made of. Expected
// texts written by hand from the rules in the header.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "ehs/io/table.hpp"

namespace {

using ehs::io::TableCell;
using ehs::io::TableRow;

TEST(Table, EachKindOfCellHasItsCsvText) {
  const TableRow row{std::string("pid"), 0.1, std::uint64_t{12}, TableCell(), 2.0, std::nan(""), 1e-300};
  // Shortest round-trip numbers (0.1, not 0.1000000000000000055511), "2" for 2.0, nan kept as
  // text, an empty cell between two commas.
  EXPECT_EQ(ehs::io::csv_line(row), "pid,0.1,12,,2,nan,1e-300\n");
  EXPECT_EQ(ehs::io::csv_line({}), "\n");
}

TEST(Table, TextsWithACommaAQuoteOrANewlineAreQuoted) {
  EXPECT_EQ(ehs::io::csv_field("[[1.0, 2.0]]"), "\"[[1.0, 2.0]]\"");
  EXPECT_EQ(ehs::io::csv_field("\"pid\""), "\"\"\"pid\"\"\"");
  EXPECT_EQ(ehs::io::csv_field("a\nb"), "\"a\nb\"");
  EXPECT_EQ(ehs::io::csv_field("plain"), "plain");
  EXPECT_EQ(ehs::io::csv_header({"plant.mass_kg", "a,b", "case"}), "plant.mass_kg,\"a,b\",case\n");
}

}  // namespace
