#include "ehs/core/math/sampled_curve.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace ehs {

namespace {
constexpr TableInterpolation kInterpolations[] = {TableInterpolation::pchip, TableInterpolation::cubic,
                                                  TableInterpolation::linear};
}  // namespace

std::string_view to_string(TableInterpolation interpolation) noexcept {
  switch (interpolation) {
    case TableInterpolation::pchip: return "pchip";
    case TableInterpolation::cubic: return "cubic";
    case TableInterpolation::linear: return "linear";
  }
  return "pchip";
}

TableInterpolation parse_table_interpolation(std::string_view name) {
  std::string names;
  for (const auto i : kInterpolations) {
    if (to_string(i) == name) return i;
    names.append(names.empty() ? "" : ", ").append(to_string(i));
  }
  std::string text("interpolation \"");
  text.append(name).append("\": must be one of ").append(names);
  throw std::invalid_argument(text);
}

namespace {

// "line 7" of the file, or "row 3" (1-based) when the lines are not known.
std::string where(const std::vector<std::size_t>& lines, std::size_t n, std::size_t i) {
  std::string text(lines.size() == n ? "line " : "row ");
  return text.append(std::to_string(lines.size() == n ? lines[i] : i + 1));
}

std::string shown_file(std::string_view file) {
  std::string shown("(samples)");
  if (!file.empty()) shown.assign(1, '"').append(file).append(1, '"');
  return shown;
}

}  // namespace

void validate_samples(check::Problems& problems, const TableRole& role, std::string_view file,
                      const std::vector<double>& t_s, const std::vector<double>& y_m,
                      const std::vector<std::size_t>& lines) {
  // Text is built by append, not by operator+: GCC 12 warns falsely on the latter (-Wrestrict).
  const std::string shown = shown_file(file);
  auto add = [&](std::initializer_list<std::string_view> parts) {
    std::string text;
    for (const auto part : parts) text.append(part);
    problems.add_text(std::string(role.key), shown, text);
  };
  if (file.empty() && t_s.empty() && y_m.empty()) {
    const std::string_view section = role.key.substr(0, role.key.find('.'));
    std::string text(section);
    text.append(".type = \"csv\" needs the CSV file of t, ").append(role.value);
    problems.add_text(std::string(role.key), "\"\"", text);
    return;
  }
  if (t_s.size() < 2) {
    add({"holds ", std::to_string(t_s.size()), t_s.size() == 1 ? " row" : " rows", " of t, ", role.value, "; ",
         role.table, " needs at least 2"});
  }
  if (y_m.size() != t_s.size()) {
    add({std::to_string(y_m.size()), " values of ", role.value, " for ", std::to_string(t_s.size()),
         " times; a table needs one per time"});
    return;
  }
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!std::isfinite(t_s[i])) {
      add({where(lines, t_s.size(), i), ": t = ", check::format_value(t_s[i]), " must be finite"});
      break;
    }
    if (i > 0 && !(t_s[i] > t_s[i - 1])) {
      add({where(lines, t_s.size(), i), ": t = ", check::format_value(t_s[i]), " is not after the previous row's t = ",
           check::format_value(t_s[i - 1]), " (", where(lines, t_s.size(), i - 1), "); times must strictly increase"});
      break;
    }
  }
  for (std::size_t i = 0; i < y_m.size(); ++i) {
    if (!std::isfinite(y_m[i])) {
      add({where(lines, t_s.size(), i), ": ", role.value, " = ", check::format_value(y_m[i]), " must be finite"});
      break;
    }
  }
}

void validate_samples_horizon(check::Problems& problems, const TableRole& role, std::string_view file,
                              const std::vector<double>& t_s, const std::vector<std::size_t>& lines,
                              double duration_s) {
  if (t_s.empty()) return;
  const std::string shown = shown_file(file);
  const double tol = 1e-9 * duration_s;
  const std::string d = check::format_value(duration_s);
  if (t_s.front() > tol) {
    std::string text(where(lines, t_s.size(), 0));
    text.append(": the table starts at t = ").append(check::format_value(t_s.front()));
    text.append(" s, but ").append(role.value).append(" must be defined from t = 0; add a row at t = 0");
    problems.add_text(std::string(role.key), shown, text);
  } else if (t_s.back() < duration_s - tol) {
    std::string text("covers [");
    text.append(check::format_value(t_s.front())).append(", ").append(check::format_value(t_s.back()));
    text.append("] s but simulation.duration_s = ").append(d).append("; extend the table or shorten the run");
    problems.add_text(std::string(role.key), shown, text);
  }
}

