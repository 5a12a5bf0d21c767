// The rig's physics (rig_actuator.hpp): each effect against its equation by hand, the
// second-order valve against a second implementation of the paper's loop written flat, and
// the two-chamber cylinder against eq. (2), to which it must reduce.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/model/plant.hpp"
#include "ehs/core/sim/integrator_registry.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace {

using ehs::ActuatorParams;
using ehs::RigActuator;

// The paper's loop written flat (as tests/sim/independent_reference_test.cpp does) with a
// second-order spool between sat(u) and the flow: x = [y, ẏ, p_L, ŵ, x_v, ẋ_v].
struct FlatWithSpool {
  double m = 3, b = 2200, A = 2.01e-4, be = 7e8, Vt = 1.74e-5, Ctl = 2.5e-11, Cd = 0.62, om = 2.04e-5, rho = 850,
         ps = 40e5, umax = 7.9e-3;
  double ke = 1, kr = 8e7, kz = 1.5e-4, gw = 1e-4, kw = 0.1, rr = 4e3, rz = 1, er = 1e-3, ez = 1e-6, xi = 1e-6;
  double fn = 100.0, zeta = 0.7;

  std::array<double, 6> f(const std::array<double, 6>& x, double t) const {
    const double w = 0.2 * std::numbers::pi, ph = w * t - std::numbers::pi / 2;
    const double yd = 0.028 + 0.0245 * std::sin(ph), dyd = 0.0245 * w * std::cos(ph);
    const double e = yd - x[0];
    const double r = (dyd - x[1]) + ke * e;
    const double rabs = std::sqrt(r * r + xi) - std::sqrt(xi);
    const double pld = kr * r + rr * rr * r / (rr * rabs + er);
    const double z = x[2] - pld;
    const double sig = std::tanh(1e-5 * z);
    const double v = -kz * z - rz * rz * z / (rz * std::fabs(z) + ez) + x[3] * sig;
    const double s = v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0);
    const double u = v / std::sqrt(std::fmax(ps - s * x[2], 1.0));
    const double us = std::fmin(std::fmax(u, -umax), umax);
    const double xv = std::fmin(std::fmax(x[4], -umax), umax);  // the spool, clamped to its travel
    const double sx = xv > 0 ? 1.0 : (xv < 0 ? -1.0 : 0.0);
    const double Q = Cd * om * xv * std::sqrt(std::fmax(ps - sx * x[2], 0.0) / rho);
    const double wv = 2 * std::numbers::pi * fn;
    // The sleeve: a critically damped contact at 20 ω_v past either limit.
    const double wc = 20 * wv;
    const double over = x[4] > umax ? x[4] - umax : (x[4] < -umax ? x[4] + umax : 0.0);
    const double stop = over != 0.0 ? -wc * wc * over - 2 * wc * x[5] : 0.0;
    return {x[1],
            (-b * x[1] + A * x[2]) / m,
            4 * be / Vt * (-A * x[1] - Ctl * x[2] + Q),
            -gw * sig * z - kw * gw * std::fabs(z) * x[3],
            x[5],
            wv * wv * (us - x[4]) - 2 * zeta * wv * x[5] + stop};
  }

  // y at every `stride`-th step of RK4 at dt over [0, T].
  std::vector<double> positions(double dt, double T, int stride) const {
    std::array<double, 6> x{};
    std::vector<double> out;
    const long n = std::lround(T / dt);
    for (long i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) * dt;
      if (i % stride == 0) out.push_back(x[0]);
      if (i == n) break;
      const auto k1 = f(x, t);
      std::array<double, 6> tmp;
      for (std::size_t j = 0; j < 6; ++j) tmp[j] = x[j] + 0.5 * dt * k1[j];
      const auto k2 = f(tmp, t + 0.5 * dt);
      for (std::size_t j = 0; j < 6; ++j) tmp[j] = x[j] + 0.5 * dt * k2[j];
      const auto k3 = f(tmp, t + 0.5 * dt);
      for (std::size_t j = 0; j < 6; ++j) tmp[j] = x[j] + dt * k3[j];
      const auto k4 = f(tmp, t + dt);
      for (std::size_t j = 0; j < 6; ++j) x[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    return out;
  }
};

struct Trace {
  std::vector<double> y, p_L, x_v;
  void operator()(const ehs::Sample& s) {
    y.push_back(s.x.y_m);
    p_L.push_back(s.x.p_L_pa);
    x_v.push_back(s.rig.x_v_m);
  }
};

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

