#include "ehs/core/control/arc.hpp"

#include <cmath>

// The configuration's side of ARC: its checks, its names, and the constructor that
// validates before it builds the law. Host only: the law itself (arc.cpp) is what the
// embedded build compiles, with no exceptions (controller.hpp: Prevalidated).

namespace ehs {

void ArcConfig::validate(check::Problems& problems) const {
  check::check_value_bounds(problems, *this);
  if (!(std::isfinite(mass_bound_scale) && mass_bound_scale > 1.0)) {
    problems.add("arc.mass_bound_scale", mass_bound_scale, "must be finite and > 1");
  }
}

void ArcConfig::validate() const { check::throw_if_invalid(*this); }

Arc::Arc(const ArcConfig& config, const CommandFilterConfig& filter, const ActuatorParams& nominal)
    : Arc((config.validate(), filter.validate(), nominal.validate(), config), filter, nominal, kPrevalidated) {}

}  // namespace ehs