SampledCurve::SampledCurve(std::vector<double> t_s, std::vector<double> values, TableInterpolation interpolation,
                           const TableRole& role)
    : t_(std::move(t_s)), v_(std::move(values)), interpolation_(interpolation) {
  {
    check::Problems problems;
    validate_samples(problems, role, "", t_, v_, {});
    problems.throw_if_any();
  }
  const std::size_t n = t_.size();
  const auto& t = t_;
  const auto& y = v_;
  switch (interpolation_) {
    case TableInterpolation::linear: return;
    case TableInterpolation::cubic: {
      // Natural cubic spline: h_{i−1} M_{i−1} + 2(h_{i−1} + h_i) M_i + h_i M_{i+1} = 6 (s_i − s_{i−1}),
      // s_i = (y_{i+1} − y_i)/h_i, M_0 = M_n = 0; solved by the Thomas algorithm.
      m_.assign(n, 0.0);
      if (n < 3) return;
      std::vector<double> c(n, 0.0), d(n, 0.0);
      for (std::size_t i = 1; i + 1 < n; ++i) {
        const double h0 = t[i] - t[i - 1];
        const double h1 = t[i + 1] - t[i];
        const double rhs = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
        const double diag = 2.0 * (h0 + h1) - h0 * c[i - 1];
        c[i] = h1 / diag;
        d[i] = (rhs - h0 * d[i - 1]) / diag;
      }
      for (std::size_t i = n - 2; i >= 1; --i) {
        m_[i] = d[i] - c[i] * m_[i + 1];
      }
      return;
    }
    case TableInterpolation::pchip: {
      // Secants δ_k = (y_{k+1} − y_k)/h_k; slopes d_k as SciPy's PchipInterpolator
      // (scipy/interpolate/_cubic.py, _find_derivatives and _edge_case).
      std::vector<double> h(n - 1), delta(n - 1);
      for (std::size_t k = 0; k + 1 < n; ++k) {
        h[k] = t[k + 1] - t[k];
        delta[k] = (y[k + 1] - y[k]) / h[k];
      }
      d_.assign(n, 0.0);
      if (n == 2) {  // one interval: the straight line
        d_[0] = d_[1] = delta[0];
        return;
      }
      const auto sign = [](double v) { return (v > 0.0) - (v < 0.0); };
      for (std::size_t k = 1; k + 1 < n; ++k) {
        // Weighted harmonic mean of δ_{k−1} and δ_k, w₁ = 2h_k + h_{k−1}, w₂ = h_k + 2h_{k−1};
        // 0 at a local extremum of the samples or next to a flat interval.
        if (sign(delta[k - 1]) * sign(delta[k]) <= 0) continue;
        const double w1 = 2.0 * h[k] + h[k - 1];
        const double w2 = h[k] + 2.0 * h[k - 1];
        d_[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
      }
      // Ends: the one-sided three-point formula d = ((2h₀ + h₁)δ₀ − h₀δ₁)/(h₀ + h₁), kept
      // shape-preserving: 0 if its sign is not δ₀'s, 3δ₀ if δ₀ and δ₁ differ in sign and |d| > 3|δ₀|.
      const auto edge = [&sign](double h0, double h1, double m0, double m1) {
        const double d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
        if (sign(d) != sign(m0)) return 0.0;
        if (sign(m0) != sign(m1) && std::abs(d) > 3.0 * std::abs(m0)) return 3.0 * m0;
        return d;
      };
      d_[0] = edge(h[0], h[1], delta[0], delta[1]);
      d_[n - 1] = edge(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
      return;
    }
  }
}

CurvePoint SampledCurve::sample(double t_s) const noexcept {
  const auto& t = t_;
  const auto& y = v_;
  if (t_s < t.front()) return {y.front(), 0.0, 0.0, 0.0};
  if (t_s > t.back()) return {y.back(), 0.0, 0.0, 0.0};
  // The interval [t_i, t_{i+1}) holding t_s; the last sample belongs to the last interval, so
  // that the run's first and last instants (t₀ = 0 and t_n = duration) see the derivatives of
  // the table, not of the hold outside it. (A NaN t_s lands there too, instead of past the end.)
  const auto it = std::upper_bound(t.begin(), t.end(), t_s);
  const std::size_t i = std::min(static_cast<std::size_t>(it - t.begin()), t.size() - 1) - 1;
  const double h = t[i + 1] - t[i];
  switch (interpolation_) {
    case TableInterpolation::linear: {
      // By the weights of the two samples: at a midpoint the value is their mean, rounded once.
      const double a = (t[i + 1] - t_s) / h;
      const double b = (t_s - t[i]) / h;
      return {a * y[i] + b * y[i + 1], (y[i + 1] - y[i]) / h, 0.0, 0.0};
    }
    case TableInterpolation::pchip: {
      // The cubic Hermite piece y_i + d_i x + c₂ x² + c₃ x³, x = t − t_i, with
      // c₂ = (3δ − 2d_i − d_{i+1})/h and c₃ = (d_i + d_{i+1} − 2δ)/h².
      const double x = t_s - t[i];
      const double delta = (y[i + 1] - y[i]) / h;
      const double d0 = d_[i];
      const double d1 = d_[i + 1];
      const double c2 = (3.0 * delta - 2.0 * d0 - d1) / h;
      const double c3 = (d0 + d1 - 2.0 * delta) / (h * h);
      return {y[i] + x * (d0 + x * (c2 + x * c3)), d0 + x * (2.0 * c2 + 3.0 * c3 * x), 2.0 * c2 + 6.0 * c3 * x,
              6.0 * c3};
    }
    case TableInterpolation::cubic: break;
  }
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
