#include "ehs/core/analysis/linearize.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

#include "ehs/core/control/robust_nn_backstepping.hpp"

namespace ehs {

namespace {

std::string num(double v) { return check::format_value(v); }

// Per-column Richardson refinement over decades of steps (the file comment of linearize.hpp).
constexpr int kFirstLevel = 3;   // h = 1e-3 · max(|x_j|, s_j)
constexpr int kLastLevel = 20;   // h = 1e-20 · max(|x_j|, s_j)
constexpr double kRoundingLevel = 1e-12;  // a level's relative error this small is rounding

template <class F>
decltype(auto) visit_loop(const AnyPlant& plant, const AnyController& controller, F&& f) {
  return std::visit([&f](const auto& p, const auto& c) -> decltype(auto) { return f(p, c); }, plant, controller);
}

// The indices of X whose states the plant uses: all for the paper's plant; for the rig, those
// its components fill (rig_actuator.hpp: an unused place stays at 0 with rate 0).
std::vector<std::size_t> used_plant_states(const AnyPlant& plant) {
  const UsedStates u = std::visit([](const auto& p) { return p.used_states(); }, plant);
  return {u.begin(), u.end()};
}

std::size_t plant_states(const AnyPlant& plant) {
  return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::kNumStates; }, plant);
}

// Gaussian elimination with partial pivoting on a small dense system; false when singular.
bool solve_dense(std::vector<double> a, std::vector<double>& b, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t p = k;
    for (std::size_t i = k + 1; i < n; ++i) {
      if (std::abs(a[i * n + k]) > std::abs(a[p * n + k])) p = i;
    }
    if (a[p * n + k] == 0.0 || !std::isfinite(a[p * n + k])) return false;
    if (p != k) {
      for (std::size_t j = 0; j < n; ++j) std::swap(a[k * n + j], a[p * n + j]);
      std::swap(b[k], b[p]);
    }
    for (std::size_t i = k + 1; i < n; ++i) {
      const double l = a[i * n + k] / a[k * n + k];
      for (std::size_t j = k; j < n; ++j) a[i * n + j] -= l * a[k * n + j];
      b[i] -= l * b[k];
    }
  }
  for (std::size_t i = n; i-- > 0;) {
    for (std::size_t j = i + 1; j < n; ++j) b[i] -= a[i * n + j] * b[j];
    b[i] /= a[i * n + i];
  }
  return true;
}

std::vector<double> matvec(const LinearModel& m, const std::vector<double>& v) {
  const std::size_t n = m.n();
  std::vector<double> out(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < n; ++k) out[i] += m.A(i, k) * v[k];
  }
  return out;
}

}  // namespace

