// The relay of eq. (25) integrated by its equivalent control (sliding_system.hpp), checked
// against what does not share its construction: the fine fixed-step solution's own flow, the
// law's virtual pressure differenced along the motion, and the relay law itself.
#include "ehs/core/sim/sliding_system.hpp"
#include "ehs/core/sim/integrator_registry.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/reference/sinusoid.hpp"
#include "ehs/core/sim/closed_loop.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs {
namespace {

using Law = RobustNnBackstepping;
using Sliding = detail::SlidingSystem<Actuator, Law, Sinusoid>;
using Plain = detail::AugmentedSystem<Actuator, Law, Sinusoid>;
using X = Plain::X;

struct Loop {
  Scenario s = paper_scenario(true);
  Actuator plant{s.plant};
  Law law{s.config<RobustNnConfig>(), s.nominal()};
  Sinusoid ref{s.reference.params_of<Sinusoid>()};
  Sliding sliding() const {
    Sliding sys;
    sys.plant = &plant;
    sys.controller = &law;
    sys.reference = &ref;
    return sys;
  }
  Plain plain() const { return Plain{&plant, &law, &ref}; }
};

/// The fast path's state and u at the output times of [0, duration].
struct FastRun {
  std::vector<X> x;
  std::vector<double> u;
};
FastRun fast_run(const Loop& l, double duration_s) {
  SimConfig cfg = l.s.sim;
  cfg.duration_s = duration_s;
  FastRun r;
  simulate_continuous_ros34pw2(l.plant, l.law, l.ref, cfg, [&](const Sample& smp) {
    if (!smp.at_output) return;
    r.x.push_back({smp.x.y_m, smp.x.v_m_s, smp.x.p_L_pa, smp.signals.w_hat});
    r.u.push_back(smp.signals.u_m);
  });
  return r;
}

// dp_Ld/dr (the slope the equivalent control multiplies ṙ by) against a central difference of
// eq. (18) itself, across its boundary layer: at r = 0, at its peak r* = √(2√ξ ε_r/ρ_r)
// = 2.24e-5 m/s, where the slope turns negative beyond it, and far outside.
TEST(SlidingSystem, TheVirtualPressureSlopeIsEquation18s) {
  const Loop l;
  for (const double r : {0.0, 3e-7, -3e-7, 1e-5, 2.2361e-5, -4e-5, 1e-4, 1e-3, -0.05}) {
    const double h = 1e-4 * std::max(std::abs(r), 1e-7);
    const double fd = (l.law.virtual_pressure(r + h) - l.law.virtual_pressure(r - h)) / (2.0 * h);
    EXPECT_NEAR(l.law.virtual_pressure_slope(r), fd, 1e-6 * std::abs(fd) + 1e-3) << "r = " << r;
  }
}

// In the first sliding stretch of the paper run (5.06-5.20 s: z held at 0 while the position
// loop reverses), the spool that a fine rk4 solution applies on average is read off its own
// states: over each 1 ms, Δp_L/Δt = f0 + g·x_v at the interval's mean state (eq. 2 split as
// Actuator::spool_affine_rates), so x_v = (Δp_L/Δt − f0)/g. The sliding path's u, averaged the
// same way, agrees with it to 0.1 % (5.3e-7 m of 4.5e-4 m at dt = 1e-6); the u that
// rk4 records at its steps (stage 1 of a chattering signal) does not, by about 2e-4 m.
TEST(SlidingSystem, ItsSpoolIsTheFineSolutionsChatteringAverage) {
  const Loop l;
  const double duration = 5.2;
  SimConfig fine = l.s.sim;
  fine.integrator = integrator_of<Rk4Integrator>();
  fine.dt_s = 2e-6;
  fine.duration_s = duration;
  std::vector<X> xf;
  std::vector<double> u_recorded;
  simulate_continuous(l.plant, l.law, l.ref, fine, [&](const Sample& smp) {
    if (!smp.at_output) return;
    xf.push_back({smp.x.y_m, smp.x.v_m_s, smp.x.p_L_pa, 0.0});
    u_recorded.push_back(smp.signals.u_m);
  });
  const FastRun fast = fast_run(l, duration);
  ASSERT_EQ(xf.size(), 5201u);
  ASSERT_EQ(fast.u.size(), 5201u);
  double worst = 0.0, worst_recorded = 0.0, largest = 0.0;
  for (std::size_t k = 5061; k <= 5200; ++k) {
    const Actuator::StateVector mid{0.5 * (xf[k][0] + xf[k - 1][0]), 0.5 * (xf[k][1] + xf[k - 1][1]),
                                    0.5 * (xf[k][2] + xf[k - 1][2])};
    Actuator::StateVector f0{};
    double g_pos = 0.0, g_neg = 0.0;
    l.plant.spool_affine_rates(0.0, mid, f0, g_pos, g_neg);
    const double need = (xf[k][2] - xf[k - 1][2]) / 1e-3 - f0[2];
    const double applied = need / (need >= 0.0 ? g_pos : g_neg);
    const double sliding = 0.5 * (fast.u[k] + fast.u[k - 1]);
    const double recorded = 0.5 * (u_recorded[k] + u_recorded[k - 1]);
    worst = std::max(worst, std::abs(sliding - applied));
    worst_recorded = std::max(worst_recorded, std::abs(recorded - applied));
    largest = std::max(largest, std::abs(applied));
  }
  EXPECT_GT(largest, 3e-4);  // the stretch is one of real motion
  EXPECT_LT(worst, 2e-6) << "sliding u against the fine solution's applied spool";
  EXPECT_GT(worst_recorded, 5e-5) << "rk4's recorded u is not its applied spool there";
}

// On the surface (the sliding path's state at 5.1 s, z ≈ 0), the relay's equivalent value
// holds z: ż = ṗ_L − ṗ_Ld, with ṗ_Ld taken by differencing the law's own p_Ld (eq. 18, not
// evaluate_with_relay's) along the motion the system gives, is ≈ 0 next to ṗ_L's own size.
// The relay law at the same state does not hold it.
TEST(SlidingSystem, OnTheSurfaceTheEquivalentRelayHoldsZ) {
  const Loop l;
  const FastRun fast = fast_run(l, 5.1);
  const X x = fast.x.back();
  const double t = 5.1;
  const auto z_at = [&](const X& xs, double ts) {
    ControlSignals sig;
    Law::StateVector dxc{};
    l.law.evaluate(Actuator::measure({xs[0], xs[1], xs[2]}), l.ref.sample(ts), {xs[3]}, dxc, sig);
    return sig.z_pa;
  };
  const auto z_rate = [&](const auto& sys) {
    X d{};
    ControlSignals sig;
    ReferenceSample r;
    sys.eval(x, d, t, sig, r);
    const double tau = 1e-9;
    X xs = x;
    for (std::size_t i = 0; i < xs.size(); ++i) xs[i] += tau * d[i];
    return std::pair{(z_at(xs, t + tau) - z_at(x, t)) / tau, d[2]};
  };
  EXPECT_LT(std::abs(z_at(x, t)), 1.0) << "the state is on the surface";
  const auto [zdot_sliding, pdot_sliding] = z_rate(l.sliding());
  const auto [zdot_relay, pdot_relay] = z_rate(l.plain());
  EXPECT_GT(std::abs(pdot_sliding), 1e3);
  EXPECT_LT(std::abs(zdot_sliding), 1e-3 * std::abs(pdot_sliding)) << "ż = " << zdot_sliding;
  EXPECT_GT(std::abs(zdot_relay), 0.5 * std::abs(pdot_sliding)) << "ż = " << zdot_relay;
}

// Where the spool saturates (the first saturation, 2-3 s), the relay cannot hold z, and the
// sliding system applies the spool the relay law does: both saturated on the same side, so the
// plant's rates are the same.
TEST(SlidingSystem, WhereTheSpoolSaturatesItAppliesTheRelayLawsSpool) {
  const Loop l;
  const FastRun fast = fast_run(l, 3.0);
  const auto& spool = l.s.plant.spool;
  std::size_t compared = 0;
  for (std::size_t k = 2000; k < fast.x.size(); ++k) {
    const X& x = fast.x[k];
    const double t = 1e-3 * static_cast<double>(k);
    X da{}, db{};
    ControlSignals a, b;
    ReferenceSample r;
    l.plain().eval(x, da, t, a, r);
    if (a.u_m < spool.upper_m && a.u_m > spool.lower_m) continue;
    l.sliding().eval(x, db, t, b, r);
    EXPECT_EQ(l.plant.sat(b.u_m), l.plant.sat(a.u_m)) << "t = " << t << ", z = " << a.z_pa;
    // The sliding system forms ṗ_L as f0 + g·sat(u) (Actuator::spool_affine_rates): the same
    // sum in another order, so equal to the rounding of its largest term.
    Actuator::StateVector f0{};
    double g_pos = 0.0, g_neg = 0.0;
    l.plant.spool_affine_rates(t, {x[0], x[1], x[2]}, f0, g_pos, g_neg);
    const double largest = std::max(std::abs(f0[2]), std::max(g_pos, g_neg) * spool.upper_m);
    EXPECT_EQ(db[0], da[0]);
    EXPECT_EQ(db[1], da[1]);
    EXPECT_NEAR(db[2], da[2], 4e-16 * largest) << "t = " << t;
    ++compared;
  }
  EXPECT_GT(compared, 100u);
}

}  // namespace
}  // namespace ehs
