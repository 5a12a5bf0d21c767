#include "ehs/core/math/small_lu.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace ehs {
namespace {

using Lu4 = SmallLu<4>;

// A x = b with x = (1, −2, 3, −4) chosen first and b = A x worked out by hand; A[0][0] = 0, so
// the first column must be pivoted, and a solver without pivoting divides by zero.
//   row 0: 0·1 + 2·(−2) + 1·3 + 1·(−4)  = −5
//   row 1: 4·1 + 1·(−2) + 0·3 + 2·(−4)  = −6
//   row 2: 1·1 + 3·(−2) + 5·3 + 0·(−4)  = 10
//   row 3: 2·1 + 0·(−2) + 1·3 + 7·(−4)  = −23
const Lu4::Matrix kA{{{0, 2, 1, 1}, {4, 1, 0, 2}, {1, 3, 5, 0}, {2, 0, 1, 7}}};

TEST(SmallLu, SolvesASystemThatNeedsPivoting) {
  Lu4 lu;
  ASSERT_TRUE(lu.factor(kA));
  Lu4::Vector b{-5, -6, 10, -23};
  lu.solve(b);
  const Lu4::Vector x{1, -2, 3, -4};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(b[i], x[i], 1e-14) << i;
}

// The factorisation is kept: a second right-hand side (the unit vector e_2) gives column 2 of
// A⁻¹, checked by multiplying back: A · (A⁻¹ e_2) = e_2.
TEST(SmallLu, ReusesTheFactorsForAnotherRightHandSide) {
  Lu4 lu;
  ASSERT_TRUE(lu.factor(kA));
  Lu4::Vector b{-5, -6, 10, -23};
  lu.solve(b);
  Lu4::Vector c{0, 0, 1, 0};
  lu.solve(c);
  for (std::size_t i = 0; i < 4; ++i) {
    double row = 0.0;
    for (std::size_t j = 0; j < 4; ++j) row += kA[i][j] * c[j];
    EXPECT_NEAR(row, i == 2 ? 1.0 : 0.0, 1e-14) << i;
  }
}

TEST(SmallLu, RefusesASingularOrNonFiniteMatrix) {
  Lu4 lu;
  // Row 3 = row 0 + row 1: rank 3.
  EXPECT_FALSE(lu.factor(Lu4::Matrix{{{1, 2, 3, 4}, {0, 1, 1, 1}, {2, 0, 1, 3}, {1, 3, 4, 5}}}));
  EXPECT_FALSE(lu.factor(Lu4::Matrix{}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(lu.factor(Lu4::Matrix{{{nan, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}}));
}

}  // namespace
}  // namespace ehs
