// The plant's components (plant_components.hpp) on Ceres' Jet: what identification will
// differentiate is the law the simulation runs. Each partial derivative a Jet carries is
// checked against a central difference of the double component built from perturbed
// parameters, and each Jet's value against the double component bit for bit.
#include <array>
#include <cmath>
#include <numbers>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/model/plant_components.hpp"

namespace {

using J = ceres::Jet<double, 2>;

ehs::ActuatorParams two_chamber_rig() {
  ehs::ActuatorParams p;
  p.cylinder = ehs::CylinderModel::of<ehs::TwoChamberCylinder<>>();
  p.area_b_m2 = 1.2e-4;
  p.external_leakage_m3_s_pa = 1e-12;
  p.pressure_limits = true;
  return p;
}

// ṗ_A and the piston force of the double cylinder of `p`, at a state where every term is live.
struct ChamberRates {
  double dp_A = 0.0;
  double dp_B = 0.0;
  double force = 0.0;
};
ChamberRates chamber_rates(const ehs::ActuatorParams& p) {
  const ehs::TwoChamberCylinder<> c(p);
  const double x[4] = {25e5, 12e5, 0.0, 0.0};  // p_A, p_B, no voids
  double dx[4] = {};
  ChamberRates r;
  r.force = c.rates(0.02, 0.03, 2e-3, x, dx);
  r.dp_A = dx[0];
  r.dp_B = dx[1];
  return r;
}

TEST(PlantComponentJets, TheTwoChamberCylinderCarriesItsPartialsInBulkModulusAndLeakage) {
  const ehs::ActuatorParams p = two_chamber_rig();
  const ehs::TwoChamberCylinder<> plain(p);
  ehs::TwoChamberConstants<J> k;
  const auto& d = plain.constants();
  k.area_a_m2 = J(d.area_a_m2);
  k.area_b_m2 = J(d.area_b_m2);
  k.dead_volume_a_m3 = J(d.dead_volume_a_m3);
  k.dead_volume_b_m3 = J(d.dead_volume_b_m3);
  k.stroke_m = J(d.stroke_m);
  k.bulk_modulus_pa = J(d.bulk_modulus_pa, 0);                    // θ0 = β_e
  k.internal_leakage_m3_s_pa = J(d.internal_leakage_m3_s_pa, 1);  // θ1 = C_i
  k.external_leakage_m3_s_pa = J(d.external_leakage_m3_s_pa);
  k.edge_gain = J(d.edge_gain);
  k.supply_pressure_pa = d.supply_pressure_pa;
  k.tank_pressure_pa = d.tank_pressure_pa;
  k.transition_pressure_pa = d.transition_pressure_pa;
  k.constant_volumes = d.constant_volumes;
  k.limits = d.limits;
  const ehs::TwoChamberCylinder<J> jet(k);
  const J x[4] = {J(25e5), J(12e5), J(0.0), J(0.0)};
  J dx[4];
  const J force = jet.rates(J(0.02), J(0.03), 2e-3, x, dx);

  const ChamberRates at = chamber_rates(p);
  EXPECT_EQ(dx[0].a, at.dp_A);
  EXPECT_EQ(dx[1].a, at.dp_B);
  EXPECT_EQ(force.a, at.force);

  // Central differences with a relative step of 1e-6: their error is O(h²) ≈ 1e-12 relative,
  // far below the 1e-7 asked.
  const auto central = [&p](auto set, double value) {
    ehs::ActuatorParams hi = p, lo = p;
    const double h = 1e-6 * value;
    set(hi, value + h);
    set(lo, value - h);
    const ChamberRates a = chamber_rates(hi), b = chamber_rates(lo);
    return std::array<double, 2>{(a.dp_A - b.dp_A) / (2 * h), (a.dp_B - b.dp_B) / (2 * h)};
  };
  const auto d_beta = central([](ehs::ActuatorParams& q, double v) { q.bulk_modulus_pa = v; }, p.bulk_modulus_pa);
  const auto d_ci = central([](ehs::ActuatorParams& q, double v) { q.internal_leakage_m3_s_pa = v; },
                            p.internal_leakage_m3_s_pa);
  EXPECT_NEAR(dx[0].v[0], d_beta[0], 1e-7 * std::abs(d_beta[0]));
  EXPECT_NEAR(dx[1].v[0], d_beta[1], 1e-7 * std::abs(d_beta[1]));
  EXPECT_NEAR(dx[0].v[1], d_ci[0], 1e-7 * std::abs(d_ci[0]));
  EXPECT_NEAR(dx[1].v[1], d_ci[1], 1e-7 * std::abs(d_ci[1]));
  // By hand: ṗ_A is linear in β_e, so ∂ṗ_A/∂β_e = ṗ_A/β_e; the force does not depend on either.
  EXPECT_NEAR(dx[0].v[0], at.dp_A / p.bulk_modulus_pa, 1e-12 * std::abs(at.dp_A / p.bulk_modulus_pa));
  EXPECT_EQ(force.v[0], 0.0);
  EXPECT_EQ(force.v[1], 0.0);
}

TEST(PlantComponentJets, TheSpoolsCarryTheirPartialsInTheirConstants) {
  // Second order: ẍ_v = ω²(u − x_v) − 2ζω ẋ_v with ω = 2π f_n, so by hand
  // ∂ẍ_v/∂f_n = 2π(2ω(u − x_v) − 2ζ ẋ_v) and ∂ẍ_v/∂ζ = −2ω ẋ_v.
  const double f_n = 120.0, zeta = 0.6, u = 3e-3, x_v = 1e-3, x_v_dot = 0.4;
  const ehs::SecondOrderSpool<J> jet(J(f_n, 0), J(zeta, 1), ehs::SpoolLimits{});
  const J x[2] = {J(x_v), J(x_v_dot)};
  J dx[2];
  jet.rates(J(u), x, dx);
  const double w = 2 * std::numbers::pi * f_n;
  EXPECT_NEAR(dx[1].v[0], 2 * std::numbers::pi * (2 * w * (u - x_v) - 2 * zeta * x_v_dot), 1e-9 * w * w * u);
  EXPECT_NEAR(dx[1].v[1], -2 * w * x_v_dot, 1e-12 * w);
  ehs::ActuatorParams p;
  p.valve_natural_frequency_hz = f_n;
  p.valve_damping_ratio = zeta;
  const ehs::SecondOrderSpool<> plain(p);
  const double xd[2] = {x_v, x_v_dot};
  double dxd[2] = {};
  plain.rates(u, xd, dxd);
  EXPECT_EQ(dx[1].a, dxd[1]);
  EXPECT_EQ(dx[0].a, x_v_dot);
  // Past the sleeve (x_v = 8 mm > 7.9 mm) the stop's contact, −ω_c²(x_v − u_u) − 2ω_c ẋ_v with
  // ω_c = 20ω, carries f_n too: the Jet's partial against a central difference of the double law.
  const J past[2] = {J(8e-3), J(x_v_dot)};
  jet.rates(J(u), past, dx);
  const auto rate_at = [&](double f) {
    ehs::ActuatorParams q = p;
    q.valve_natural_frequency_hz = f;
    const double xs[2] = {8e-3, x_v_dot};
    double d[2] = {};
    ehs::SecondOrderSpool<>(q).rates(u, xs, d);
    return d[1];
  };
  const double h = 1e-4 * f_n;
  const double central = (rate_at(f_n + h) - rate_at(f_n - h)) / (2 * h);
  EXPECT_NEAR(dx[1].v[0], central, 1e-7 * std::abs(central));
  const double wc = 20 * w;
  EXPECT_NEAR(dx[1].v[0],
              2 * std::numbers::pi * (2 * w * (u - 8e-3) - 2 * zeta * x_v_dot - 2 * 20 * wc * (8e-3 - 7.9e-3) - 40 * x_v_dot),
              1e-9 * std::abs(central));

  // First order: ẋ_v = (u − x_v)/τ, ∂/∂τ = −(u − x_v)/τ².
  const double tau = 2e-3;
  const ehs::FirstOrderSpool<J> first(J(tau, 0));
  J d1[1];
  const J x1[1] = {J(x_v)};
  first.rates(J(u), x1, d1);
  EXPECT_NEAR(d1[0].v[0], -(u - x_v) / (tau * tau), 1e-12 * (u - x_v) / (tau * tau));
  // The metering spool is clamped to the travel, in T as in double.
  const J far[1] = {J(9e-3, 0)};
  EXPECT_EQ(ehs::FirstOrderSpool<J>::metering(J(0.0), far, ehs::SpoolLimits{}).a, 7.9e-3);
  EXPECT_EQ(ehs::FirstOrderSpool<J>::metering(J(0.0), far, ehs::SpoolLimits{}).v[0], 0.0);
}

TEST(PlantComponentJets, ThePapersCylinderIsEquationTwoInT) {
  // ṗ_L = 4β_e/V_t (−A_p ẏ − C_tl p_L + Q) is linear in β_e: ∂ṗ_L/∂β_e = ṗ_L/β_e.
  const ehs::ActuatorParams p;
  const ehs::PlantCoefficients<J> c =
      ehs::plant_coefficients(J(p.mass_kg), J(p.damping_n_s_m), J(p.stiffness_n_m), J(p.piston_area_m2),
                              J(p.bulk_modulus_pa, 0), J(p.half_volume_m3), J(p.leakage_m3_s_pa),
                              J(p.discharge_coeff), J(p.area_gradient_m), J(p.oil_density_kg_m3),
                              J(p.supply_pressure_pa), p.valve_law);
  const ehs::LumpedCylinder<J> jet(c);
  const J x[1] = {J(10e5)};
  J dx[1];
  jet.rates(J(0.02), J(0.01), 1e-3, x, dx);
  const ehs::LumpedCylinder<> plain(p);
  const double xd[1] = {10e5};
  double dxd[1] = {};
  plain.rates(0.02, 0.01, 1e-3, xd, dxd);
  EXPECT_EQ(dx[0].a, dxd[0]);
  EXPECT_NEAR(dx[0].v[0], dxd[0] / p.bulk_modulus_pa, 1e-12 * std::abs(dxd[0] / p.bulk_modulus_pa));
}

}  // namespace