TEST(RigPhysics, SecondOrderValveAgreesWithAFlatSimulationOver40s) {
  ehs::Scenario s = ehs::paper_scenario(true);
  s.sim.integrator = ehs::integrator_of<ehs::Rk4Integrator>();  // the flat simulation's method and step
  s.plant.valve_dynamics = ehs::ValveDynamics::of<ehs::SecondOrderSpool<>>();
  s.plant.valve_natural_frequency_hz = 100.0;
  s.plant.valve_damping_ratio = 0.7;
  Trace lib;
  ASSERT_EQ(ehs::run_scenario(s, lib).sim.status, ehs::SimStatus::ok);
  const auto flat = FlatWithSpool{}.positions(1e-5, 40.0, 100);
  ASSERT_EQ(lib.y.size(), flat.size());
  // Until the robust term starts to chatter against the valve's lag (t ≈ 8 s), the two agree
  // to rounding as the loop amplifies it: the spool meets its sleeve from the first
  // milliseconds, and the stop's damping, which engages at the edge, turns a rounding error in
  // which stage is past it into a step in ẍ_v. The bar is the flat loop's own spread when f_n
  // moves by one part in 1e14 (plus 1e-9 m).
  FlatWithSpool nudged;
  nudged.fn *= 1.0 + 1e-14;
  const auto flat_nudged = nudged.positions(1e-5, 8.0, 100);
  const std::vector<double> lib8(lib.y.begin(), lib.y.begin() + 8001), flat8(flat.begin(), flat.begin() + 8001);
  const double spread8 = max_abs_diff(flat8, flat_nudged);
  const double d8 = max_abs_diff(lib8, flat8);
  EXPECT_LT(d8, 1e-9 + 10.0 * spread8) << "max |y_lib − y_flat| over [0, 8] s = " << d8 << " m, the flat loop's own "
                                       << "spread " << spread8 << " m";
  EXPECT_LT(d8, 1e-6);
  // Past it the loop amplifies rounding: the flat loop itself, with f_n changed by one part in
  // 1e14, moves by 11 µm by t = 30 s, and halving its dt moves it by 7.6 µm (measured,
  // docs/fidelity.md). So over 40 s the bar is that sensitivity, not rounding.
  const double d = max_abs_diff(lib.y, flat);
  EXPECT_LT(d, 3e-5) << "max |y_lib − y_flat| = " << d << " m";
  // And the valve is really in the loop: the tracking differs from the paper's plant by far more.
  Trace paper;
  ASSERT_EQ(ehs::run_scenario(ehs::paper_scenario(true), paper).sim.status, ehs::SimStatus::ok);
  EXPECT_GT(max_abs_diff(paper.y, lib.y), 1e-4);
}

