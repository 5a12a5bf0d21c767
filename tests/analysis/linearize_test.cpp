// Numerical linearisation (ehs/core/analysis/linearize.hpp) against Jacobians written out by
// hand from eqs. (1)-(2), and the closed loop's rates against the loops' own system.
#include "ehs/core/analysis/linearize.hpp"
#include "ehs/core/sim/integrator_registry.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/sim/augmented_system.hpp"
#include "ehs/core/sim/operating_point.hpp"
#include "ehs/core/sim/run.hpp"

namespace ehs {
namespace {

// A plant with every term of eqs. (1)-(2) active: a spring and a load as well.
ActuatorParams plant_with_spring() {
  ActuatorParams p;
  // p_L = (k Y + F_L)/A_p ≈ 1 bar at Y = 20 mm: within what the valve can hold against the
  // leakage (C_tl p_L = K_q u √(p_s − p_L) needs u ≈ 2.9 mm < 7.9 mm).
  p.stiffness_n_m = 500.0;
  p.load_force_n = 10.0;
  return p;
}

void expect_rel(double got, double want, double rel, const char* what) {
  EXPECT_NEAR(got, want, rel * std::max(std::abs(want), 1e-300)) << what;
}

// The difference Jacobian of a function whose derivative is known: f = [sin x0 · x1, x0² e^{x1}].
TEST(DifferenceJacobian, MatchesAnAnalyticJacobian) {
  const VectorFunction f = [](const std::vector<double>& x, std::vector<double>& y) {
    y = {std::sin(x[0]) * x[1], x[0] * x[0] * std::exp(x[1])};
  };
  const std::vector<double> x{0.7, -1.3};
  const DifferenceJacobian j = difference_jacobian(f, x, {1.0, 1.0}, {1.0, 1.0}, 2);
  expect_rel(j(0, 0), std::cos(0.7) * -1.3, 1e-10, "df0/dx0");
  expect_rel(j(0, 1), std::sin(0.7), 1e-10, "df0/dx1");
  expect_rel(j(1, 0), 2 * 0.7 * std::exp(-1.3), 1e-10, "df1/dx0");
  expect_rel(j(1, 1), 0.49 * std::exp(-1.3), 1e-10, "df1/dx1");
}

// A layer 1e-9 wide (the shape of eq. 25's relay): a fixed step of sqrt(eps)·scale would see it
// saturated; the descent of linearize.hpp finds its slope 1/ε.
TEST(DifferenceJacobian, ResolvesAThinBoundaryLayer) {
  const double eps = 1e-9;
  const VectorFunction f = [eps](const std::vector<double>& x, std::vector<double>& y) {
    y = {x[0] / (std::abs(x[0]) + eps)};
  };
  const DifferenceJacobian j = difference_jacobian(f, {0.0}, {1.0}, {1.0}, 1);
  expect_rel(j(0, 0), 1.0 / eps, 1e-6, "relay slope at 0");
}

// Eqs. (1)-(2) at an equilibrium with the spool open, written out by hand:
//   ẏ = v
//   v̇ = (−k y − b v + A_p p_L − F_L)/m                          → row [−k/m, −b/m, A_p/m]
//   ṗ_L = (4β_e/V_t)(−A_p v − C_tl p_L + K_q u √(p_s − sgn(u) p_L)),  K_q = C_d ω/√ρ
//     ∂/∂v   = −(4β_e/V_t) A_p
//     ∂/∂p_L = (4β_e/V_t)(−C_tl − K_q u sgn(u) / (2√(p_s − sgn(u) p_L)))
//     ∂/∂u   = (4β_e/V_t) K_q √(p_s − sgn(u) p_L)
// At the equilibrium y = Y, v = 0: A_p p_L = kY + F_L and K_q u √(p_s − p_L) = C_tl p_L (u > 0).
TEST(Linearize, PlantJacobianMatchesEquations1And2ByHand) {
  const ActuatorParams p = plant_with_spring();
  const AnyPlant plant = make_plant(p);
  Scenario s = paper_scenario(true);
  s.plant = p;
  const AnyController ctrl = make_controller(s);
  const double Y = 0.02;
  const OperatingPoint pt = equilibrium_point(plant, ctrl, Y);
  const double p_L = (p.stiffness_n_m * Y + p.load_force_n) / p.piston_area_m2;
  const double Kq = p.discharge_coeff * p.area_gradient_m / std::sqrt(p.oil_density_kg_m3);
  const double root = std::sqrt(p.supply_pressure_pa - p_L);
  const double u = p.leakage_m3_s_pa * p_L / (Kq * root);
  ASSERT_TRUE(pt.equilibrium);
  expect_rel(pt.x[0], Y, 1e-12, "y held");
  EXPECT_EQ(pt.x[1], 0.0);
  expect_rel(pt.x[2], p_L, 1e-9, "p_L balances the load in eq. (1)");
  expect_rel(pt.u_m, u, 1e-7, "the spool balances the leakage in eq. (2)");
  for (std::size_t i = 0; i < 3; ++i) EXPECT_LT(std::abs(pt.rates[i]) / Actuator::kStates[i].scale, 1e-8) << i;

  const Linearization lin = linearize_at(plant, ctrl, pt);
  const LinearModel& m = lin.plant;
  ASSERT_EQ(m.n(), 3u);
  const double g = 4.0 * p.bulk_modulus_pa / p.half_volume_m3;
  const double want[3][3] = {
      {0.0, 1.0, 0.0},
      {-p.stiffness_n_m / p.mass_kg, -p.damping_n_s_m / p.mass_kg, p.piston_area_m2 / p.mass_kg},
      {0.0, -g * p.piston_area_m2, g * (-p.leakage_m3_s_pa - Kq * u / (2.0 * root))}};
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (want[i][k] == 0.0) {
        EXPECT_NEAR(m.A(i, k), 0.0, 1e-9 * std::abs(want[2][2])) << i << "," << k;
      } else {
        expect_rel(m.A(i, k), want[i][k], 1e-7, "A");
      }
    }
  }
  expect_rel(m.B(2, 0), g * Kq * root, 1e-8, "B: dp_L/du");
  EXPECT_EQ(m.B(0, 0), 0.0);
  EXPECT_EQ(m.B(1, 0), 0.0);
}

