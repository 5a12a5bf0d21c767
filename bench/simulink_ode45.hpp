#pragma once
/// \file The paper's closed loop integrated as a Simulink user of the paper's time most likely
/// integrated it: ode45 (Dormand-Prince 5(4)) with Simulink's defaults, to see whether that
/// explains the paper's window errors (2.27 mm with the NN term, 2.83 mm without;
/// docs/reproduction.md). A study, not a simulator of ehsctl's: `ehsctl run` integrates the same
/// equations to a tolerance of its own.
///
/// What Simulink's defaults are (its documentation, "Solver" pane):
/// - relative tolerance 1e-3;
/// - absolute tolerance "auto": 1e-6 at first, then for each state the largest |x_i| it has
///   reached times the relative tolerance (read here as max(1e-6, rtol · max|x_i|));
/// - a step accepted when every state's error estimate is within max(rtol |x_i|, atol_i);
/// - maximum step (t_f − t_0)/50 = 0.8 s, initial step "auto";
/// - zero-crossing detection on the blocks that have it: each such block's mode (the sign of a
///   Sign block, the region of a Saturation block, the branch of an Abs block) is held fixed
///   through a step's stages, a change of its zero-crossing signal within a step is located,
///   the step is cut there, and the mode switches at the start of the next step;
/// - output at the major steps (refine factor 1), from which a scope or To Workspace block
///   takes the error whose maximum the paper's table reports.
///
/// The loop is eqs. (1)-(2) and (11)-(27) as ehsctl's law has them (its smooth pieces are the
/// library's own: RobustNnBackstepping::virtual_pressure, activation). The blocks a Simulink
/// diagram of it has zero crossings on: the Sign in θ_z0 = √(p_s − sgn(v) p_L), the Saturation
/// on u, the Sign in eq. (2)'s sgn(sat(u)) and, as an option, the Abs in |z| of eqs. (25) and
/// (27) (a diagram may form it in a Fcn block instead, without one). |r|_ξ = √(r² + ξ) − √ξ has
/// none.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/reference/reference.hpp"
#include "ehs/core/sim/explicit_pairs.hpp"

namespace ehs::study {

struct SimulinkSettings {
  double rel_tol = 1e-3;
  /// Absolute tolerance; 0: "auto" as above.
  double abs_tol = 0.0;
  double max_step_s = 0.8;           ///< (t_f − t_0)/50 for the paper's 40 s
  bool zc_sign = true;         ///< zero-crossing detection on the two Sign blocks
  bool zc_saturation = true;   ///< on the Saturation block
  bool zc_abs = false;         ///< on the Abs of |z|
  double duration_s = 40.0;
  /// Simulink's "Number of consecutive zero crossings" (1000) past which it stops a run with
  /// an error (its default "Consecutive zero crossings violation").
  std::size_t max_consecutive_crossings = 1000;
  std::size_t max_steps = 20'000'000;  ///< a run that takes more steps is reported as stalled
};

struct SimulinkResult {
  double window_max_abs_error_m = 0.0;  ///< max |e| over [22, 23] s at the major steps (refine 1)
  double window_max_abs_error_1ms_m = 0.0;  ///< the same on a 1 ms grid, from each step's interpolant
  std::size_t steps = 0;
  std::size_t rejected = 0;
  std::size_t zero_crossings = 0;
  /// The longest run of zero crossings closer together than Simulink's default time tolerance
  /// (10 · 128 · eps · max(1, t)): Simulink stops a run past 1000 of them.
  std::size_t longest_consecutive_crossings = 0;
  bool finite = true;
  /// Why the run ended before duration_s (empty: it did not), and when [s].
  const char* stopped = "";
  double stopped_at_s = 0.0;
};

/// The closed loop [y, ẏ, p_L, ŵ] with its blocks' modes.
class PaperLoop {
 public:
  using X = std::array<double, 4>;
  /// The modes: sgn v (θ_z0), the saturation's region (−1, 0, +1), sgn sat(u) (eq. 2), sgn z.
  struct Modes {
    double s_v = 0.0;
    int sat = 0;
    double s_u = 0.0;
    double s_z = 0.0;
  };
  /// The signals whose zero crossings switch the modes, in the order of Modes; the saturation's
  /// two edges are u − u_u and u − u_l.
  using Signals = std::array<double, 5>;