// The sleeve stops a second-order spool (valve_dynamics.hpp). Stepped to u_u, a free spool at
// ζ = 0.7 overshoots by exp(−ζπ/√(1 − ζ²)) = 4.60 % of the step: 4.6 % of u_u from x_v = 0,
// 9.2 % from u_l. With the stop it enters the sleeve by 0.18 % and 0.36 % of u_u (measured with
// this loop) and rests at u_u, where the contact's force is zero; and at a state past the limit
// the rate carries the contact's −ω_c²(x_v − u_u) − 2ω_c ẋ_v, ω_c = 20 ω_v, by hand.
TEST(RigPhysics, TheSleeveStopsASecondOrderSpool) {
  ActuatorParams p;
  p.valve_natural_frequency_hz = 43.6;
  p.valve_damping_ratio = 0.7;
  const ehs::SecondOrderSpool<> spool(p);
  const double u_u = p.spool.upper_m;
  // RK4 at 1 µs over 0.1 s (the spool's period is 23 ms): {max x_v, final x_v, final ẋ_v}.
  const auto step = [&](double x0, double u) {
    double x[2] = {x0, 0.0}, k[4][2], t[2];
    double peak = x0, trough = x0;
    const double dt = 1e-6;
    for (int n = 0; n < 100000; ++n) {
      spool.rates(u, x, k[0]);
      for (int i = 0; i < 2; ++i) t[i] = x[i] + 0.5 * dt * k[0][i];
      spool.rates(u, t, k[1]);
      for (int i = 0; i < 2; ++i) t[i] = x[i] + 0.5 * dt * k[1][i];
      spool.rates(u, t, k[2]);
      for (int i = 0; i < 2; ++i) t[i] = x[i] + dt * k[2][i];
      spool.rates(u, t, k[3]);
      for (int i = 0; i < 2; ++i) x[i] += dt / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
      peak = std::max(peak, x[0]);
      trough = std::min(trough, x[0]);
    }
    return std::array<double, 4>{peak, trough, x[0], x[1]};
  };
  const double free_overshoot = std::exp(-0.7 * std::numbers::pi / std::sqrt(1 - 0.49));
  EXPECT_NEAR(free_overshoot, 0.0460, 1e-4);
  const auto from_zero = step(0.0, u_u);
  EXPECT_GT(from_zero[0], u_u);                        // it does reach the sleeve,
  EXPECT_LT(from_zero[0], u_u * (1 + 0.0025));         // and stops there (0.18 %), not at 4.6 %
  EXPECT_NEAR(from_zero[2], u_u, 1e-12);
  EXPECT_NEAR(from_zero[3], 0.0, 1e-9);
  const auto whole = step(p.spool.lower_m, u_u);
  EXPECT_LT(whole[0], u_u * (1 + 0.005));              // 0.36 %, not 9.2 %
  const auto down = step(0.0, p.spool.lower_m);        // and the lower stop alike
  EXPECT_GT(down[1], p.spool.lower_m * (1 + 0.0025));
  EXPECT_LT(down[1], p.spool.lower_m);
  // The rate past u_u, by hand: x_v = 8 mm, ẋ_v = 0.1 m/s, u = u_u.
  const double w = 2 * std::numbers::pi * 43.6, wc = 20 * w;
  const double x[2] = {8e-3, 0.1};
  double dx[2];
  spool.rates(u_u, x, dx);
  EXPECT_EQ(dx[0], 0.1);
  const double by_hand = w * w * (u_u - 8e-3) - 2 * 0.7 * w * 0.1 - wc * wc * (8e-3 - u_u) - 2 * wc * 0.1;
  EXPECT_NEAR(dx[1] / by_hand, 1.0, 1e-12);
  // Inside the travel the contact is absent.
  const double inside[2] = {7.8e-3, 0.1};
  spool.rates(u_u, inside, dx);
  EXPECT_NEAR(dx[1], w * w * (u_u - 7.8e-3) - 2 * 0.7 * w * 0.1, 1e-9);
}

TEST(RigPhysics, TwoChamberCylinderReducesToEquation2) {
  // A_A = A_B = A_p, V_A = V_B = V_t/2 held, C_i = C_tl, C_e = 0: p_L = p_A − p_B obeys eq. (2)
  // exactly (two_chamber.hpp), p_A + p_B = p_s stays (its rate is 0 there).
  // One integrator for both (rk4 at dt): "auto" would pick a different one for each plant.
  ehs::Scenario paper = ehs::paper_scenario(true);
  paper.sim.integrator = ehs::integrator_of<ehs::Rk4Integrator>();
  ehs::Scenario two = paper;
  ActuatorParams& p = two.plant;
  p.cylinder = ehs::CylinderModel::of<ehs::TwoChamberCylinder<>>();
  p.area_a_m2 = p.area_b_m2 = p.piston_area_m2;
  p.constant_volumes = true;
  p.dead_volume_a_m3 = p.dead_volume_b_m3 = p.half_volume_m3 / 2.0;
  p.internal_leakage_m3_s_pa = p.leakage_m3_s_pa;
  p.external_leakage_m3_s_pa = 0.0;
  Trace a, b;
  ASSERT_EQ(ehs::run_scenario(paper, a).sim.status, ehs::SimStatus::ok);
  ASSERT_EQ(ehs::run_scenario(two, b).sim.status, ehs::SimStatus::ok);
  ASSERT_EQ(a.y.size(), b.y.size());
  EXPECT_LT(max_abs_diff(a.y, b.y), 1e-9);
  EXPECT_LT(max_abs_diff(a.p_L, b.p_L), 1.0);  // Pa, of p_L up to 1.5e5
  // Not a reduction by accident: volumes that change with y move the answer.
  two.plant.constant_volumes = false;
  Trace c;
  ASSERT_EQ(ehs::run_scenario(two, c).sim.status, ehs::SimStatus::ok);
  EXPECT_GT(max_abs_diff(a.y, c.y), 1e-8);
}

