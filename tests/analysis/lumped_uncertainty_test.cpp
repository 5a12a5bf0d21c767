#include "ehs/core/analysis/lumped_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "ehs/core/sim/scenario.hpp"

namespace ehs {
namespace {

// Random states and references around the paper's operating range, away from the clamp of
// the valve root (|p_L| < p_s).
ErrorSystemPoint random_point(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> y(0.0, 0.058), v(-0.05, 0.05), p(-3e6, 3e6), u(-0.02, 0.02);
  std::uniform_real_distribution<double> yd(0.0, 0.058), d1(-0.05, 0.05), d2(-0.05, 0.05), d3(-0.1, 0.1);
  ErrorSystemPoint pt;
  pt.x = {y(rng), v(rng), p(rng)};
  pt.ref = {yd(rng), d1(rng), d2(rng), d3(rng)};
  pt.u_m = u(rng);
  return pt;
}

// Eq. (13) is the definition of f_r: (m/A_p) ṙ = f_r − e − p_L, with ṙ from the plant (1).
// (14) must give the same number for any state.
TEST(LumpedUncertainty, FrOfEq14SatisfiesEq13) {
  Scenario s = paper_scenario(true);
  s.plant.stiffness_n_m = 1500.0;  // exercise every term of (14)
  s.plant.load_force_n = 120.0;
  s.config<RobustNnConfig>().k_e = 3.0;
  const Actuator plant(s.plant);
  std::mt19937_64 rng(7);
  for (int i = 0; i < 2000; ++i) {
    const auto pt = random_point(rng);
    StateDerivative dx{};
    plant.derivatives(pt.x, pt.u_m, dx);
    const double e = pt.ref.y_m - pt.x.y_m;
    const double e_dot = pt.ref.dy_m_s - pt.x.v_m_s;
    const double r_dot = (pt.ref.ddy_m_s2 - dx.dv_m_s2) + s.config<RobustNnConfig>().k_e * e_dot;
    const double from_13 = s.plant.mass_kg / s.plant.piston_area_m2 * r_dot + e + pt.x.p_L_pa;
    const double f_r = lumped_f_r(s.plant, s.config<RobustNnConfig>(), pt);
    EXPECT_NEAR(f_r, from_13, 1e-9 * (std::abs(from_13) + 1e3)) << i;
  }
}

// (20) defines f_z: θ_z1 ż = f_z + r + θ_z0 sat(u), with ż = ṗ_L − ṗ_Ld. Our f_z must match it;
// ṗ_Ld is checked against a central difference of p_Ld(r(t)) along the exact derivatives.
TEST(LumpedUncertainty, FzSatisfiesEq20AndPrintedFormDropsTheRobustTerm) {
  const Scenario s = paper_scenario(true);
  const RobustNnBackstepping ctrl(s.config<RobustNnConfig>(), s.nominal());
  const Actuator plant(s.plant);
  std::mt19937_64 rng(11);
  for (int i = 0; i < 2000; ++i) {
    const auto pt = random_point(rng);
    StateDerivative dx{};
    plant.derivatives(pt.x, pt.u_m, dx);
    const double e = pt.ref.y_m - pt.x.y_m;
    const double r = pt.ref.dy_m_s - pt.x.v_m_s + s.config<RobustNnConfig>().k_e * e;
    const double p_Ld_rate = virtual_pressure_rate(plant, ctrl, pt);
    // Central difference of p_Ld(r) along ṙ: p_Ld(r + h ṙ) − p_Ld(r − h ṙ) over 2h.
    const double r_dot = (pt.ref.ddy_m_s2 - dx.dv_m_s2) + s.config<RobustNnConfig>().k_e * (pt.ref.dy_m_s - pt.x.v_m_s);
    // A step of 1e-10 m/s in r: far below the 2e-5 m/s width of the robust term's peak.
    const double h = 1e-10 / std::max(std::abs(r_dot), 1e-3);
    const double fd = (ctrl.virtual_pressure(r + h * r_dot) - ctrl.virtual_pressure(r - h * r_dot)) / (2 * h);
    EXPECT_NEAR(p_Ld_rate, fd, 1e-5 * std::abs(fd) + 1e-2) << i;
    const double z_dot = dx.dp_L_pa_s - p_Ld_rate;
    const double from_20 = theta_z1(s.plant) * z_dot - r -
                           theta_z0(s.plant, pt.x.p_L_pa, pt.u_m) * plant.sat(pt.u_m);
    const double f_z = lumped_f_z(plant, ctrl, pt);
    EXPECT_NEAR(f_z, from_20, 1e-9 * (std::abs(from_20) + 1.0)) << i;
    // The printed (21) differs by θ_z3 · (p_Ld − k_r r), the robust part of (18).
    const double robust = ctrl.virtual_pressure(r) - s.config<RobustNnConfig>().k_r * r;
    EXPECT_NEAR(lumped_f_z_as_printed(plant, ctrl, pt) - f_z, theta_z3(s.plant) * robust,
                1e-9 * (std::abs(f_z) + 1.0));
  }
}

// By hand, at rest on the reference (e = r = 0) with F_L = k = 0: f_r = (b ẏ_d + m ÿ_d)/A_p.
// ẏ_d = 0.0154 m/s, ÿ_d = 0: f_r = 2200·0.0154/2.01e-4 = 168 557.2 Pa, 42 times ρ_r = 4e3.
TEST(LumpedUncertainty, FrAtThePapersPeakVelocityIsFarAboveRhoR) {
  const Scenario s = paper_scenario(true);
  ErrorSystemPoint pt;
  pt.ref = {0.028, 0.0154, 0.0, 0.0};
  pt.x = {0.028, 0.0154, 0.0};
  EXPECT_NEAR(lumped_f_r(s.plant, s.config<RobustNnConfig>(), pt), 2200.0 * 0.0154 / 2.01e-4, 1e-6);
  EXPECT_GT(lumped_f_r(s.plant, s.config<RobustNnConfig>(), pt), 40.0 * s.config<RobustNnConfig>().rho_r);
}

}  // namespace
}  // namespace ehs
