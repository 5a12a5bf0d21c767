// The loop's margins (ehs/freq/margins.hpp) against an independent computation: the PID on
// the paper's plant at rest, where L(s) = C(s) P(s) is written here by hand from eqs. (1)-(2)
// and the PID's law, and its crossings and peaks found by a brute-force grid and bisection of
// that closed form, with no difference Jacobian, no state space and no LU. And the break
// itself: closing the broken loop gives the closed loop's A.
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/sim/operating_point.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/freq/margins.hpp"
#include "ehs/freq/report.hpp"
#include "ehs/freq/state_space.hpp"
#include "ehs/io/scenario_file.hpp"

namespace ehs::freq {
namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

Scenario pid_scenario() {
  Scenario s;
  s.controller_type = ControllerType::of<Pid>();
  PidConfig& c = s.config<PidConfig>();
  c.k_p = 75.0;
  c.k_i = 3000.0;
  c.k_d = 0.002;  // the derivative and its filter in the loop too
  c.derivative_filter_rad_s = 2000.0;
  return s;
}

// L(s) = C(s) P(s) at rest (p_L = 0, x_v = 0: ∂Q/∂x_v = C_d ω √(p_s/ρ), ∂Q/∂p_L = 0):
//   P(s) = A g K_q / ((m s² + b s + k)(s + g C_tl) + g A² s),   g = 4 β_e / V_t
//   C(s) = K_p + K_i/s + K_d N s/(s + N)
cd loop_by_hand(const Scenario& s, double f_hz) {
  const ActuatorParams& p = s.plant;
  const PidConfig& c = s.config<PidConfig>();
  const cd jw(0.0, 2.0 * kPi * f_hz);
  const double g = 4.0 * p.bulk_modulus_pa / p.half_volume_m3;
  const double kq = p.discharge_coeff * p.area_gradient_m * std::sqrt(p.supply_pressure_pa / p.oil_density_kg_m3);
  const double a = p.piston_area_m2;
  const cd plant = a * g * kq /
                   ((p.mass_kg * jw * jw + p.damping_n_s_m * jw + p.stiffness_n_m) * (jw + g * p.leakage_m3_s_pa) +
                    g * a * a * jw);
  const double n = c.derivative_filter_rad_s;
  const cd law = c.k_p + c.k_i / jw + c.k_d * n * jw / (jw + n);
  return law * plant;
}

double bisect_log(const std::function<double(double)>& g, double a, double b) {
  for (int i = 0; i < 200; ++i) {
    const double m = std::sqrt(a * b);
    if ((g(m) < 0.0) == (g(a) < 0.0)) {
      a = m;
    } else {
      b = m;
    }
  }
  return std::sqrt(a * b);
}

TEST(LoopMargins, ThePidOnThePaperPlantIsTheHandWrittenLoop) {
  const Scenario s = pid_scenario();
  const LinearizationReport r = run_linearize(s, {"y=0.028,v=0", 0.01, 1e6, 20});
  const LoopMargins& m = r.margins;

  // L(jω) itself, at every frequency of the report.
  for (std::size_t i = 0; i < r.f_hz.size(); ++i) {
    const cd want = loop_by_hand(s, r.f_hz[i]);
    EXPECT_LT(std::abs(r.loop_bode[i] - want), 1e-6 * std::abs(want)) << "f = " << r.f_hz[i] << " Hz";
  }

  // The crossings, from the closed form: a grid of 2000 a decade, then bisection.
  std::vector<double> f;
  for (double lf = -2.0; lf <= 6.0; lf += 1.0 / 2000.0) f.push_back(std::pow(10.0, lf));
  double fc = 0.0, fp = 0.0;
  std::size_t crossings = 0;
  for (std::size_t i = 0; i + 1 < f.size(); ++i) {
    const double a = std::abs(loop_by_hand(s, f[i])) - 1.0, b = std::abs(loop_by_hand(s, f[i + 1])) - 1.0;
    if ((a < 0.0) != (b < 0.0)) {
      fc = bisect_log([&](double x) { return std::abs(loop_by_hand(s, x)) - 1.0; }, f[i], f[i + 1]);
      ++crossings;
    }
    const cd la = loop_by_hand(s, f[i]), lb = loop_by_hand(s, f[i + 1]);
    if ((la.imag() < 0.0) != (lb.imag() < 0.0) && la.real() < 0.0) {
      fp = bisect_log([&](double x) { return loop_by_hand(s, x).imag(); }, f[i], f[i + 1]);
    }
  }
  ASSERT_EQ(crossings, 1u);
  ASSERT_GT(fp, 0.0) << "the hand-written loop has no phase crossover";
  const double pm = 180.0 + std::arg(loop_by_hand(s, fc)) * 180.0 / kPi;
  const double gm = -20.0 * std::log10(std::abs(loop_by_hand(s, fp)));
  EXPECT_NEAR(m.phase_margin_f_hz / fc, 1.0, 1e-6);
  EXPECT_NEAR(m.phase_margin_deg, pm, 1e-4);
  EXPECT_NEAR(m.gain_margin_f_hz / fp, 1.0, 1e-6);
  EXPECT_NEAR(m.gain_margin_db, gm, 1e-4);

  // The peaks, as the grid's largest values (2000 a decade: within 1e-5 of the peak).
  double ms = 0.0, mt = 0.0, st = 0.0;
  for (const double x : f) {
    const cd l = loop_by_hand(s, x);
    ms = std::max(ms, 1.0 / std::abs(1.0 + l));
    mt = std::max(mt, std::abs(l / (1.0 + l)));
    st = std::max(st, std::abs((1.0 - l) / (1.0 + l)));
  }
  EXPECT_NEAR(m.peak_sensitivity / ms, 1.0, 1e-5);
  EXPECT_NEAR(m.peak_complementary / mt, 1.0, 1e-5);
  EXPECT_NEAR(m.disk_alpha, 2.0 / st, 1e-5 * m.disk_alpha);
  // The symmetric disk's margins from α (Seiler et al. 2020): its phase margin lies below the
  // classical one, and its gain range inside the classical gain margin.
  EXPECT_NEAR(m.disk_phase_deg, 2.0 * std::atan(m.disk_alpha / 2.0) * 180.0 / kPi, 1e-12);
  EXPECT_LE(m.disk_phase_deg, m.phase_margin_deg);
  EXPECT_LE(m.disk_gain_high_db, m.gain_margin_db);
  EXPECT_TRUE(m.closed_loop_stable);
  EXPECT_EQ(m.open_loop_unstable_poles, 0u);
}

// Closing the broken loop (A + B C) gives the closed loop's eigenvalues: the break is at the
// plant's input and nowhere else. On the paper's plant, with five of the laws.
TEST(LoopMargins, ClosingTheBrokenLoopGivesTheClosedLoop) {
  for (const char* law : {"pid", "robust_nn_backstepping", "backstepping", "arc", "cf_backstepping"}) {
    Scenario s = pid_scenario();
    s.controller_type = parse_controller_type(law);
    const Linearization lin = linearize_scenario(s, parse_linearize_at("y=0.028,v=0"));
    LinearModel closed = lin.loop_u;
    const std::size_t n = closed.n();
    ASSERT_EQ(n, lin.closed_loop.n()) << law;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < n; ++k) closed.a[i * n + k] += lin.loop_u.b[i] * lin.loop_u.c[k];
    }
    // Entry by entry in the states' scales (row i over s_i, column k times s_k): within 1e-6
    // of the entry, or of 1e-9 of the matrix's largest where the entry is 0 in one of them.
    const auto scaled = [&](const std::vector<double>& a, std::size_t i) {
      return a[i] * closed.states[i % n].scale / closed.states[i / n].scale;
    };
    double largest = 0.0;
    for (std::size_t i = 0; i < n * n; ++i) largest = std::max(largest, std::abs(scaled(lin.closed_loop.a, i)));
    for (std::size_t i = 0; i < n * n; ++i) {
      const double want = scaled(lin.closed_loop.a, i);
      EXPECT_LT(std::abs(scaled(closed.a, i) - want), 1e-6 * std::abs(want) + 1e-9 * largest)
          << law << ": entry (" << i / n << ", " << i % n << ")";
    }
  }
}

