#include "ehs/freq/state_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

namespace ehs::freq {

namespace {

// T⁻¹ A T with T = diag(scales)·diag(balance): the states in units of their scales, then
// LAPACK gebal's scaling loop (powers of 2, until no row/column pair changes by 5 %).
struct Balanced {
  Eigen::MatrixXd a;
  Eigen::VectorXd t;  // the diagonal of T
};

Balanced balance(const LinearModel& m) {
  const auto n = static_cast<Eigen::Index>(m.n());
  Balanced b{Eigen::MatrixXd(n, n), Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) b.t(i) = m.states[static_cast<std::size_t>(i)].scale;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < n; ++k) {
      b.a(i, k) = m.A(static_cast<std::size_t>(i), static_cast<std::size_t>(k)) * b.t(k) / b.t(i);
    }
  }
  for (int sweep = 0; sweep < 200; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Eigen::Index k = 0; k < n; ++k) {
        if (k == i) continue;
        c += std::abs(b.a(k, i));
        r += std::abs(b.a(i, k));
      }
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0;
      const double s = c + r;
      while (c < r / 2.0) {
        c *= 2.0;
        r /= 2.0;
        f *= 2.0;
      }
      while (c >= r * 2.0) {
        c /= 2.0;
        r *= 2.0;
        f /= 2.0;
      }
      if ((c + r) < 0.95 * s) {
        changed = true;
        b.t(i) *= f;
        b.a.col(i) *= f;
        b.a.row(i) /= f;
      }
    }
    if (!changed) break;
  }
  return b;
}

}  // namespace

std::vector<Pole> poles(const LinearModel& m) {
  std::vector<Pole> out;
  if (m.n() == 0) return out;
  const Balanced b = balance(m);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(b.a, false);
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const std::complex<double> l = es.eigenvalues()(i);
    const double w = std::abs(l);
    out.push_back({l, w, w > 0.0 ? -l.real() / w : std::numeric_limits<double>::quiet_NaN()});
  }
  std::sort(out.begin(), out.end(), [](const Pole& p, const Pole& q) {
    if (p.natural_frequency_rad_s != q.natural_frequency_rad_s) return p.natural_frequency_rad_s < q.natural_frequency_rad_s;
    return p.value.imag() < q.value.imag();
  });
  return out;
}

std::vector<std::complex<double>> frequency_response(const LinearModel& m, const std::vector<double>& f_hz,
                                                     std::size_t output) {
  using C = std::complex<double>;
  const auto n = static_cast<Eigen::Index>(m.n());
  const Balanced b = balance(m);
  std::vector<C> g;
  g.reserve(f_hz.size());
  for (const double f : f_hz) {
    const C jw(0.0, 2.0 * std::numbers::pi * f);
    // b(jω) = Σ_j (jω)^{order_j} B_j in the balanced coordinates (T⁻¹ b).
    Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(n);
    C direct(0.0, 0.0);
    for (std::size_t j = 0; j < m.m(); ++j) {
      const C w = std::pow(jw, m.input_derivative_order[j]);
      for (Eigen::Index i = 0; i < n; ++i) rhs(i) += w * m.B(static_cast<std::size_t>(i), j) / b.t(i);
      direct += w * m.d[output * m.m() + j];
    }
    Eigen::MatrixXcd a = -b.a.cast<C>();
    a.diagonal().array() += jw;
    const Eigen::VectorXcd x = a.partialPivLu().solve(rhs);
    C y = direct;
    for (Eigen::Index i = 0; i < n; ++i) y += m.c[output * m.n() + static_cast<std::size_t>(i)] * b.t(i) * x(i);
    g.push_back(y);
  }
  return g;
}

std::vector<double> log_grid(double f_min_hz, double f_max_hz, std::size_t per_decade) {
  if (!(f_min_hz >= kBodeMinHz && f_max_hz > f_min_hz && f_max_hz <= kBodeMaxHz)) {
    throw ArgumentError({{kFMinArgument, fmt::format("{} Hz", f_min_hz)}, {kFMaxArgument, fmt::format("{} Hz", f_max_hz)}},
                        fmt::format("need {:g} Hz <= the lower < the upper <= {:g} Hz", kBodeMinHz, kBodeMaxHz));
  }
  if (per_decade < 1 || per_decade > 1000) {
    throw ArgumentError(kPerDecadeArgument, std::to_string(per_decade), "allowed 1 to 1000");
  }
  const double decades = std::log10(f_max_hz / f_min_hz);
  if (decades * static_cast<double>(per_decade) + 1.0 > static_cast<double>(kBodeMaxPoints)) {
    throw ArgumentError({{kFMinArgument, fmt::format("{} Hz", f_min_hz)},
                         {kFMaxArgument, fmt::format("{} Hz", f_max_hz)},
                         {kPerDecadeArgument, std::to_string(per_decade)}},
                        fmt::format("{:.0f} points; allowed at most {}",
                                    std::ceil(decades * static_cast<double>(per_decade)) + 1.0, kBodeMaxPoints));
  }
  const auto n = static_cast<std::size_t>(std::ceil(decades * static_cast<double>(per_decade) - 1e-9));
  std::vector<double> f;
  for (std::size_t i = 0; i <= n; ++i) {
    f.push_back(f_min_hz * std::pow(10.0, decades * static_cast<double>(i) / static_cast<double>(std::max<std::size_t>(n, 1))));
  }
  return f;
}

double bandwidth_hz(const std::vector<double>& f_hz, const std::vector<std::complex<double>>& g) {
  if (g.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> db = magnitude_db(g);
  const double level = db.front() - 3.0;
  for (std::size_t i = 1; i < db.size(); ++i) {
    if (db[i] < level) {
      const double s = (level - db[i - 1]) / (db[i] - db[i - 1]);
      return std::pow(10.0, std::log10(f_hz[i - 1]) + s * (std::log10(f_hz[i]) - std::log10(f_hz[i - 1])));
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> magnitude_db(const std::vector<std::complex<double>>& g) {
  std::vector<double> out;
  for (const auto& v : g) out.push_back(20.0 * std::log10(std::abs(v)));
  return out;
}

std::vector<double> phase_deg(const std::vector<std::complex<double>>& g) {
  std::vector<double> out;
  double prev = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    double p = std::arg(g[i]) * 180.0 / std::numbers::pi;
    if (i > 0) {
      while (p - prev > 180.0) p -= 360.0;
      while (p - prev < -180.0) p += 360.0;
    }
    out.push_back(p);
    prev = p;
  }
  return out;
}

bool is_unstable(const Pole& p, double largest_abs) noexcept {
  return p.value.real() > std::max(1e-9 * std::abs(p.value), 100.0 * std::numeric_limits<double>::epsilon() * largest_abs);
}

std::size_t unstable_count(const std::vector<Pole>& ps) noexcept {
  double largest = 0.0;
  for (const auto& p : ps) largest = std::max(largest, std::abs(p.value));
  std::size_t n = 0;
  for (const auto& p : ps) n += is_unstable(p, largest) ? 1U : 0U;
  return n;
}

}  // namespace ehs::freq