ActuatorParams rig() {
  ActuatorParams p;
  p.cylinder = ehs::CylinderModel::of<ehs::TwoChamberCylinder<>>();
  p.area_a_m2 = 2.0106e-4;
  p.area_b_m2 = 1.2252e-4;
  p.stroke_m = 0.08;
  return p;
}

TEST(RigPhysics, ChambersStartAtRestForTheInitialLoadPressure) {
  const RigActuator plant(rig());
  const auto x = plant.initial({0.01, 0.0, 3e5});
  const double a = 1.2252e-4 / 2.0106e-4;
  // By hand: p_A = (p_L + α p_T + α³ p_s)/(1 + α³), p_T = 0; p_B = (p_A − p_L)/α.
  const double p_A = (3e5 + a * a * a * 40e5) / (1 + a * a * a);
  EXPECT_NEAR(x[2], p_A, 1e-6);
  EXPECT_NEAR(x[3], (p_A - 3e5) / a, 1e-6);
  EXPECT_NEAR(plant.measure(x).p_L_pa, 3e5, 1e-6);
  // At rest: the edges' flows are in the area ratio (Q_B = α Q_A), so a moving piston keeps them.
  EXPECT_NEAR(std::sqrt(x[3]), a * std::sqrt(40e5 - x[2]), 1e-9 * std::sqrt(x[3]));
}

TEST(RigPhysics, SpoolRatesAreTheFilters) {
  ActuatorParams p;
  p.valve_dynamics = ehs::ValveDynamics::of<ehs::FirstOrderSpool<>>();
  p.valve_time_constant_s = 2e-3;
  RigActuator first(p);
  constexpr std::size_t xv = RigActuator::kSpoolAt;  // x_v, then ẋ_v
  RigActuator::StateVector x{};
  x[0] = 0.01;
  x[xv] = 1e-3;
  RigActuator::StateVector dx{};
  first.derivatives(0.0, x, 0.02, dx);  // u beyond u_u: the drive limits it to 7.9 mm first
  EXPECT_NEAR(dx[xv], (7.9e-3 - 1e-3) / 2e-3, 1e-9);
  EXPECT_EQ(dx[xv + 1], 0.0);
  p.valve_dynamics = ehs::ValveDynamics::of<ehs::SecondOrderSpool<>>();
  p.valve_natural_frequency_hz = 50.0;
  p.valve_damping_ratio = 0.5;
  RigActuator second(p);
  x[xv + 1] = 0.3;
  second.derivatives(0.0, x, 4e-3, dx);
  const double w = 2 * std::numbers::pi * 50.0;
  EXPECT_NEAR(dx[xv], 0.3, 1e-12);
  EXPECT_NEAR(dx[xv + 1], w * w * (4e-3 - 1e-3) - 2 * 0.5 * w * 0.3, 1e-6);
  // The flow reads the spool clamped to its travel: a spool state past u_u meters as u_u.
  x = {};
  x[0] = 0.01;
  x[2] = 1e5;
  x[xv] = 9e-3;
  second.derivatives(0.0, x, 0.0, dx);
  RigActuator::StateVector at_limit = x;
  at_limit[xv] = 7.9e-3;
  RigActuator::StateVector dx_limit{};
  second.derivatives(0.0, at_limit, 0.0, dx_limit);
  EXPECT_EQ(dx[2], dx_limit[2]);
  // By hand, eq. (2) at x_v = u_u: ṗ_L = 4β/V_t (C_d ω u_u √((p_s − p_L)/ρ) − C_tl p_L).
  const double q = 0.62 * 2.04e-5 * 7.9e-3 * std::sqrt((40e5 - 1e5) / 850.0);
  EXPECT_NEAR(dx[2], 4 * 7e8 / 1.74e-5 * (q - 2.5e-11 * 1e5), 1e-6 * std::abs(dx[2]));
}

