#include "ehs/core/control/pid.hpp"

#include <stdexcept>
#include <string>

// The configuration's side of the PID: its checks, its names, and the constructor that
// validates before it builds the law. Host only: the law itself (pid.cpp) is what the
// embedded build compiles, with no exceptions (controller.hpp: Prevalidated).

namespace ehs {

std::string_view to_string(AntiWindup a) noexcept {
  switch (a) {
    case AntiWindup::back_calculation: return "back_calculation";
    case AntiWindup::clamping: return "clamping";
    case AntiWindup::none: return "none";
  }
  return "back_calculation";
}

AntiWindup parse_anti_windup(std::string_view name) {
  for (const auto a : {AntiWindup::back_calculation, AntiWindup::clamping, AntiWindup::none}) {
    if (to_string(a) == name) return a;
  }
  throw std::invalid_argument("anti-windup \"" + std::string(name) +
                              "\": must be \"back_calculation\", \"clamping\" or \"none\"");
}

void PidConfig::validate(check::Problems& problems) const {
  // Each gain's own bound as describe() declares it (the filter's bound against the sample
  // time is check_sample_time's, pid.hpp).
  check::check_value_bounds(problems, *this);
}

void PidConfig::validate() const { check::throw_if_invalid(*this); }

Pid::Pid(const PidConfig& config, const SpoolLimits& spool) : Pid((config.validate(), config), spool, kPrevalidated) {}

}  // namespace ehs
