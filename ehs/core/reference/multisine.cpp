#include "ehs/core/reference/multisine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "ehs/core/math/sincos.hpp"

namespace ehs {

namespace {
void each_finite(check::Problems& problems, const char* key, const std::vector<double>& v, bool positive) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string f = std::string(key) + "[" + std::to_string(i) + "]";
    if (positive) {
      problems.positive(f, v[i]);
    } else {
      problems.finite(f, v[i]);
    }
  }
}
}  // namespace

void MultiSineParams::validate(check::Problems& problems) const {
  problems.finite("reference.offset_m", offset_m);
  const std::size_t n = amplitudes_m.size();
  if (n == 0 || n > 16) {
    problems.add_text("reference.amplitudes_m", std::to_string(n) + " values",
                      "a multisine needs 1 to 16 components: give reference.amplitudes_m and "
                      "reference.frequencies_hz as arrays of the same length");
  }
  if (frequencies_hz.size() != n) {
    problems.add_text("reference.frequencies_hz", std::to_string(frequencies_hz.size()) + " values",
                      "must have as many values as reference.amplitudes_m (" + std::to_string(n) + ")");
  }
  if (!phases_rad.empty() && phases_rad.size() != n) {
    problems.add_text("reference.phases_rad", std::to_string(phases_rad.size()) + " values",
                      "must be empty (all 0) or have as many values as reference.amplitudes_m (" +
                          std::to_string(n) + ")");
  }
  each_finite(problems, "reference.amplitudes_m", amplitudes_m, false);
  each_finite(problems, "reference.frequencies_hz", frequencies_hz, true);
  each_finite(problems, "reference.phases_rad", phases_rad, false);
}

void MultiSineParams::validate() const { check::throw_if_invalid(*this); }

MultiSine::MultiSine(const MultiSineParams& params) : p_(params) {
  p_.validate();
  if (p_.phases_rad.empty()) p_.phases_rad.assign(p_.amplitudes_m.size(), 0.0);
  for (const double f : p_.frequencies_hz) omega_rad_s_.push_back(2.0 * std::numbers::pi * f);
}

ReferenceSample MultiSine::sample(double t_s) const noexcept {
  ReferenceSample r{p_.offset_m, 0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < omega_rad_s_.size(); ++i) {
    const double w = omega_rad_s_[i];
    const double a = p_.amplitudes_m[i];
    const double th = w * t_s + p_.phases_rad[i];
    const auto [s, c] = sin_cos(th);  // ehs/core/math/sincos.hpp
    r.y_m += a * s;
    r.dy_m_s += a * w * c;
    r.ddy_m_s2 -= a * w * w * s;
    r.dddy_m_s3 -= a * w * w * w * c;
  }
  return r;
}

double MultiSine::cycle_s() const noexcept {
  return 1.0 / *std::min_element(p_.frequencies_hz.begin(), p_.frequencies_hz.end());
}

}  // namespace ehs