namespace {

TEST(PlantComponentJets, TheStribeckCurveCarriesItsPartialsInTheForces) {
  // F = [F_C + (F_S − F_C) e^{−s²}] tanh(v/v_reg), s = v/v_S: by hand
  // ∂F/∂F_S = e^{−s²} tanh(v/v_reg) and ∂F/∂F_C = (1 − e^{−s²}) tanh(v/v_reg).
  const double F_S = 100.0, F_C = 60.0, v_S = 5e-3, v_reg = 1e-3, v = 4e-3;
  const ehs::StribeckFriction<J> jet(J(F_S, 0), J(F_C, 1), J(v_S), J(v_reg));
  const J f = jet.force_n(J(v));
  const double e = std::exp(-(v / v_S) * (v / v_S)), th = std::tanh(v / v_reg);
  EXPECT_NEAR(f.v[0], e * th, 1e-14);
  EXPECT_NEAR(f.v[1], (1.0 - e) * th, 1e-14);
  ehs::ActuatorParams p;
  p.static_friction_n = F_S;
  p.coulomb_friction_n = F_C;
  p.stribeck_velocity_m_s = v_S;
  p.friction_regularisation_m_s = v_reg;
  EXPECT_EQ(f.a, ehs::StribeckFriction<>(p).force_n(v));
  EXPECT_EQ(ehs::NoFriction<>::force_n(v), 0.0);
}

}  // namespace