DifferenceJacobian difference_jacobian(const VectorFunction& f, const std::vector<double>& x,
                                       const std::vector<double>& x_scales, const std::vector<double>& f_scales,
                                       std::size_t rows) {
  const std::size_t cols = x.size();
  DifferenceJacobian out;
  out.rows = rows;
  out.cols = cols;
  out.j.assign(rows * cols, 0.0);
  out.columns.resize(cols);
  std::vector<double> xp = x, fp(rows), fm(rows), d1(rows), d2(rows), best(rows), noise(rows);
  // D(h) for column k at step h: the step actually taken is (x + h) − x, so that the
  // difference quotient divides by what the variable moved.
  const auto central = [&](std::size_t k, double h, std::vector<double>& d) -> double {
    const double hp = (x[k] + h) - x[k];
    if (hp == 0.0) return 0.0;
    xp[k] = x[k] + hp;
    f(xp, fp);
    xp[k] = x[k] - hp;
    f(xp, fm);
    xp[k] = x[k];
    for (std::size_t i = 0; i < rows; ++i) {
      d[i] = (fp[i] - fm[i]) / (2.0 * hp);
      // The rounding in the quotient: a few ulps of f over 2h.
      noise[i] = 4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(fp[i]), std::abs(fm[i])) / (2.0 * hp);
    }
    return hp;
  };
  for (std::size_t k = 0; k < cols; ++k) {
    const double base = std::max(std::abs(x[k]), x_scales[k]);
    double best_err = std::numeric_limits<double>::infinity();
    double best_h = 0.0;
    bool zero_seen = false;
    // Every level's estimate, coarse to fine: the least error is taken, and where several
    // levels agree to rounding (kRoundingLevel) the coarsest of them. A column that is linear in
    // its variable (the force's A_B p_B in eq. 1') agrees with itself at every step to rounding,
    // and the finest of those is where rounding is largest, however well D(h) and D(h/2) agree
    // there (the rounding estimate sees |f|, not the terms that cancel in it).
    struct Level {
      double h, rel;
      std::vector<double> d;
    };
    std::vector<Level> levels;
    for (int level = kFirstLevel; level <= kLastLevel; ++level) {
      const double h = base * std::pow(10.0, -level);
      const double h1 = central(k, h, d1);
      const double h2 = central(k, 0.5 * h, d2);
      // Below the variable's resolution, or where rounding no longer halves the step (then D(h)
      // and D(h/2) could agree only because they are the same quotient).
      if (h1 == 0.0 || h2 == 0.0 || std::abs(h2 / h1 - 0.5) > 1e-3) break;
      // Scaled: row i by 1/f_scales[i], column k by x_scales[k]. The error of a level is the
      // halving disagreement or the rounding of D(h/2), whichever is larger; a level at which
      // the differences vanish into rounding (f(x + h) = f(x − h)) says nothing.
      double diff = 0.0, size = 0.0;
      for (std::size_t i = 0; i < rows; ++i) {
        const double w = x_scales[k] / f_scales[i];
        diff = std::max(diff, std::max(std::abs(d2[i] - d1[i]) / 3.0, noise[i]) * w);
        size = std::max(size, std::abs(4.0 * d2[i] - d1[i]) * w / 3.0);
      }
      if (!std::isfinite(diff) || !std::isfinite(size)) continue;
      if (size == 0.0) {
        zero_seen = true;  // an exactly zero column, or one lost in rounding at this step
        continue;
      }
      const double rel = diff / size;
      Level l{h1, rel, std::vector<double>(rows)};
      for (std::size_t i = 0; i < rows; ++i) l.d[i] = (4.0 * d2[i] - d1[i]) / 3.0;  // Richardson
      best_err = std::min(best_err, rel);
      levels.push_back(std::move(l));
    }
    if (std::isfinite(best_err)) {
      const double accept = std::max(best_err, kRoundingLevel);
      for (const Level& l : levels) {
        if (l.rel <= accept) {
          best_err = l.rel;
          best_h = l.h;
          best = l.d;
          break;
        }
      }
    }
    if (!std::isfinite(best_err)) {
      // No level saw a change: a zero column (ŵ at z = 0), or NaN where f itself was not finite.
      std::fill(best.begin(), best.end(), zero_seen ? 0.0 : std::numeric_limits<double>::quiet_NaN());
      if (zero_seen) best_err = 0.0;
    }
    for (std::size_t i = 0; i < rows; ++i) out.j[i * cols + k] = best[i];
    out.columns[k] = {best_h, best_err};
  }
  return out;
}

