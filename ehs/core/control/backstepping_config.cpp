#include "ehs/core/control/backstepping.hpp"

// The configuration's side of the model-based backstepping: its checks, its names, and the constructor that
// validates before it builds the law. Host only: the law itself (backstepping.cpp) is what the
// embedded build compiles, with no exceptions (controller.hpp: Prevalidated).

namespace ehs {

void BacksteppingConfig::validate(check::Problems& problems) const {
  check::check_value_bounds(problems, *this);  // each gain's bound, as describe() declares it
}

void BacksteppingConfig::validate() const { check::throw_if_invalid(*this); }

BacksteppingModel::BacksteppingModel(const BacksteppingConfig& config, const ActuatorParams& nominal)
    : BacksteppingModel((config.validate(), nominal.validate(), config), nominal, kPrevalidated) {}

Backstepping::Backstepping(const BacksteppingConfig& config, const ActuatorParams& nominal)
    : Backstepping((config.validate(), nominal.validate(), config), nominal, kPrevalidated) {}

}  // namespace ehs