  PaperLoop(const ActuatorParams& plant, const RobustNnConfig& law, const ReferenceSpec& reference,
            const SimulinkSettings& settings)
      : p_(plant), c_(law), law_(law, plant), ref_(reference), s_(settings) {}

  /// ẋ at (t, x) with the modes of the blocks that have zero-crossing detection held, the
  /// others' functions as they are.
  void rates(double t, const X& x, const Modes& md, X& dx, Signals* g = nullptr, double* e_out = nullptr) const {
    const ReferenceSample rs = ref_.sample(t);
    const double e = rs.y_m - x[0];                                   // (11)
    const double r = rs.dy_m_s - x[1] + c_.k_e * e;                   // (12)
    const double z = x[2] - law_.virtual_pressure(r);                 // (18), (16)
    const double abs_z = s_.zc_abs ? md.s_z * z : std::abs(z);
    const double sigma = c_.nn_enabled ? law_.activation(z) : 0.0;
    const double v = -c_.k_z * z - c_.rho_z * c_.rho_z * z / (c_.rho_z * abs_z + c_.eps_z) + x[3] * sigma;  // (25)
    const double s_v = s_.zc_sign ? md.s_v : sgn(v);
    const double theta = std::sqrt(std::max(p_.supply_pressure_pa - s_v * x[2], c_.theta_floor_pa));
    const double u = v / theta;
    const double hi = p_.spool.upper_m, lo = p_.spool.lower_m;
    double us;
    if (s_.zc_saturation) {
      us = md.sat > 0 ? hi : (md.sat < 0 ? lo : u);
    } else {
      us = std::clamp(u, lo, hi);
    }
    const double s_u = s_.zc_sign ? md.s_u : sgn(us);
    const double flow = p_.discharge_coeff * p_.area_gradient_m * us *
                        std::sqrt(std::max(p_.supply_pressure_pa - s_u * x[2], 0.0) / p_.oil_density_kg_m3);
    dx[0] = x[1];
    dx[1] = (-p_.damping_n_s_m * x[1] - p_.stiffness_n_m * x[0] + p_.piston_area_m2 * x[2] - p_.load_force_n) /
            p_.mass_kg;                                               // (1)
    dx[2] = 4.0 * p_.bulk_modulus_pa / p_.half_volume_m3 *
            (-p_.piston_area_m2 * x[1] - p_.leakage_m3_s_pa * x[2] + flow);  // (2)
    dx[3] = c_.nn_enabled ? -c_.gamma_w * sigma * z - c_.k_w * c_.gamma_w * abs_z * x[3] : 0.0;  // (27)
    if (g) *g = {v, u - hi, u - lo, us, z};
    if (e_out) *e_out = e;
  }

  /// The modes the blocks take at (t, x): each from its own signal's sign.
  [[nodiscard]] Modes modes_at(double t, const X& x) const {
    Modes held{};
    Signals g{};
    X dx{};
    // The signals do not depend on the modes except through us (the saturation's output):
    // form v and u with any modes, then the region, then sgn sat(u).
    rates(t, x, held, dx, &g);
    Modes m{};
    m.s_v = sgn(g[0]);
    m.sat = g[1] > 0.0 ? 1 : (g[2] < 0.0 ? -1 : 0);
    const double u = g[1] + p_.spool.upper_m;
    const double us = m.sat > 0 ? p_.spool.upper_m : (m.sat < 0 ? p_.spool.lower_m : u);
    m.s_u = sgn(us);
    m.s_z = sgn(g[4]);
    return m;
  }

  [[nodiscard]] const SimulinkSettings& settings() const noexcept { return s_; }

 private:
  static double sgn(double a) noexcept { return a > 0.0 ? 1.0 : (a < 0.0 ? -1.0 : 0.0); }