// The friction law's slope (the friction feed-forward's rate, robust_nn_backstepping.hpp)
// against central differences of the force, on both sides of the Stribeck bump and in the
// regularisation band.
TEST(RigPhysics, StribeckFrictionSlopeIsTheForcesDerivative) {
  const ehs::StribeckFriction<> f(100.0, 60.0, 0.01, 1e-4);
  for (const double v : {-0.05, -0.01, -3e-3, -2e-4, -5e-5, 0.0, 5e-5, 2e-4, 3e-3, 0.01, 0.05}) {
    const double h = 1e-9;
    const double fd = (f.force_n(v + h) - f.force_n(v - h)) / (2.0 * h);
    EXPECT_NEAR(f.force_slope_n_s_m(v), fd, 1e-5 * std::max(1.0, std::abs(fd))) << "v = " << v;
  }
  // At ẏ = 0 it is (F_S)/v_reg = 1e6 N·s/m; far out, where the bump and the tanh are flat, 0.
  EXPECT_NEAR(f.force_slope_n_s_m(0.0), 100.0 / 1e-4, 1e-6);
  EXPECT_NEAR(f.force_slope_n_s_m(1.0), 0.0, 1e-9);
  EXPECT_EQ(ehs::NoFriction<>::force_slope_n_s_m(0.3), 0.0);
}

TEST(RigPhysics, StribeckFrictionByHand) {
  ActuatorParams p;
  p.friction = ehs::FrictionModel::of<ehs::StribeckFriction<>>();
  p.static_friction_n = 100.0;
  p.coulomb_friction_n = 60.0;
  p.stribeck_velocity_m_s = 0.01;
  p.friction_regularisation_m_s = 1e-4;
  const RigActuator plant(p);
  EXPECT_EQ(plant.friction_force_n(0.0), 0.0);
  // At ẏ = v_S: F_C + (F_S − F_C)/e, times tanh(100) = 1 to double precision.
  EXPECT_NEAR(plant.friction_force_n(0.01), 60.0 + 40.0 / std::numbers::e, 1e-9);
  EXPECT_NEAR(plant.friction_force_n(-0.01), -(60.0 + 40.0 / std::numbers::e), 1e-9);
  EXPECT_NEAR(plant.friction_force_n(1.0), 60.0, 1e-9);  // fast: Coulomb only
  EXPECT_NEAR(plant.friction_force_n(1e-4), (60.0 + 40.0 * std::exp(-1e-4)) * std::tanh(1.0), 1e-9);
  // In the force balance: m ÿ = −b ẏ − F_f at rest pressure 0.
  RigActuator::StateVector x{0.01, 0.01, 0.0, 0.0, 0.0, 0.0}, dx{};
  plant.derivatives(0.0, x, 0.0, dx);
  EXPECT_NEAR(dx[1], (-2200.0 * 0.01 - (60.0 + 40.0 / std::numbers::e)) / 3.0, 1e-9);
}

// The plant alone, RK4 at dt, u held: the last state.
template <class Plant>
typename Plant::StateVector hold(const Plant& plant, typename Plant::StateVector x, double u, double T, double dt,
                                 double* y_max = nullptr, double* y_min = nullptr) {
  using X = typename Plant::StateVector;
  const long n = std::lround(T / dt);
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    X k1, k2, k3, k4, tmp;
    plant.derivatives(t, x, u, k1);
    for (std::size_t j = 0; j < x.size(); ++j) tmp[j] = x[j] + 0.5 * dt * k1[j];
    plant.derivatives(t + 0.5 * dt, tmp, u, k2);
    for (std::size_t j = 0; j < x.size(); ++j) tmp[j] = x[j] + 0.5 * dt * k2[j];
    plant.derivatives(t + 0.5 * dt, tmp, u, k3);
    for (std::size_t j = 0; j < x.size(); ++j) tmp[j] = x[j] + dt * k3[j];
    plant.derivatives(t + dt, tmp, u, k4);
    for (std::size_t j = 0; j < x.size(); ++j) x[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    if (y_max != nullptr) *y_max = std::max(*y_max, x[0]);
    if (y_min != nullptr) *y_min = std::min(*y_min, x[0]);
  }
  return x;
}