// The closed loop's rates are the loops' own (AugmentedSystem) at an arbitrary point, for the
// paper's law and for a law with two states.
TEST(Linearize, ClosedLoopRatesAreTheAugmentedSystems) {
  for (const char* law : {"robust_nn_backstepping", "pid"}) {
    Scenario s = paper_scenario(true);
    s.controller_type = parse_controller_type(law);
    const Actuator plant(s.plant);
    const AnyPlant any = make_plant(s.plant);
    const AnyController ctrl = make_controller(s);
    const Reference ref(s.reference);
    std::visit(
        [&](const auto& c) {
          using C = std::decay_t<decltype(c)>;
          using Sys = detail::AugmentedSystem<Actuator, C, Reference>;
          typename Sys::X x{};
          x[0] = 0.021;
          x[1] = 3e-3;
          x[2] = 2.5e5;
          for (std::size_t i = 3; i < x.size(); ++i) x[i] = 0.3 * static_cast<double>(i);
          typename Sys::X dx{};
          const Sys sys{&plant, &c, &ref};
          sys(x, dx, 1.7);
          std::vector<double> got;
          double u = 0.0;
          closed_loop_rates(any, ctrl, std::vector<double>(x.begin(), x.end()), ref.sample(1.7), 1.7, got, u);
          ASSERT_EQ(got.size(), x.size());
          for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(got[i], dx[i]) << law << " component " << i;
        },
        ctrl);
  }
}