  ActuatorParams p_;
  RobustNnConfig c_;
  RobustNnBackstepping law_;
  Reference ref_;
  SimulinkSettings s_;
};

/// Runs the loop from rest with Dormand-Prince 5(4) (ode45) under `PaperLoop::settings()`.
inline SimulinkResult simulate_like_simulink(const PaperLoop& loop) {
  using X = PaperLoop::X;
  using Modes = PaperLoop::Modes;
  using Signals = PaperLoop::Signals;
  const SimulinkSettings& s = loop.settings();
  // Dormand-Prince 5(4): the library's tableau (explicit_pairs.hpp), its nodes, 5th-order
  // weights (the FSAL stage's row) and error weights b − b̂.
  using DP = detail::Dopri5Step<4>;
  constexpr double c2 = DP::c2, c3 = DP::c3, c4 = DP::c4, c5 = DP::c5;
  constexpr double a21 = DP::a21, a31 = DP::a31, a32 = DP::a32, a41 = DP::a41, a42 = DP::a42, a43 = DP::a43;
  constexpr double a51 = DP::a51, a52 = DP::a52, a53 = DP::a53, a54 = DP::a54;
  constexpr double a61 = DP::a61, a62 = DP::a62, a63 = DP::a63, a64 = DP::a64, a65 = DP::a65;
  constexpr double b1 = DP::b1, b3 = DP::b3, b4 = DP::b4, b5 = DP::b5, b6 = DP::b6;
  constexpr double e1 = DP::e1, e3 = DP::e3, e4 = DP::e4, e5 = DP::e5, e6 = DP::e6, e7 = DP::e7;

  SimulinkResult res;
  X x{};
  double t = 0.0;
  Modes md = loop.modes_at(t, x);
  X k1{}, k2{}, k3{}, k4{}, k5{}, k6{}, k7{}, tmp{}, xn{};
  Signals g0{}, g1{};
  double e0 = 0.0, e1v = 0.0;
  loop.rates(t, x, md, k1, &g0, &e0);
  X xmax{};
  const auto atol = [&](std::size_t i) {
    if (s.abs_tol > 0.0) return s.abs_tol;
    return std::max(1e-6, s.rel_tol * xmax[i]);
  };
  // The initial step, as MATLAB's ode45 picks it: rtol^(1/5)/‖f/max(|x|, atol/rtol)‖∞ · 0.8.
  double rh = 0.0;
  for (std::size_t i = 0; i < 4; ++i) rh = std::max(rh, std::abs(k1[i]) / std::max(std::abs(x[i]), atol(i) / s.rel_tol));
  double h = std::min(s.max_step_s, rh > 0.0 ? 0.8 * std::pow(s.rel_tol, 0.2) / rh : s.max_step_s);
  const double tw0 = 22.0, tw1 = 23.0;
  const auto in_window = [&](double tt, double e) {
    if (tt >= tw0 && tt <= tw1) res.window_max_abs_error_m = std::max(res.window_max_abs_error_m, std::abs(e));
  };
  in_window(t, e0);
  double next_grid = 0.0;  // the 1 ms grid's next time
  std::size_t consecutive = 0;
  double last_crossing_t = -1.0;
  const double eps = std::numeric_limits<double>::epsilon();
  // One Dormand-Prince step of size hh from (t, x, k1) with the modes held: xn, k7 and the
  // error estimate, normalised (≤ 1 accepts).
  const auto step = [&](double hh) {
    for (std::size_t i = 0; i < 4; ++i) tmp[i] = x[i] + hh * a21 * k1[i];
    loop.rates(t + c2 * hh, tmp, md, k2);
    for (std::size_t i = 0; i < 4; ++i) tmp[i] = x[i] + hh * (a31 * k1[i] + a32 * k2[i]);
    loop.rates(t + c3 * hh, tmp, md, k3);
    for (std::size_t i = 0; i < 4; ++i) tmp[i] = x[i] + hh * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    loop.rates(t + c4 * hh, tmp, md, k4);
    for (std::size_t i = 0; i < 4; ++i) tmp[i] = x[i] + hh * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    loop.rates(t + c5 * hh, tmp, md, k5);
    for (std::size_t i = 0; i < 4; ++i)
      tmp[i] = x[i] + hh * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    loop.rates(t + hh, tmp, md, k6);
    for (std::size_t i = 0; i < 4; ++i) xn[i] = x[i] + hh * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
    loop.rates(t + hh, xn, md, k7, &g1, &e1v);
    double err = 0.0;
    for (std::size_t i = 0; i < 4; ++i) {
      const double est = hh * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
      const double tol = std::max(s.rel_tol * std::max(std::abs(x[i]), std::abs(xn[i])), atol(i));
      err = std::max(err, std::abs(est) / tol);
    }
    return std::isfinite(err) ? err : 1e10;
  };
  // The signals' index whose sign changed from g0 to g1 (the held modes' signals), or −1.
  const auto crossed = [&](const Signals& a, const Signals& b) {
    for (std::size_t j = 0; j < a.size(); ++j) {
      const bool on = (j == 0 || j == 3) ? s.zc_sign : (j == 4 ? s.zc_abs : s.zc_saturation);
      if (!on) continue;
      if ((a[j] > 0.0 && b[j] < 0.0) || (a[j] < 0.0 && b[j] > 0.0) || (a[j] != 0.0 && b[j] == 0.0)) return true;
    }
    return false;
  };
  while (t < s.duration_s) {
    h = std::min({h, s.max_step_s, s.duration_s - t});
    double err = step(h);
    int failures = 0;
    while (err > 1.0) {
      ++res.rejected;
      ++failures;
      h *= failures > 1 ? 0.5 : std::max(0.1, 0.8 * std::pow(err, -0.2));
      if (h < 16.0 * eps * std::max(1.0, t)) {  // ode45's "unable to meet the tolerance"
        res.stopped = "no step meets the tolerance";
        res.stopped_at_s = t;
        return res;
      }
      err = step(h);
    }
    double h_taken = h;
    if (crossed(g0, g1)) {
      // Locate the first crossing in (t, t + h) by bisection on the step itself (each trial a
      // step of the held modes from t), to Simulink's time tolerance; land just after it.
      double lo = 0.0, hi = h;
      const Signals ga = g0;
      while (hi - lo > 10.0 * 128.0 * eps * std::max(1.0, t)) {
        const double mid = 0.5 * (lo + hi);
        step(mid);
        if (crossed(ga, g1)) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      h_taken = hi;
      step(h_taken);
      ++res.zero_crossings;
      if (t + h_taken - last_crossing_t <= 2.0 * 10.0 * 128.0 * eps * std::max(1.0, t)) {
        ++consecutive;
      } else {
        consecutive = 1;
      }
      res.longest_consecutive_crossings = std::max(res.longest_consecutive_crossings, consecutive);
      last_crossing_t = t + h_taken;
      if (consecutive >= s.max_consecutive_crossings) {
        res.stopped = "consecutive zero crossings";
        res.stopped_at_s = last_crossing_t;
        return res;
      }
    }
    // The 1 ms grid inside (t, t + h]: the cubic Hermite interpolant of the step's ends.
    const double tn = t + h_taken;
    while (next_grid <= tn) {
      if (next_grid > t) {
        const double th = (next_grid - t) / h_taken, t2 = th * th, t3 = t2 * th;
        const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + th, h01 = 3 * t2 - 2 * t3, h11 = t3 - t2;
        const double y = h00 * x[0] + h10 * h_taken * k1[0] + h01 * xn[0] + h11 * h_taken * k7[0];
        if (next_grid >= tw0 && next_grid <= tw1) {
          const X xi{y, 0.0, 0.0, 0.0};
          X dxi{};
          double ei = 0.0;
          loop.rates(next_grid, xi, md, dxi, nullptr, &ei);  // e = y_d − y depends on y alone
          res.window_max_abs_error_1ms_m = std::max(res.window_max_abs_error_1ms_m, std::abs(ei));
        }
      }
      next_grid += 1e-3;
    }
    x = xn;
    t = tn;
    if (++res.steps >= s.max_steps) {
      res.stopped = "stalled";
      res.stopped_at_s = t;
      return res;
    }
    for (std::size_t i = 0; i < 4; ++i) {
      xmax[i] = std::max(xmax[i], std::abs(x[i]));
      res.finite = res.finite && std::isfinite(x[i]);
    }
    if (!res.finite) return res;
    in_window(t, e1v);
    // The next step's modes, from the signals at the new point, and its first stage.
    md = loop.modes_at(t, x);
    loop.rates(t, x, md, k1, &g0, &e0);
    // ode45's step control: grow by at most 5, after a rejection do not grow.
    const double grow = err > 0.0 ? 0.8 * std::pow(err, -0.2) : 5.0;
    h = h_taken * (failures > 0 ? std::min(1.0, grow) : std::min(5.0, grow));
    h = std::max(h, 16.0 * eps * std::max(1.0, t));
  }
  return res;
}

}  // namespace ehs::study
