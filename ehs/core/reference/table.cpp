#include "ehs/core/reference/table.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>

namespace ehs {

namespace {

// "line 7" of the file, or "row 3" (1-based) when the lines are not known.
std::string where(const TableParams& p, std::size_t i) {
  std::string text(p.lines.size() == p.t_s.size() ? "line " : "row ");
  return text.append(std::to_string(p.lines.size() == p.t_s.size() ? p.lines[i] : i + 1));
}

}  // namespace

void TableParams::validate(check::Problems& problems, std::string_view file) const {
  // Text is built by append, not by operator+: GCC 12 warns falsely on the latter (-Wrestrict).
  std::string shown("(samples)");
  if (!file.empty()) shown.assign(1, '"').append(file).append(1, '"');
  auto add = [&](std::initializer_list<std::string_view> parts) {
    std::string text;
    for (const auto part : parts) text.append(part);
    problems.add_text("reference.file", shown, text);
  };
  if (t_s.size() < 2) {
    add({"holds ", std::to_string(t_s.size()), t_s.size() == 1 ? " row" : " rows",
         " of t, y_d; a reference table needs at least 2"});
  }
  if (y_m.size() != t_s.size()) {
    add({std::to_string(y_m.size()), " positions for ", std::to_string(t_s.size()),
         " times; a table needs one position per time"});
    return;
  }
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!std::isfinite(t_s[i])) {
      add({where(*this, i), ": t = ", check::format_value(t_s[i]), " must be finite"});
      break;
    }
    if (i > 0 && !(t_s[i] > t_s[i - 1])) {
      add({where(*this, i), ": t = ", check::format_value(t_s[i]), " is not after the previous row's t = ",
           check::format_value(t_s[i - 1]), " (", where(*this, i - 1), "); times must strictly increase"});
      break;
    }
  }
  for (std::size_t i = 0; i < y_m.size(); ++i) {
    if (!std::isfinite(y_m[i])) {
      add({where(*this, i), ": y_d = ", check::format_value(y_m[i]), " must be finite"});
      break;
    }
  }
}

void TableParams::validate() const { check::throw_if_invalid(*this); }

void TableParams::validate_horizon(check::Problems& problems, std::string_view file, double duration_s) const {
  if (t_s.empty()) return;
  std::string shown("(samples)");
  if (!file.empty()) shown.assign(1, '"').append(file).append(1, '"');
  const double tol = 1e-9 * duration_s;
  const std::string d = check::format_value(duration_s);
  if (t_s.front() > tol) {
    std::string text(where(*this, 0));
    text.append(": the table starts at t = ").append(check::format_value(t_s.front()));
    text.append(" s, but y_d must be defined from t = 0; add a row at t = 0");
    problems.add_text("reference.file", shown, text);
  } else if (t_s.back() < duration_s - tol) {
    std::string text("covers [");
    text.append(check::format_value(t_s.front())).append(", ").append(check::format_value(t_s.back()));
    text.append("] s but simulation.duration_s = ").append(d).append("; extend the table or shorten the run");
    problems.add_text("reference.file", shown, text);
  }
}

TableTrajectory::TableTrajectory(const TableParams& params) : p_(params) {
  p_.validate();
  // Natural cubic spline: h_{i−1} M_{i−1} + 2(h_{i−1} + h_i) M_i + h_i M_{i+1} = 6 (s_i − s_{i−1}),
  // s_i = (y_{i+1} − y_i)/h_i, M_0 = M_n = 0; solved by the Thomas algorithm.
  const std::size_t n = p_.t_s.size();
  m_.assign(n, 0.0);
  if (n < 3) return;
  std::vector<double> c(n, 0.0), d(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = p_.t_s[i] - p_.t_s[i - 1];
    const double h1 = p_.t_s[i + 1] - p_.t_s[i];
    const double rhs = 6.0 * ((p_.y_m[i + 1] - p_.y_m[i]) / h1 - (p_.y_m[i] - p_.y_m[i - 1]) / h0);
    const double diag = 2.0 * (h0 + h1) - h0 * c[i - 1];
    c[i] = h1 / diag;
    d[i] = (rhs - h0 * d[i - 1]) / diag;
  }
  for (std::size_t i = n - 2; i >= 1; --i) {
    m_[i] = d[i] - c[i] * m_[i + 1];
  }
}

ReferenceSample TableTrajectory::sample(double t_s) const noexcept {
  const auto& t = p_.t_s;
  const auto& y = p_.y_m;
  if (t_s <= t.front()) return {y.front(), 0.0, 0.0, 0.0};
  if (t_s >= t.back()) return {y.back(), 0.0, 0.0, 0.0};
  const auto it = std::upper_bound(t.begin(), t.end(), t_s);
  const std::size_t i = static_cast<std::size_t>(it - t.begin()) - 1;
  const double h = t[i + 1] - t[i];
  const double a = (t[i + 1] - t_s) / h;  // weight of sample i
  const double b = (t_s - t[i]) / h;      // weight of sample i+1
  const double mi = m_[i];
  const double mj = m_[i + 1];
  // S(t) = a y_i + b y_{i+1} + ((a³ − a) M_i + (b³ − b) M_{i+1}) h²/6
  const double pos = a * y[i] + b * y[i + 1] + ((a * a * a - a) * mi + (b * b * b - b) * mj) * h * h / 6.0;
  const double vel = (y[i + 1] - y[i]) / h - (3.0 * a * a - 1.0) * h * mi / 6.0 + (3.0 * b * b - 1.0) * h * mj / 6.0;
  const double acc = a * mi + b * mj;
  const double jerk = (mj - mi) / h;
  return {pos, vel, acc, jerk};
}

}  // namespace ehs