TEST(RigPhysics, EndStopsHoldThePistonInsideTheStroke) {
  ActuatorParams p = rig();
  p.end_stops = true;
  const RigActuator plant(p);
  // The valve wide open for 1 s: at the paper's ~15 mm/s no-load speed the piston reaches
  // y = L = 80 mm from 40 mm and rests there, pressed by A_A p_A − A_B p_B ≤ A_A p_s = 804 N,
  // which the stop holds within 804 N / 1e8 N/m ≈ 8 µm.
  double y_max = 0.0;
  const auto x = hold(plant, plant.initial({0.04, 0.0, 0.0}), 7.9e-3, 4.0, 1e-5, &y_max);
  EXPECT_LT(y_max, 0.08 + 2.01e-4 * 40e5 / 1e8 + 1e-6);
  EXPECT_GT(x[0], 0.08 - 1e-5);
  EXPECT_NEAR(x[1], 0.0, 1e-6);
  // Without the stops the same command drives it past its end.
  p.end_stops = false;
  const RigActuator free_plant(p);
  double y_free = 0.0;
  (void)hold(free_plant, free_plant.initial({0.04, 0.0, 0.0}), 7.9e-3, 4.0, 1e-5, &y_free);
  EXPECT_GT(y_free, 0.081);
  // The stop at 0 pushes, never pulls: a piston leaving it is free.
  EXPECT_GT(plant.stop_force_n(-1e-6, 0.0), 0.0);
  EXPECT_EQ(plant.stop_force_n(-1e-6, 1.0), 0.0);
  EXPECT_LT(plant.stop_force_n(0.08 + 1e-6, 0.0), 0.0);
  EXPECT_EQ(plant.stop_force_n(0.04, 5.0), 0.0);
}

TEST(RigPhysics, PressureLimitsCapTheChambers) {
  ActuatorParams p = rig();
  p.pressure_limits = true;
  p.end_stops = true;
  p.internal_leakage_m3_s_pa = 0.0;  // the paper's C_tl would refill B faster than it empties
  const RigActuator plant(p);
  // Valve closed, a 2 kN load pushing the piston in: chamber A would need 2000/A_A ≈ 99 bar;
  // its relief valve (50 bar, 2e-11 m³/(s·Pa)) lets it retract instead, at about
  // Q_r/A_A; p_A stays near the set pressure: below it + the flow's excess (A_A v/G).
  p.load_force_n = 2000.0;
  const RigActuator loaded(p);
  auto x = loaded.initial({0.04, 0.0, 0.0});
  double p_A_max = 0.0;
  for (int k = 0; k < 50; ++k) {
    x = hold(loaded, x, 0.0, 0.01, 1e-6);
    p_A_max = std::max(p_A_max, x[2]);
  }
  const double v_ss = (2000.0 / 2.0106e-4 - 50e5) * 2e-11 / 2.0106e-4;  // an upper bound of |ẏ|
  EXPECT_LT(p_A_max, 50e5 + 2.0106e-4 * v_ss / 2e-11 + 1e5);
  EXPECT_GT(p_A_max, 50e5);
  EXPECT_LT(x[0], 0.04 - 1e-3);  // it has retracted
  // Cavitation: a chamber at the floor stops emptying. Retracting fast, chamber B grows
  // (V_B = V_B0 + A_B (L − y)) and its pressure would fall on below the floor.
  RigActuator::StateVector at_floor = plant.initial({0.04, 0.0, 0.0});
  at_floor[3] = p.cavitation_pressure_pa;
  at_floor[1] = -0.05;
  RigActuator::StateVector dx{};
  plant.derivatives(0.0, at_floor, 0.0, dx);
  EXPECT_EQ(dx[3], 0.0);
  // What still flows out opens B's void: by hand, valve closed and no leakage, V̇_vB = −Q_B =
  // A_B |ẏ| = 1.2252e-4 · 0.05 m³/s; A's void stays shut.
  constexpr std::size_t void_A = RigActuator::kCylinderAt + 2;
  constexpr std::size_t void_B = RigActuator::kCylinderAt + 3;
  EXPECT_NEAR(dx[void_B], 1.2252e-4 * 0.05, 1e-12 * 1.2252e-4 * 0.05);
  EXPECT_EQ(dx[void_A], 0.0);
  ActuatorParams unlimited = p;
  unlimited.pressure_limits = false;
  const RigActuator plain(unlimited);
  RigActuator::StateVector dx_plain{};
  plain.derivatives(0.0, at_floor, 0.0, dx_plain);
  EXPECT_LT(dx_plain[3], -1e6);  // Pa/s
  // Half a band above the floor the emptying rate is halved (3x² − 2x³ at x = 1/2).
  at_floor[3] = p.cavitation_pressure_pa + 0.5 * p.pressure_band_pa;
  plant.derivatives(0.0, at_floor, 0.0, dx);
  plain.derivatives(0.0, at_floor, 0.0, dx_plain);
  EXPECT_NEAR(dx[3], 0.5 * dx_plain[3], 1e-9 * std::abs(dx_plain[3]));
  EXPECT_EQ(dx_plain[void_B], 0.0);  // without limits a void never opens
}

