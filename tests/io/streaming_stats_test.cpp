// The streamed statistics against a sort: 10^5 synthetic values with duplicates, a cluster of
// neighbouring doubles, NaNs and infinities to skip; every percentile equal to the sorted one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "ehs/core/analysis/metrics.hpp"
#include "ehs/io/streaming_stats.hpp"

namespace ehs::io {
namespace {

std::vector<double> synthetic(std::size_t n) {
  std::vector<double> v;
  std::uint64_t x = 0x9E3779B97F4A7C15ull;
  for (std::size_t i = 0; i < n; ++i) {
    x ^= x << 13;  // xorshift64
    x ^= x >> 7;
    x ^= x << 17;
    const double u = static_cast<double>(x >> 11) * 0x1.0p-53;
    switch (i % 10) {
      case 0: v.push_back(0.5); break;                                     // many equal values
      case 1: v.push_back(std::nextafter(1.0, 2.0) + 0.0 * u); break;       // ...and another
      case 2: v.push_back(1.0 + static_cast<double>(x % 5) * 0x1.0p-52); break;  // neighbouring doubles
      case 3: v.push_back(i % 1000 == 3 ? std::nan("") : -3.0 * u); break;  // some NaNs
      case 4: v.push_back(i % 5000 == 4 ? std::numeric_limits<double>::infinity() : 1e-6 * u); break;
      default: v.push_back(std::exp(8.0 * u) - 1.0); break;                // a long tail
    }
  }
  return v;
}

TEST(StreamStats, EqualToASortOn1e5Values) {
  const auto values = synthetic(100'000);
  std::vector<double> finite;
  for (const double x : values) {
    if (std::isfinite(x)) finite.push_back(x);
  }
  const std::vector<double> qs = {0.0, 0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 0.999, 1.0};
  std::size_t reads = 0;
  const auto read = [&](const std::function<void(double)>& visit) {
    ++reads;
    for (const double x : values) visit(x);
  };
  const auto s = stream_stats(read, qs);
  ASSERT_EQ(s.count, finite.size());
  for (std::size_t i = 0; i < qs.size(); ++i) {
    EXPECT_EQ(s.percentiles[i], ehs::percentile(finite, qs[i])) << "q = " << qs[i];
  }
  // Mean and deviation as a two-pass computation in the same order gives them.
  double sum = 0.0;
  for (const double x : finite) sum += x;
  const double mean = sum / static_cast<double>(finite.size());
  double sum2 = 0.0;
  for (const double x : finite) sum2 += (x - mean) * (x - mean);
  EXPECT_EQ(s.mean, mean);
  EXPECT_EQ(s.std, std::sqrt(sum2 / static_cast<double>(finite.size() - 1)));
  EXPECT_EQ(s.max, *std::max_element(finite.begin(), finite.end()));
  EXPECT_EQ(s.passes, reads);
  EXPECT_LE(s.passes, 12u);  // bounded: not one pass per value
}

TEST(StreamStats, SmallAndDegenerateSequences) {
  auto of = [](std::vector<double> v, double q) {
    const auto s = stream_stats([&](const std::function<void(double)>& visit) { for (double x : v) visit(x); },
                                std::vector<double>{q});
    return s.percentiles[0];
  };
  EXPECT_TRUE(std::isnan(of({}, 0.5)));
  EXPECT_TRUE(std::isnan(of({std::nan("")}, 0.5)));
  EXPECT_EQ(of({7.0}, 0.95), 7.0);
  EXPECT_EQ(of({1.0, 2.0}, 0.5), 1.5);                  // halfway between the two
  EXPECT_DOUBLE_EQ(of({3.0, 1.0, 2.0, 4.0}, 0.95), 3.85);  // h = 2.85: 3 + 0.85·(4 − 3)
  EXPECT_EQ(of(std::vector<double>(10'000, 2.5), 0.3), 2.5);
  std::vector<double> two(9'000, 1.0);
  two.resize(10'000, std::nextafter(1.0, 2.0));        // 9000 of one double, 1000 of the next
  EXPECT_EQ(of(two, 0.5), 1.0);
  EXPECT_EQ(of(two, 0.95), std::nextafter(1.0, 2.0));
}

}  // namespace
}  // namespace ehs::io