// An unstable pole is found beside a boundary layer's: +1e4 /s next to −7e13 /s (the paper's
// relay layer) is unstable, whatever the layer does to the matrix's scale.
TEST(LoopMargins, AnUnstablePoleBesideALayersIsUnstable) {
  LinearModel m;
  m.states = {{"a", "-", 1.0}, {"b", "-", 1.0}, {"c", "-", 1.0}};
  m.a = {-7e13, 0.0, 0.0, 0.0, 1e4, 0.0, 0.0, 0.0, -1.0};
  EXPECT_EQ(unstable_count(poles(m)), 1u);
  m.a[4] = -1e4;
  EXPECT_EQ(unstable_count(poles(m)), 0u);
}

// A loop the law cannot stabilise says so: the PID's gain raised 100 times on the paper's plant.
TEST(LoopMargins, AnUnstableLoopIsCalledUnstable) {
  Scenario s = pid_scenario();
  s.config<PidConfig>().k_p = 7500.0;
  const LinearizationReport r = run_linearize(s, {"y=0.028,v=0", 0.01, 1e6, 20});
  EXPECT_FALSE(r.margins.closed_loop_stable);
  EXPECT_LT(r.margins.gain_margin_db, 0.0) << "the gain margin of a loop 100 times too fast is not negative";
  ASSERT_FALSE(r.margins.notes.empty());
  EXPECT_NE(r.margins.notes.front().find("unstable"), std::string::npos);
}