// A chamber that cavitated keeps the memory of its void: its pressure rises only once the
// inflow has refilled the oil it lost. Chamber B at the floor with a void of 4.9 cm³, the
// valve closed and the piston held, refilled by the leakage across the piston from chamber A,
// whose dead volume is made so large (1 m³) that p_A stays at 20 bar: the inflow is then
// Q = C_i (p_A − p_cav) and, by hand, the void closes at t* = V_v0 / Q = 4.9e-6 / (1e-11 ·
// 20.95e5) = 0.2339 s. Until then p_B holds at the floor; a floor without memory (the void
// forgotten) lets it rise at once, in about a millisecond to a bar.
TEST(RigPhysics, ACavitatedChamberRecoversOnlyOnceItsVoidIsRefilled) {
  ActuatorParams p = rig();
  p.pressure_limits = true;
  p.dead_volume_a_m3 = 1.0;
  p.internal_leakage_m3_s_pa = 1e-11;
  p.external_leakage_m3_s_pa = 0.0;
  const RigActuator plant(p);
  RigActuator::StateVector x = plant.initial({0.04, 0.0, 0.0});
  constexpr std::size_t p_A = RigActuator::kCylinderAt, p_B = p_A + 1, void_B = p_A + 3;
  x[p_A] = 20e5;
  x[p_B] = p.cavitation_pressure_pa;
  x[void_B] = 4.9e-6;
  const double q = 1e-11 * (20e5 - p.cavitation_pressure_pa);
  const double t_star = 4.9e-6 / q;
  EXPECT_NEAR(t_star, 0.2339, 1e-4);
  // The piston held (as the end stop of a pushed piston would): ẏ = 0 and no force balance.
  const auto held = [&](RigActuator::StateVector s, double T) {
    const double dt = 1e-5;
    for (long i = 0; i < std::lround(T / dt); ++i) {
      RigActuator::StateVector k1, k2, k3, k4, tmp;
      const auto rates = [&](const RigActuator::StateVector& a, RigActuator::StateVector& d) {
        plant.derivatives(0.0, a, 0.0, d);
        d[0] = d[1] = 0.0;
      };
      rates(s, k1);
      for (std::size_t j = 0; j < s.size(); ++j) tmp[j] = s[j] + 0.5 * dt * k1[j];
      rates(tmp, k2);
      for (std::size_t j = 0; j < s.size(); ++j) tmp[j] = s[j] + 0.5 * dt * k2[j];
      rates(tmp, k3);
      for (std::size_t j = 0; j < s.size(); ++j) tmp[j] = s[j] + dt * k3[j];
      rates(tmp, k4);
      for (std::size_t j = 0; j < s.size(); ++j) s[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    return s;
  };
  const auto before = held(x, 0.9 * t_star);
  EXPECT_LT(before[p_B], p.cavitation_pressure_pa + p.pressure_band_pa);  // still at the floor
  EXPECT_NEAR(before[void_B], 0.1 * 4.9e-6, 0.01 * 4.9e-6);              // a tenth of it left
  const auto after = held(before, 0.2 * t_star);
  EXPECT_GT(after[p_B], 1e5);                                            // refilled: it rises
  EXPECT_LT(after[void_B], 1e-3 * 4.9e-6);
  // Without the void's memory, the same start leaves the floor at once.
  RigActuator::StateVector forgotten = x;
  forgotten[void_B] = 0.0;
  EXPECT_GT(held(forgotten, 0.01)[p_B], 1e5);
}

// Every spool with every cylinder (plant_components.hpp): the plant fills the places of its
// components, names them as they do, leaves the others at rate 0, and reads p_L through its
// cylinder. Expected by hand from each component's equation.
TEST(RigPhysics, EachSpoolWithEachCylinderFillsItsOwnPlaces) {
  for (const ehs::ValveDynamics spool : ehs::ValveDynamics::all()) {
    for (const ehs::CylinderModel cylinder : ehs::CylinderModel::all()) {
      SCOPED_TRACE(std::string(spool.name()) + " + " + std::string(cylinder.name()));
      ActuatorParams p;
      p.valve_dynamics = spool;
      p.cylinder = cylinder;
      p.friction = ehs::FrictionModel::of<ehs::StribeckFriction<>>();  // so that even no spool and eq. (2) is a rig
      const RigActuator plant(p);
      const std::size_t n_cyl = cylinder.info().num_states, n_spool = spool.info().num_states;
      std::vector<std::size_t> expect{0, 1};
      for (std::size_t i = 0; i < n_cyl; ++i) expect.push_back(RigActuator::kCylinderAt + i);
      for (std::size_t i = 0; i < n_spool; ++i) expect.push_back(RigActuator::kSpoolAt + i);
      const ehs::UsedStates used = plant.used_states();
      EXPECT_EQ(std::vector<std::size_t>(used.begin(), used.end()), expect);
      const bool chambers = cylinder.is<ehs::TwoChamberCylinder<>>();
      EXPECT_EQ(plant.state(RigActuator::kCylinderAt).name, chambers ? "p_A" : "p_L");
      if (n_spool > 0) {
        EXPECT_EQ(plant.state(RigActuator::kSpoolAt).name, "x_v");
      }
      EXPECT_EQ(plant.records(ehs::ComponentColumns::chambers), chambers);
      EXPECT_EQ(plant.records(ehs::ComponentColumns::spool), n_spool > 0);

      // p_L = 12 bar at rest: the cylinder's states for it, read back through the cylinder.
      RigActuator::StateVector x = plant.initial({0.02, 0.0, 12e5});
      EXPECT_NEAR(plant.load_pressure(x), 12e5, 1e-9 * 12e5);
      if (chambers) {
        EXPECT_NEAR(x[2] - (p.area_b_m2 / p.area_a_m2) * x[3], 12e5, 1e-9 * 12e5);
      }
      x[1] = 0.01;
      for (std::size_t i = 0; i < n_spool; ++i) x[RigActuator::kSpoolAt + i] = 1e-3;
      RigActuator::StateVector dx{};
      dx.fill(123.0);
      plant.derivatives(0.0, x, 2e-3, dx);
      for (std::size_t i = 0; i < RigActuator::kNumStates; ++i) {
        if (std::find(expect.begin(), expect.end(), i) == expect.end()) {
          EXPECT_EQ(dx[i], 0.0) << "unused place " << i;
        }
      }
      EXPECT_EQ(dx[0], 0.01);
      // The spool's rate from its equation (u = 2 mm, x_v = 1 mm, ẋ_v = 1 mm/s).
      const double w = 2 * std::numbers::pi * p.valve_natural_frequency_hz;
      if (spool.is<ehs::FirstOrderSpool<>>()) {
        EXPECT_DOUBLE_EQ(dx[RigActuator::kSpoolAt], (2e-3 - 1e-3) / p.valve_time_constant_s);
      } else if (spool.is<ehs::SecondOrderSpool<>>()) {
        EXPECT_DOUBLE_EQ(dx[RigActuator::kSpoolAt], 1e-3);
        EXPECT_DOUBLE_EQ(dx[RigActuator::kSpoolAt + 1],
                         w * w * (2e-3 - 1e-3) - 2 * p.valve_damping_ratio * w * 1e-3);
      }
      // The paper's cylinder: ṗ_L of eq. (2) with the metering spool (2 mm without dynamics, 1 mm
      // with), by hand.
      if (!chambers) {
        const double x_v = n_spool > 0 ? 1e-3 : 2e-3;
        const double q = p.discharge_coeff * p.area_gradient_m * x_v *
                         std::sqrt((p.supply_pressure_pa - x[2]) / p.oil_density_kg_m3);
        const double dp =
            4 * p.bulk_modulus_pa / p.half_volume_m3 * (-p.piston_area_m2 * 0.01 - p.leakage_m3_s_pa * x[2] + q);
        EXPECT_NEAR(dx[2], dp, 1e-9 * std::abs(dp));
      }
    }
  }
}

TEST(RigPhysics, TheDefaultPlantIsThePapers) {
  EXPECT_TRUE(ActuatorParams{}.is_paper_plant());
  EXPECT_TRUE(std::holds_alternative<ehs::Actuator>(ehs::make_plant(ActuatorParams{})));
  EXPECT_TRUE(std::holds_alternative<RigActuator>(ehs::make_plant(rig())));
}

}  // namespace