// The paper's loop at rest at mid-stroke: z = r = 0, so both boundary layers are in force. The
// reduced loop (p_L = p_Ld(r) = K_r r, K_r = k_r + ρ_r²/ε_r) gives, by hand, the characteristic
// polynomial m s² + (b + A_p K_r) s + A_p K_r k_e of the piston: its fast root ≈
// −(b + A_p K_r)/m = −1.078e6 /s (the r boundary layer). The closed-loop Jacobian must show
// A[1][1] = −b/m, A[0][1] = 1, and ∂ṗ_L/∂p_L through the relay's slope ρ_z²/ε_z.
TEST(Linearize, PaperLoopAtRestShowsTheBoundaryLayers) {
  Scenario s = paper_scenario(true);
  const AnyPlant plant = make_plant(s.plant);
  const AnyController ctrl = make_controller(s);
  const OperatingPoint pt = equilibrium_point(plant, ctrl, 0.028);
  const Linearization lin = linearize_at(plant, ctrl, pt);
  const LinearModel& m = lin.closed_loop;
  ASSERT_EQ(m.n(), 4u);  // y, ẏ, p_L, ŵ
  const auto& p = s.plant;
  const auto& c = s.config<RobustNnConfig>();
  const double g = 4.0 * p.bulk_modulus_pa / p.half_volume_m3;
  const double Kq = p.discharge_coeff * p.area_gradient_m / std::sqrt(p.oil_density_kg_m3);
  // u = v/θ_z0 with θ_z0 = √p_s at p_L = 0; ∂v/∂z = −(k_z + ρ_z²/ε_z); ∂z/∂p_L = 1.
  const double du_dz = -(c.k_z + c.rho_z * c.rho_z / c.eps_z) / std::sqrt(p.supply_pressure_pa);
  const double dpdot_du = g * Kq * std::sqrt(p.supply_pressure_pa);
  expect_rel(m.A(2, 2), -g * p.leakage_m3_s_pa + dpdot_du * du_dz, 1e-6, "dp_L'/dp_L through the relay's layer");
  const double K_r = c.k_r + c.rho_r * c.rho_r / c.eps_r;  // dp_Ld/dr at r = 0
  // ∂z/∂ẏ = −∂p_Ld/∂ẏ = +K_r (r = ẏ_d − ẏ + k_e e).
  expect_rel(m.A(2, 1), -g * p.piston_area_m2 + dpdot_du * du_dz * K_r, 1e-6, "dp_L'/dv");
  expect_rel(m.A(1, 1), -p.damping_n_s_m / p.mass_kg, 1e-9, "dv'/dv");
  expect_rel(m.A(0, 1), 1.0, 1e-12, "dy'/dv");
  // ŵ: at z = 0 nothing moves it and it moves nothing.
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(m.A(3, i), 0.0);
    EXPECT_EQ(m.A(i, 3), 0.0);
  }
  // y_d enters as r does: B[2][1] (ẏ_d) = −A[2][1] + (the plant's −A_p part, which y_d does not reach).
  expect_rel(m.B(2, 1), -dpdot_du * du_dz * K_r, 1e-6, "dp_L'/dy_d_dot");
  EXPECT_FALSE(lin.notes.empty());
  EXPECT_TRUE(lin.proper_realisation_exact);
}

// The sgn() note follows p_L as the law reads it: with two chambers that is p_A − (A_B/A_A) p_B,
// not the third state (p_A, about half the supply at rest). The paper's loop at rest, on a
// symmetric two-chamber cylinder with no load, holds p_L = 0 (eq. (1) at rest: A p_L = k y + F_L
// = 0); moved 1 mm off y_d with its pressures kept, the law's bracket v is not 0 but p_L still
// is, so the note must be there for both plants.
TEST(Linearize, TheSignNoteReadsTheLoadPressureOfEitherCylinder) {
  for (const bool two : {false, true}) {
    Scenario s = paper_scenario(true);
    if (two) {
      s.plant.cylinder = CylinderModel::of<TwoChamberCylinder<>>();
      s.plant.area_a_m2 = s.plant.piston_area_m2;
      s.plant.area_b_m2 = s.plant.piston_area_m2;
    }
    const AnyPlant plant = make_plant(s.plant);
    const AnyController ctrl = make_controller(s);
    OperatingPoint pt = equilibrium_point(plant, ctrl, 0.028);
    pt.x[0] += 1e-3;
    pt.equilibrium = false;
    if (two) {
      ASSERT_GT(std::abs(pt.x[2]), 1e5) << "p_A at rest";
    }
    const Linearization lin = linearize_at(plant, ctrl, pt);
    bool sign_note = false;
    for (const auto& n : lin.notes) sign_note = sign_note || n.find("sgn(v) in theta_z0") != std::string::npos;
    EXPECT_TRUE(sign_note) << (two ? "two chambers" : "paper");
  }
}

// --at t=T: the rk4 state agrees with the scenario's own rk4 run at T.
TEST(Linearize, OperatingPointAtTimeIsTheRunsState) {
  Scenario s = paper_scenario(true);
  s.sim.duration_s = 0.2;
  s.sim.integrator = integrator_of<Rk4Integrator>();
  s.windows = {{0.1, 0.2}};
  std::vector<Sample> rows;
  auto sink = [&rows](const Sample& x) { rows.push_back(x); };
  (void)run_scenario(s, sink);
  const OperatingPoint pt = operating_point_at_time(s, 0.2);
  EXPECT_NEAR(pt.x[0], rows.back().x.y_m, 1e-12);
  EXPECT_NEAR(pt.x[2], rows.back().x.p_L_pa, 1e-6 * 1e5);
  EXPECT_NEAR(pt.x[3], rows.back().signals.w_hat, 1e-9);
  EXPECT_FALSE(pt.equilibrium);
}

}  // namespace
}  // namespace ehs