namespace {
// The closed loop's rates, with the position the controller reads given apart (y_ctrl, when
// not NaN) and the reference as the controller reads it: see linearize_at.
// `u_plant`, when not NaN, is what the plant gets in place of the law's u (the loop broken at
// the spool command); u_m is the law's u either way.
void rates_impl(const AnyPlant& plant, const AnyController& controller, const std::vector<double>& x, double y_ctrl,
                const ReferenceSample& ref, double t_s, std::vector<double>& dxdt, double& u_m,
                double u_plant = std::numeric_limits<double>::quiet_NaN()) {
  visit_loop(plant, controller, [&](const auto& p, const auto& c) {
    using P = std::decay_t<decltype(p)>;
    using C = std::decay_t<decltype(c)>;
    typename P::StateVector xp{};
    typename C::StateVector xc{}, dxc{};
    for (std::size_t i = 0; i < P::kNumStates; ++i) xp[i] = x[i];
    for (std::size_t i = 0; i < C::kNumStates; ++i) xc[i] = x[P::kNumStates + i];
    // As AugmentedSystem::compute: the law on the plant's measurement, then the plant on its u.
    ControlSignals sig;
    Measurement meas = p.measure(xp);
    if (!std::isnan(y_ctrl)) meas.y_m = y_ctrl;
    c.evaluate(meas, ref, xc, dxc, sig);
    typename P::StateVector dxp{};
    p.derivatives(t_s, xp, std::isnan(u_plant) ? sig.u_m : u_plant, dxp);
    dxdt.assign(P::kNumStates + C::kNumStates, 0.0);
    for (std::size_t i = 0; i < P::kNumStates; ++i) dxdt[i] = dxp[i];
    for (std::size_t i = 0; i < C::kNumStates; ++i) dxdt[P::kNumStates + i] = dxc[i];
    u_m = sig.u_m;
  });
}

// p_L as the controllers read it at the point, from the plant's own measure(): with two
// chambers it is p_A − (A_B/A_A) p_B, not the third state.
double load_pressure_at(const AnyPlant& plant, const std::vector<double>& x) {
  return std::visit(
      [&](const auto& p) {
        using P = std::decay_t<decltype(p)>;
        typename P::StateVector xp{};
        for (std::size_t i = 0; i < P::kNumStates; ++i) xp[i] = x[i];
        return p.measure(xp).p_L_pa;
      },
      plant);
}
}  // namespace

void closed_loop_rates(const AnyPlant& plant, const AnyController& controller, const std::vector<double>& x,
                       const ReferenceSample& ref, double t_s, std::vector<double>& dxdt, double& u_m) {
  rates_impl(plant, controller, x, std::numeric_limits<double>::quiet_NaN(), ref, t_s, dxdt, u_m);
}

std::vector<SignalInfo> closed_loop_states(const AnyPlant& plant, const AnyController& controller) {
  std::vector<SignalInfo> out;
  visit_loop(plant, controller, [&](const auto& p, const auto& c) {
    using P = std::decay_t<decltype(p)>;
    using C = std::decay_t<decltype(c)>;
    for (std::size_t i = 0; i < P::kNumStates; ++i) {
      const StateInfo s = p.state(i);
      out.push_back({std::string(s.name), std::string(s.unit), s.scale});
    }
    for (const auto& s : C::kStates) out.push_back({std::string(s.name), std::string(s.unit), s.scale});
  });
  return out;
}

namespace {

// Which of the closed loop's states are 0 at every equilibrium (StateInfo::zero_at_rest).
std::vector<bool> zero_at_rest_states(const AnyPlant& plant, const AnyController& controller) {
  std::vector<bool> out;
  visit_loop(plant, controller, [&](const auto& p, const auto& c) {
    using P = std::decay_t<decltype(p)>;
    using C = std::decay_t<decltype(c)>;
    for (std::size_t i = 0; i < P::kNumStates; ++i) out.push_back(p.state(i).zero_at_rest);
    for (const auto& s : C::kStates) out.push_back(s.zero_at_rest);
  });
  return out;
}

}  // namespace