// The rig's plant without losses (no friction, b = 0, no leakage): eq. (1') and the chambers'
// continuity give A[ẏ, p_A] = A_A/m, A[ẏ, p_B] = −A_B/m, and a lossless oscillation of the
// piston on its two oil springs at ω = √(β_e/m · (A_A²/V_A + A_B²/V_B)), V_A = V_A0 + A_A y,
// V_B = V_B0 + A_B (L − y) (Merritt 1967, §6.2, for the asymmetric cylinder). The p_B column
// is linear in p_B: at the finest steps it was rounding (−4.069e-5 for −4.084e-5, 1412.8 rad/s
// for 1413.45 at 40 mm), and the coarsest step at which it agrees with itself is taken now.
TEST(Equilibria, TheLosslessRigOscillatesOnItsTwoOilSprings) {
  const std::vector<io::Override> lossless{"friction.model=\"none\"", "plant.damping_n_s_m=0",
                                           "plant.internal_leakage_m3_s_pa=0", "plant.external_leakage_m3_s_pa=0"};
  const Scenario s =
      io::load_scenario(std::filesystem::path(EHS_SOURCE_DIR) / "scenarios" / "rig_servo_valve.toml", lossless);
  const ActuatorParams& q = s.plant;
  for (const double y : {0.01, 0.03, 0.04, 0.07}) {
    SCOPED_TRACE("y = " + std::to_string(y));
    const Linearization lin = linearize_scenario(s, LinearizeAt{LinearizeAt::Kind::position, y});
    const LinearModel& p = lin.plant;
    const auto at = [&](const char* name) {
      for (std::size_t i = 0; i < p.n(); ++i) {
        if (p.states[i].name == name) return i;
      }
      ADD_FAILURE() << "no state " << name;
      return std::size_t{0};
    };
    const double m = q.mass_kg;
    EXPECT_NEAR(p.A(at("y_dot"), at("p_A")) / (q.area_a_m2 / m), 1.0, 1e-12);
    EXPECT_NEAR(p.A(at("y_dot"), at("p_B")) / (-q.area_b_m2 / m), 1.0, 1e-12);
    const double v_a = q.dead_volume_a_m3 + q.area_a_m2 * y;
    const double v_b = q.dead_volume_b_m3 + q.area_b_m2 * (q.stroke_m - y);
    const double omega = std::sqrt(q.bulk_modulus_pa / m *
                                   (q.area_a_m2 * q.area_a_m2 / v_a + q.area_b_m2 * q.area_b_m2 / v_b));
    double found = 0.0;
    for (const Pole& pole : poles(p)) {
      if (std::abs(pole.value.real()) < 1e-6 * omega && pole.value.imag() > 0.0) found = pole.value.imag();
    }
    EXPECT_NEAR(found / omega, 1.0, 1e-9) << found << " rad/s against " << omega;
  }
}

// Every law has an equilibrium at every position of the stroke, on the paper's plant and on
// the rig (two chambers, spool dynamics, friction): found from the static balance, from where
// the loop settles, or carried along the stroke. Each is checked as what it claims: y and v as
// held, and every rate of the closed loop ~0 on its scale.
TEST(Equilibria, EveryLawAtEveryPositionOfTheStroke) {
  for (const char* file : {"paper.toml", "rig_servo_valve.toml"}) {
    const Scenario base = io::load_scenario(std::filesystem::path(EHS_SOURCE_DIR) / "scenarios" / file);
    for (const ControllerType law : ControllerType::all()) {
      Scenario s = base;
      s.controller_type = law;
      for (const double f : {0.06, 0.35, 0.55, 0.7, 0.95}) {
        const double y = f * s.plant.stroke_m;
        SCOPED_TRACE(std::string(file) + " " + std::string(to_string(s.controller_type)) + " y = " + std::to_string(y));
        Linearization lin;
        ASSERT_NO_THROW(lin = linearize_scenario(s, LinearizeAt{LinearizeAt::Kind::position, y}));
        EXPECT_EQ(lin.point.x[0], y);
        EXPECT_EQ(lin.point.x[1], 0.0);
        const auto names = closed_loop_states(ehs::make_plant(s.plant, s.load), ehs::make_controller(s));
        for (std::size_t i = 1; i < lin.point.rates.size(); ++i) {
          EXPECT_LE(std::abs(lin.point.rates[i]) / names[i].scale, 1e-6) << names[i].name;
        }
      }
    }
  }
}

}  // namespace
}  // namespace ehs::freq
