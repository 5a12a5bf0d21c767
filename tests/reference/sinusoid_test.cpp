#include "ehs/core/reference/sinusoid.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

namespace ehs {
namespace {

TEST(Sinusoid, PaperReferenceByHand) {
  const Sinusoid ref(SinusoidParams{});
  // y_d = 28 + 24.5 sin(2π·0.1·t − π/2) mm
  // t = 0: sin(−π/2) = −1 → 3.5 mm, at rest; ÿ_d = −aω² sin(−π/2) = aω² = 24.5e-3·(0.2π)² m/s²
  const auto s0 = ref.sample(0.0);
  EXPECT_NEAR(s0.y_m, 3.5e-3, 1e-15);
  EXPECT_NEAR(s0.dy_m_s, 0.0, 1e-15);
  const double w = 0.2 * std::numbers::pi;
  EXPECT_NEAR(s0.ddy_m_s2, 24.5e-3 * w * w, 1e-15);
  EXPECT_NEAR(s0.dddy_m_s3, 0.0, 1e-15);
  // t = 2.5 s: phase 0 → y_d = 28 mm and the fastest rise, ẏ_d = aω = 15.39 mm/s
  const auto s1 = ref.sample(2.5);
  EXPECT_NEAR(s1.y_m, 28e-3, 1e-15);
  EXPECT_NEAR(s1.dy_m_s, 24.5e-3 * w, 1e-15);
  // t = 5 s: top of the stroke, 52.5 mm
  EXPECT_NEAR(ref.sample(5.0).y_m, 52.5e-3, 1e-15);
}

TEST(Sinusoid, DerivativesMatchFiniteDifferences) {
  const Sinusoid ref(SinusoidParams{0.01, 0.02, 1.3, 0.4});
  const double h = 1e-5;
  for (double t : {0.0, 0.37, 1.9, 7.2}) {
    const auto m = ref.sample(t - h), p = ref.sample(t + h), c = ref.sample(t);
    // central differences, error ~ h²/6 · (next derivative) ≈ 1e-10·O(10³)
    EXPECT_NEAR((p.y_m - m.y_m) / (2 * h), c.dy_m_s, 1e-7);
    EXPECT_NEAR((p.dy_m_s - m.dy_m_s) / (2 * h), c.ddy_m_s2, 1e-6);
    EXPECT_NEAR((p.ddy_m_s2 - m.ddy_m_s2) / (2 * h), c.dddy_m_s3, 1e-5);
  }
}

TEST(Sinusoid, RejectsBadParameters) {
  EXPECT_THROW(Sinusoid(SinusoidParams{0.0, 0.01, -1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(Sinusoid(SinusoidParams{std::nan(""), 0.01, 1.0, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace ehs
