#include "ehs/core/reference/prefiltered_step.hpp"

#include <cmath>
#include <string>

namespace ehs {

void PrefilteredStepParams::validate(check::Problems& problems) const {
  if (waypoints_m.empty()) {
    problems.add_text("reference.waypoints_m", "[]", "must list at least one position [m]");
  }
  for (std::size_t i = 0; i < waypoints_m.size(); ++i) {
    problems.finite("reference.waypoints_m[" + std::to_string(i) + "]", waypoints_m[i]);
  }
  problems.positive("reference.dwell_s", dwell_s);
  problems.positive("reference.prefilter_bandwidth_rad_s", prefilter_bandwidth_rad_s);
}

void PrefilteredStepParams::validate() const { check::throw_if_invalid(*this); }

PrefilteredStep::PrefilteredStep(const PrefilteredStepParams& params) : p_(params) { p_.validate(); }

ReferenceSample PrefilteredStep::sample(double t_s) const noexcept {
  const double w = p_.prefilter_bandwidth_rad_s;
  ReferenceSample r{p_.waypoints_m.front(), 0.0, 0.0, 0.0};
  for (std::size_t i = 1; i < p_.waypoints_m.size(); ++i) {
    const double tau = t_s - static_cast<double>(i) * p_.dwell_s;
    if (tau < 0.0) break;
    const double jump = p_.waypoints_m[i] - p_.waypoints_m[i - 1];
    const double x = w * tau;
    const double ex = std::exp(-x);
    r.y_m += jump * (1.0 - ex * (1.0 + x + x * x / 2.0 + x * x * x / 6.0));
    r.dy_m_s += jump * w * ex * x * x * x / 6.0;
    r.ddy_m_s2 += jump * w * w * ex * (x * x / 2.0 - x * x * x / 6.0);
    r.dddy_m_s3 += jump * w * w * w * ex * (x - x * x + x * x * x / 6.0);
  }
  return r;
}

std::vector<Move> PrefilteredStep::moves() const {
  std::vector<Move> out;
  for (std::size_t i = 1; i < p_.waypoints_m.size(); ++i) {
    if (p_.waypoints_m[i] != p_.waypoints_m[i - 1]) {
      out.push_back({static_cast<double>(i) * p_.dwell_s, p_.waypoints_m[i - 1], p_.waypoints_m[i]});
    }
  }
  return out;
}

}  // namespace ehs