OperatingPoint equilibrium_point(const AnyPlant& plant, const AnyController& controller, double y_m, double t_s,
                                 const std::vector<double>* start) {
  const std::vector<SignalInfo> names = closed_loop_states(plant, controller);
  const std::vector<bool> zero_at_rest = zero_at_rest_states(plant, controller);
  const std::size_t np = plant_states(plant);
  const std::size_t nx = names.size();
  // The start: p_L from the static balance of eq. (1), A_p p_L = k Y + F_L(t), the controller's
  // initial states, y_d = Y.
  std::vector<double> x0(nx, 0.0);
  visit_loop(plant, controller, [&](const auto& p, const auto& c) {
    const ActuatorParams& q = p.params();
    const double p_L = (q.stiffness_n_m * y_m + p.load().force_n(t_s, q.load_force_n)) / q.piston_area_m2;
    const auto xp = p.initial(State{y_m, 0.0, p_L});
    for (std::size_t i = 0; i < xp.size(); ++i) x0[i] = xp[i];
    const auto xc = c.initial_state();
    for (std::size_t i = 0; i < xc.size(); ++i) x0[np + i] = xc[i];
  });
  // Unknowns: every used state but y and ẏ (held at Y and 0), then y_d. Residuals: every used
  // row but ẏ's (ẏ = v = 0 holds).
  std::vector<std::size_t> used = used_plant_states(plant);
  for (std::size_t i = np; i < nx; ++i) used.push_back(i);
  std::vector<std::size_t> unknown(used.begin() + 2, used.end());
  std::vector<std::size_t> rows(used.begin() + 1, used.end());
  // A state zero at rest (a chamber's void, two_chamber.hpp, refilled at rest) is held at 0,
  // with its row (0 there). As an unknown, Newton would step onto the kink where the refill
  // switches on (void > 0).
  const auto is_void = [&](std::size_t i) { return zero_at_rest[i]; };
  std::erase_if(unknown, is_void);
  std::erase_if(rows, is_void);
  for (std::size_t i = 0; i < nx; ++i) {
    if (is_void(i)) x0[i] = 0.0;
  }
  const std::size_t nu = unknown.size() + 1;
  std::vector<double> xs, fs;
  for (const std::size_t i : unknown) xs.push_back(names[i].scale);
  xs.push_back(0.01);  // y_d [m]
  for (const std::size_t i : rows) fs.push_back(names[i].scale);
  double y_d0 = y_m;
  if (start != nullptr) {
    if (start->size() != nx + 1) throw std::invalid_argument("equilibrium_point: a start of the wrong size");
    for (std::size_t i = 2; i < nx; ++i) x0[i] = is_void(i) ? 0.0 : (*start)[i];
    y_d0 = (*start)[nx];
  }
  std::vector<double> z(nu);
  for (std::size_t k = 0; k < unknown.size(); ++k) z[k] = x0[unknown[k]];
  z[nu - 1] = y_d0;
  const auto full = [&](const std::vector<double>& zz) {
    std::vector<double> x = x0;
    for (std::size_t k = 0; k < unknown.size(); ++k) x[unknown[k]] = zz[k];
    return x;
  };
  const auto residual = [&](const std::vector<double>& zz, std::vector<double>& r) {
    std::vector<double> dx;
    double u = 0.0;
    closed_loop_rates(plant, controller, full(zz), ReferenceSample{zz[nu - 1], 0.0, 0.0, 0.0}, t_s, dx, u);
    r.resize(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) r[k] = dx[rows[k]];
  };
  std::vector<double> r;
  const auto scaled_norm = [&](const std::vector<double>& v) {
    double m = 0.0;
    for (std::size_t k = 0; k < v.size(); ++k) m = std::max(m, std::abs(v[k]) / fs[k]);
    return m;
  };
  // Newton on the scaled system; a direction whose column or row is zero at the point (ŵ at
  // z = 0, where any ŵ is an equilibrium) is held, and the rest must be square.
  // Converged: the scaled residual below 1e-9 /s, or Newton's step below 1e-13 of the scales
  // (rounding) with the residual below 1e-6 /s.
  constexpr double kTol = 1e-9, kStalledTol = 1e-6;
  bool converged = false;
  double last_step = std::numeric_limits<double>::infinity();
  for (int it = 0; it < 100; ++it) {
    residual(z, r);
    if (scaled_norm(r) <= kTol || (last_step < 1e-13 && scaled_norm(r) <= kStalledTol)) {
      converged = true;
      break;
    }
    const DifferenceJacobian jac = difference_jacobian(residual, z, xs, fs, rows.size());
    std::vector<std::size_t> keep_c, keep_r;
    for (std::size_t k = 0; k < nu; ++k) {
      bool any = false;
      for (std::size_t i = 0; i < rows.size(); ++i) any = any || jac(i, k) != 0.0;
      if (any) keep_c.push_back(k);
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
      bool any = false;
      for (const std::size_t k : keep_c) any = any || jac(i, k) != 0.0;
      if (any) keep_r.push_back(i);
    }
    if (keep_c.size() != keep_r.size()) break;
    const std::size_t n = keep_c.size();
    std::vector<double> a(n * n), b(n);
    for (std::size_t i = 0; i < n; ++i) {
      b[i] = -r[keep_r[i]] / fs[keep_r[i]];
      for (std::size_t k = 0; k < n; ++k) {
        a[i * n + k] = jac(keep_r[i], keep_c[k]) * xs[keep_c[k]] / fs[keep_r[i]];
      }
    }
    if (!solve_dense(a, b, n)) break;
    // Damped: halve the step until the scaled residual falls.
    const double r0 = scaled_norm(r);
    double lambda = 1.0;
    std::vector<double> trial = z, rt;
    for (int damp = 0; damp < 30; ++damp, lambda *= 0.5) {
      trial = z;
      for (std::size_t k = 0; k < n; ++k) trial[keep_c[k]] += lambda * b[k] * xs[keep_c[k]];
      residual(trial, rt);
      if (scaled_norm(rt) < r0) break;
    }
    last_step = 0.0;
    for (std::size_t k = 0; k < n; ++k) last_step = std::max(last_step, std::abs(lambda * b[k]));
    z = trial;
  }
  if (!converged) {
    residual(z, r);
    // Newton's steps stayed above rounding (a direction that barely moves the residual, as
    // an adaptation state at e = 0 does) while the residual sits within the stalled tolerance.
    converged = scaled_norm(r) <= kStalledTol;
  }
  if (!converged) {
    throw std::invalid_argument("no equilibrium found at y = " + num(y_m) +
                                " m, v = 0: Newton ended with the scaled residual " + num(scaled_norm(r)) +
                                " (the load may need more than the valve can give)");
  }
  OperatingPoint pt;
  pt.t_s = t_s;
  pt.x = full(z);
  pt.ref = ReferenceSample{z[nu - 1], 0.0, 0.0, 0.0};
  closed_loop_rates(plant, controller, pt.x, pt.ref, t_s, pt.rates, pt.u_m);
  pt.equilibrium = true;
  pt.held = "y = " + num(y_m) + " m and v = 0 held; y_d = " + num(pt.ref.y_m) +
            " m at rest (its derivatives 0); the other states solve Xdot = 0 (Newton); the load at t = " +
            num(t_s) + " s";
  return pt;
}

