#include "ehs/core/sim/uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

namespace ehs {
namespace {

TEST(Spread, ParsesAndPrintsBack) {
  const Spread u = parse_spread("uniform 20%");
  EXPECT_EQ(u.kind, Spread::Kind::uniform);
  EXPECT_DOUBLE_EQ(u.amount, 0.2);
  EXPECT_TRUE(u.relative);
  EXPECT_EQ(u.to_string(), "uniform 20%");
  const Spread n = parse_spread("normal 50");
  EXPECT_EQ(n.kind, Spread::Kind::normal);
  EXPECT_EQ(n.amount, 50.0);
  EXPECT_FALSE(n.relative);
  EXPECT_EQ(parse_spread(n.to_string()), n);
  EXPECT_EQ(parse_spread("none").kind, Spread::Kind::none);
  for (const char* bad : {"", "uniform", "uniform -5%", "gauss 5%", "uniform 5%%", "normal nan", "uniform 100%",
                          "uniform 5 %"}) {
    EXPECT_THROW((void)parse_spread(bad), std::invalid_argument) << bad;
  }
}

// Streams are functions of (seed, run) alone, and differ between runs and seeds.
TEST(RunStream, IsAFunctionOfSeedAndRun) {
  RunStream a(7, 3), b(7, 3), c(7, 4), d(8, 3);
  const auto x = a.next();
  EXPECT_EQ(x, b.next());
  EXPECT_NE(x, c.next());
  EXPECT_NE(x, d.next());
}

// Moments of the draws, by the central limit theorem: with n = 200 000 the mean of U(0,1)
// is within 5 standard errors (5·0.2887/√n = 0.0032) of 1/2, and a normal's mean of 0 and
// variance of 1 within 5·(1/√n) = 0.011 and 5·(√2/√n) = 0.016.
TEST(RunStream, UniformAndNormalHaveTheirMoments) {
  RunStream r(42, 0);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0, umin = 1, umax = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform01();
    su += u;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    const double z = r.standard_normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.0032);
  EXPECT_GE(umin, 0.0);
  EXPECT_LT(umax, 1.0);
  EXPECT_NEAR(sn / n, 0.0, 0.011);
  EXPECT_NEAR(sn2 / n, 1.0, 0.016);
}

TEST(DrawPlant, StaysWithinItsSpreadsAndKeepsWhatHasNone) {
  ActuatorParams nominal;
  UncertaintySpec u;
  u.at("mass_kg") = parse_spread("uniform 20%");
  u.at("load_force_n") = parse_spread("uniform 50");
  u.at("bulk_modulus_pa") = parse_spread("normal 90%");  // wide: must redraw rather than go ≤ 0
  std::set<double> masses;
  for (std::uint64_t i = 0; i < 2000; ++i) {
    RunStream s(1, i);
    const ActuatorParams p = draw_plant(nominal, u, s);
    EXPECT_GE(p.mass_kg, 0.8 * 3.0);
    EXPECT_LE(p.mass_kg, 1.2 * 3.0);
    EXPECT_LE(std::abs(p.load_force_n), 50.0);
    EXPECT_GT(p.bulk_modulus_pa, 0.0);
    EXPECT_EQ(p.damping_n_s_m, nominal.damping_n_s_m);
    EXPECT_NO_THROW(p.validate());
    masses.insert(p.mass_kg);
  }
  EXPECT_GT(masses.size(), 1990u);  // the draws differ
}

}  // namespace
}  // namespace ehs

namespace ehs {
namespace {

// Spearman's rank correlation of two samples of equal size.
double rank_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const auto ranks = [](const std::vector<double>& v) {
    std::vector<std::size_t> idx(v.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&v](std::size_t i, std::size_t j) { return v[i] < v[j]; });
    std::vector<double> r(v.size());
    for (std::size_t k = 0; k < idx.size(); ++k) r[idx[k]] = static_cast<double>(k);
    return r;
  };
  const auto ra = ranks(a);
  const auto rb = ranks(b);
  const double n = static_cast<double>(a.size());
  double d2 = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d2 += (ra[i] - rb[i]) * (ra[i] - rb[i]);
  return 1.0 - 6.0 * d2 / (n * (n * n - 1.0));
}

// With the same seed for the plant and the noise, run i's first noise sample used to be a
// function of its mass draw (rank correlation 0.68). One stream per purpose makes them
// independent: over 4000 runs |ρ| stays within a few 1/√n ≈ 0.016.
TEST(RunStream, EachPurposeHasItsOwnStream) {
  std::vector<double> mass, noise;
  for (std::uint64_t i = 0; i < 4000; ++i) {
    RunStream plant(1, i, StreamPurpose::plant);
    RunStream sensor(1, i, StreamPurpose::sensor_noise);
    mass.push_back(plant.uniform01());
    noise.push_back(sensor.standard_normal());
  }
  EXPECT_LT(std::abs(rank_correlation(mass, noise)), 0.06);
  // The plant's stream is the one it always was, so a seed draws the same plants as before:
  // state = mix(7 ^ mix(3 + G)), then mix(state + G), with SplitMix64's mix and G =
  // 0x9e3779b97f4a7c15, computed by hand in Python.
  RunStream a(7, 3, StreamPurpose::plant);
  EXPECT_EQ(a.next(), 0x649e25419b48acd3ULL);
  RunStream n(7, 3, StreamPurpose::sensor_noise);
  EXPECT_NE(n.next(), 0x649e25419b48acd3ULL);
}

}  // namespace
}  // namespace ehs
