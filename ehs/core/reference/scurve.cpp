#include "ehs/core/reference/scurve.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace ehs {

void SCurveParams::validate(check::Problems& problems) const {
  if (waypoints_m.empty()) {
    problems.add_text("reference.waypoints_m", "[]", "must list at least one position [m]");
  }
  for (std::size_t i = 0; i < waypoints_m.size(); ++i) {
    problems.finite("reference.waypoints_m[" + std::to_string(i) + "]", waypoints_m[i]);
  }
  problems.non_negative("reference.dwell_s", dwell_s);
  problems.positive("reference.max_velocity_m_s", max_velocity_m_s);
  problems.positive("reference.max_acceleration_m_s2", max_acceleration_m_s2);
  problems.positive("reference.max_jerk_m_s3", max_jerk_m_s3);
}

void SCurveParams::validate() const { check::throw_if_invalid(*this); }

SCurve::SCurve(const SCurveParams& params) : p_(params) {
  p_.validate();
  const double V = p_.max_velocity_m_s;
  const double A = p_.max_acceleration_m_s2;
  const double J = p_.max_jerk_m_s3;
  double t = p_.dwell_s;
  for (std::size_t i = 1; i < p_.waypoints_m.size(); ++i) {
    Move m;
    m.t0_s = t;
    m.y0_m = p_.waypoints_m[i - 1];
    const double d = p_.waypoints_m[i] - m.y0_m;
    m.direction = d < 0.0 ? -1.0 : 1.0;
    m.distance_m = std::abs(d);
    const double D = m.distance_m;
    double tj = 0.0;
    double ta = 0.0;
    double tv = 0.0;
    if (V * J >= A * A) {
      tj = A / J;
      ta = tj + V / A;
    } else {
      tj = std::sqrt(V / J);
      ta = 2.0 * tj;
    }
    if (D >= V * ta) {
      tv = (D - V * ta) / V;
    } else if (D >= 2.0 * A * A * A / (J * J)) {  // v' ≥ a²/j: a_max is reached
      const double vp = 0.5 * A * (-A / J + std::sqrt((A / J) * (A / J) + 4.0 * D / A));
      tj = A / J;
      ta = tj + vp / A;
    } else {
      const double vp = std::cbrt(D * std::sqrt(J) / 2.0);
      const double v_peak = vp * vp;  // (D √j / 2)^(2/3)
      tj = std::sqrt(v_peak / J);
      ta = 2.0 * tj;
    }
    const std::array<double, 7> dur = {tj, ta - 2.0 * tj, tj, tv, tj, ta - 2.0 * tj, tj};
    m.jerk = {J, 0.0, -J, 0.0, -J, 0.0, J};
    for (std::size_t k = 0; k < 7; ++k) {
      const double h = std::max(0.0, dur[k]);
      const double j = m.jerk[k];
      m.t_s[k + 1] = m.t_s[k] + h;
      m.a[k + 1] = m.a[k] + j * h;
      m.v[k + 1] = m.v[k] + m.a[k] * h + 0.5 * j * h * h;
      m.p[k + 1] = m.p[k] + m.v[k] * h + 0.5 * m.a[k] * h * h + j * h * h * h / 6.0;
    }
    moves_.push_back(m);
    t += m.t_s[7] + p_.dwell_s;
  }
}

ReferenceSample SCurve::sample(double t_s) const noexcept {
  const double w0 = p_.waypoints_m.front();
  // The last move that has started decides; before the first, hold w₀.
  const Move* cur = nullptr;
  for (const auto& m : moves_) {
    if (t_s >= m.t0_s) cur = &m;
  }
  if (cur == nullptr) return {w0, 0.0, 0.0, 0.0};
  const Move& m = *cur;
  const double tau = t_s - m.t0_s;
  if (tau >= m.t_s[7]) return {m.y0_m + m.direction * m.distance_m, 0.0, 0.0, 0.0};
  std::size_t k = 0;
  while (k < 6 && tau >= m.t_s[k + 1]) ++k;
  const double h = tau - m.t_s[k];
  const double j = m.jerk[k];
  const double a = m.a[k] + j * h;
  const double v = m.v[k] + m.a[k] * h + 0.5 * j * h * h;
  const double p = m.p[k] + m.v[k] * h + 0.5 * m.a[k] * h * h + j * h * h * h / 6.0;
  return {m.y0_m + m.direction * p, m.direction * v, m.direction * a, m.direction * j};
}

double SCurve::cycle_s() const noexcept {
  return moves_.empty() ? p_.dwell_s : moves_.back().t_s[7] + p_.dwell_s;
}

std::vector<double> SCurve::move_durations_s() const {
  std::vector<double> out;
  for (const auto& m : moves_) out.push_back(m.t_s[7]);
  return out;
}

std::vector<ehs::Move> SCurve::moves() const {
  std::vector<ehs::Move> out;
  for (const auto& m : moves_) {
    if (m.distance_m > 0.0) out.push_back({m.t0_s, m.y0_m, m.y0_m + m.direction * m.distance_m});
  }
  return out;
}

}  // namespace ehs