Linearization linearize_at(const AnyPlant& plant, const AnyController& controller, const OperatingPoint& point) {
  Linearization out;
  out.point = point;
  const std::vector<SignalInfo> names = closed_loop_states(plant, controller);
  const std::size_t np = plant_states(plant);
  const std::size_t nx = names.size();
  const std::vector<std::size_t> used_p = used_plant_states(plant);
  std::vector<std::size_t> used = used_p;
  for (std::size_t i = np; i < nx; ++i) used.push_back(i);
  const SignalInfo y_out{"y", "m", 0.01};

  // ---- the closed loop: X (used states) and the reference sample, differenced in deviations
  // from the point. The boundary layers are narrow in y: ∂z/∂y = k_e dp_Ld/dr = 1.6e10 Pa/m
  // at r = 0, so eq. (25)'s 1e-6 Pa layer is 6e-17 m of y, some 17 ulps of y = 28 mm, too few
  // to difference. A law that reads y only through e = y_d − y (checked at the point: the
  // same u and rates with y and y_d both shifted by y) is therefore fed y − y* and y_d − y*,
  // y* the point's y: e is unchanged, and the deviations δy, δy_d are resolved down to 1e-20 m.
  {
    LinearModel& m = out.closed_loop;
    std::vector<double> xs;
    for (const std::size_t i : used) {
      m.states.push_back(names[i]);
      xs.push_back(names[i].scale);
    }
    double shift = 0.0;
    {
      std::vector<double> d0, d1;
      double u0 = 0.0, u1 = 0.0;
      rates_impl(plant, controller, point.x, std::numeric_limits<double>::quiet_NaN(), point.ref, point.t_s, d0, u0);
      ReferenceSample shifted = point.ref;
      shifted.y_m = point.ref.y_m - point.x[0];
      rates_impl(plant, controller, point.x, 0.0, shifted, point.t_s, d1, u1);
      bool same = u0 == u1 || std::abs(u0 - u1) <= 1e-12 * std::abs(u0);
      for (std::size_t i = 0; i < d0.size(); ++i) same = same && std::abs(d0[i] - d1[i]) <= 1e-12 * std::abs(d0[i]);
      if (same) {
        shift = point.x[0];
      } else {
        out.notes.push_back("the law reads y other than through e = y_d - y, so y is differenced absolutely: a "
                            "boundary layer narrower than a few ulps of y would not be resolved");
      }
    }
    const auto deviated = [&](const std::vector<double>& dx, const std::vector<double>& dr, std::vector<double>& fx) {
      std::vector<double> full = point.x, rates;
      for (std::size_t k = 0; k < used.size(); ++k) full[used[k]] = point.x[used[k]] + dx[k];
      const double y_ctrl = (point.x[0] - shift) + dx[0];
      const ReferenceSample r{(point.ref.y_m - shift) + dr[0], point.ref.dy_m_s + dr[1], point.ref.ddy_m_s2 + dr[2],
                              point.ref.dddy_m_s3 + dr[3]};
      double u = 0.0;
      rates_impl(plant, controller, full, y_ctrl, r, point.t_s, rates, u);
      fx.resize(used.size());
      for (std::size_t k = 0; k < used.size(); ++k) fx[k] = rates[used[k]];
    };
    const std::vector<double> zero_x(used.size(), 0.0), zero_r(4, 0.0);
    const DifferenceJacobian ja = difference_jacobian(
        [&](const std::vector<double>& dx, std::vector<double>& fx) { deviated(dx, zero_r, fx); }, zero_x, xs, xs,
        used.size());
    m.a = ja.j;
    m.a_steps = ja.columns;
    m.inputs = {{"y_d", "m", 0.01}, {"y_d_dot", "m/s", 0.01}, {"y_d_ddot", "m/s^2", 0.01}, {"y_d_dddot", "m/s^3", 0.01}};
    m.input_derivative_order = {0, 1, 2, 3};
    const DifferenceJacobian jb = difference_jacobian(
        [&](const std::vector<double>& dr, std::vector<double>& fx) { deviated(zero_x, dr, fx); }, zero_r,
        {0.01, 0.01, 0.01, 0.01}, xs, used.size());
    m.b = jb.j;  // n × 4, row-major
    m.b_steps = jb.columns;
    m.outputs = {y_out};
    m.c.assign(used.size(), 0.0);
    m.c[0] = 1.0;  // y is X's first component for both plants
    m.d.assign(4, 0.0);

    // ---- the loop broken at the spool command: the plant driven by u_in (the point's u plus
    // a deviation), the law reading the plant as before, its u the output. Closing it with
    // u_in = u_out gives the closed loop's A back (A + B C); L(s) = −C (sI − A)⁻¹ B.
    LinearModel& l = out.loop_u;
    l.states = m.states;
    const auto broken = [&](const std::vector<double>& dx, double du, std::vector<double>& fx, double& u_out) {
      std::vector<double> full = point.x, rates;
      for (std::size_t k = 0; k < used.size(); ++k) full[used[k]] = point.x[used[k]] + dx[k];
      const double y_ctrl = (point.x[0] - shift) + dx[0];
      const ReferenceSample r{point.ref.y_m - shift, point.ref.dy_m_s, point.ref.ddy_m_s2, point.ref.dddy_m_s3};
      rates_impl(plant, controller, full, y_ctrl, r, point.t_s, rates, u_out, point.u_m + du);
      fx.resize(used.size());
      for (std::size_t k = 0; k < used.size(); ++k) fx[k] = rates[used[k]];
    };
    double u_point = 0.0;
    {
      std::vector<double> unused;
      broken(zero_x, 0.0, unused, u_point);
    }
    const DifferenceJacobian la = difference_jacobian(
        [&](const std::vector<double>& dx, std::vector<double>& fx) {
          double u = 0.0;
          broken(dx, 0.0, fx, u);
        },
        zero_x, xs, xs, used.size());
    const DifferenceJacobian lb = difference_jacobian(
        [&](const std::vector<double>& du, std::vector<double>& fx) {
          double u = 0.0;
          broken(zero_x, du[0], fx, u);
        },
        {0.0}, {1e-3}, xs, used.size());
    const DifferenceJacobian lc = difference_jacobian(
        [&](const std::vector<double>& dx, std::vector<double>& fx) {
          std::vector<double> rates;
          double u = 0.0;
          broken(dx, 0.0, rates, u);
          fx.assign(1, u - u_point);
        },
        zero_x, xs, {1e-3}, 1);
    l.a = la.j;
    l.a_steps = la.columns;
    l.inputs = {{"u_in", "m", 1e-3}};
    l.input_derivative_order = {0};
    l.b = lb.j;
    l.b_steps = lb.columns;
    l.outputs = {{"u", "m", 1e-3}};
    l.c = lc.j;
    l.d = {0.0};  // the law does not read the spool it commands
  }

  // ---- the plant: its used states and the commanded spool u.
  {
    LinearModel& m = out.plant;
    std::vector<double> xs, x;
    for (const std::size_t i : used_p) {
      m.states.push_back(names[i]);
      xs.push_back(names[i].scale);
      x.push_back(point.x[i]);
    }
    const auto rates = [&](const std::vector<double>& xr, double u, std::vector<double>& fx) {
      std::visit(
          [&](const auto& p) {
            using P = std::decay_t<decltype(p)>;
            typename P::StateVector xp{}, dxp{};
            for (std::size_t i = 0; i < P::kNumStates; ++i) xp[i] = point.x[i];
            for (std::size_t k = 0; k < used_p.size(); ++k) xp[used_p[k]] = xr[k];
            p.derivatives(point.t_s, xp, u, dxp);
            fx.resize(used_p.size());
            for (std::size_t k = 0; k < used_p.size(); ++k) fx[k] = dxp[used_p[k]];
          },
          plant);
    };
    const DifferenceJacobian ja = difference_jacobian(
        [&](const std::vector<double>& xr, std::vector<double>& fx) { rates(xr, point.u_m, fx); }, x, xs, xs,
        used_p.size());
    m.a = ja.j;
    m.a_steps = ja.columns;
    const DifferenceJacobian jb = difference_jacobian(
        [&](const std::vector<double>& uu, std::vector<double>& fx) { rates(x, uu[0], fx); }, {point.u_m}, {1e-3}, xs,
        used_p.size());
    m.inputs = {{"u", "m", 1e-3}};
    m.input_derivative_order = {0};
    m.b = jb.j;
    m.b_steps = jb.columns;
    m.outputs = {y_out};
    m.c.assign(used_p.size(), 0.0);
    m.c[0] = 1.0;
    m.d = {0.0};
  }

  // ---- the closed loop with y_d alone: B = Σ_k A^k B_k, D = Σ_{k≥1} C A^{k−1} B_k.
  {
    const LinearModel& cl = out.closed_loop;
    LinearModel& m = out.closed_loop_yd;
    m.states = cl.states;
    m.a = cl.a;
    m.a_steps = cl.a_steps;
    m.inputs = {{"y_d", "m", 0.01}};
    m.input_derivative_order = {0};
    m.outputs = cl.outputs;
    m.c = cl.c;
    const std::size_t n = cl.n();
    std::vector<double> b(n, 0.0);
    double d = 0.0, scale = 0.0, improper = 0.0;
    for (std::size_t k = 0; k < 4; ++k) {
      std::vector<double> v(n);  // A^i B_k, i = 0 .. k
      for (std::size_t i = 0; i < n; ++i) v[i] = cl.B(i, k);
      for (std::size_t i = 0; i <= k; ++i) {
        double cv = 0.0;
        for (std::size_t j = 0; j < n; ++j) cv += cl.c[j] * v[j];
        if (k >= 1 && i == k - 1) d += cv;                 // C A^{k−1} B_k
        if (k >= 2 && i + 2 <= k) improper = std::max(improper, std::abs(cv));  // C A^i B_k, i ≤ k − 2
        scale = std::max(scale, std::abs(cv));
        if (i < k) v = matvec(cl, v);
      }
      for (std::size_t i = 0; i < n; ++i) b[i] += v[i];  // A^k B_k
    }
    m.b = b;
    m.d = {d};
    out.proper_realisation_exact = improper <= 1e-12 * std::max(scale, 1e-300);
    if (!out.proper_realisation_exact) {
      out.notes.push_back("the single-input (y_d) realisation drops terms C A^i B_k, i <= k - 2, up to " + num(improper) +
                          ": use the four-input model (B_ref) for this law");
    }
  }

  // ---- what the point says about the non-smooth pieces.
  if (!point.equilibrium) {
    double m = 0.0;
    for (std::size_t i = 0; i < point.rates.size() && i < names.size(); ++i) {
      m = std::max(m, std::abs(point.rates[i]) / names[i].scale);
    }
    out.notes.push_back("not an equilibrium (max |Xdot|/scale = " + num(m) +
                        " /s): the model is the frozen-time linearisation about the trajectory at t = " +
                        num(point.t_s) + " s");
  }
  const SpoolLimits& lim = std::visit([](const auto& p) -> const SpoolLimits& { return p.params().spool; }, plant);
  if (point.u_m > lim.upper_m || point.u_m < lim.lower_m) {
    out.notes.push_back("the spool is saturated at the point (u = " + num(point.u_m) +
                        " m): dsat/du = 0 (eq. 8), so the plant's B is 0 and the loop is open through u");
  }
  if (const auto* law = std::get_if<RobustNnBackstepping>(&controller); law != nullptr) {
    ControlSignals sig;
    RobustNnBackstepping::StateVector xc{point.x[np]}, dxc{};
    const Measurement meas = std::visit(
        [&](const auto& p) {
          typename std::decay_t<decltype(p)>::StateVector xp{};
          for (std::size_t i = 0; i < xp.size(); ++i) xp[i] = point.x[i];
          return p.measure(xp);
        },
        plant);
    law->evaluate(meas, point.ref, xc, dxc, sig);
    const RobustNnConfig& c = law->config();
    const double layer_z = c.eps_z / c.rho_z;
    const double slope_z = c.k_z + c.rho_z * c.rho_z * c.eps_z / std::pow(c.rho_z * std::abs(sig.z_pa) + c.eps_z, 2.0);
    out.notes.push_back("eq. (25)'s relay rho_z^2 z/(rho_z |z| + eps_z) is differentiated in its smooth boundary-layer "
                        "form: z = " + num(sig.z_pa) + " Pa (layer eps_z/rho_z = " + num(layer_z) +
                        " Pa), d(-bracket)/dz = " + num(slope_z) +
                        (std::abs(sig.z_pa) < 10.0 * layer_z
                             ? " per Pa: inside the layer the relay is a linear gain rho_z^2/eps_z = " +
                                   num(c.rho_z * c.rho_z / c.eps_z) + " per Pa (eps_z = " + num(c.eps_z) +
                                   "), which gives a pole of the layer, not of the physics"
                             : " per Pa: outside the layer the relay's slope is ~0 and k_z sets the pressure loop"));
    const double r_star = std::sqrt(2.0 * std::sqrt(c.xi) * c.eps_r / c.rho_r);
    const double slope_r = law->virtual_pressure_slope(sig.r_m_s);
    const ActuatorParams& q = std::visit([](const auto& p) -> const ActuatorParams& { return p.params(); }, plant);
    out.notes.push_back("eq. (18)'s robust term is differentiated in its smooth form in |r|_xi: r = " + num(sig.r_m_s) +
                        " m/s (layer ~ " + num(r_star) + " m/s), dp_Ld/dr = " + num(slope_r) + " Pa.s/m (k_r = " +
                        num(c.k_r) + "): with p_L held at p_Ld the piston's fast pole is about -(b + A_p dp_Ld/dr)/m = " +
                        num(-(q.damping_n_s_m + q.piston_area_m2 * slope_r) / q.mass_kg) + " /s");
    if (sig.v == 0.0 || load_pressure_at(plant, point.x) == 0.0) {
      out.notes.push_back("sgn(v) in theta_z0 (docs/design.md par. 2) and sgn(x_v) in the valve law: at v = 0 or "
                          "p_L = 0 the central difference takes the mean of the one-sided slopes (they agree at p_L = 0)");
    }
  }
  return out;
}

}  // namespace ehs
