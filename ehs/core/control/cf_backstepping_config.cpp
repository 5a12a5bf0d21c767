#include "ehs/core/control/cf_backstepping.hpp"

// The configuration's side of the command-filtered backstepping: its checks, its names, and the constructor that
// validates before it builds the law. Host only: the law itself (cf_backstepping.cpp) is what the
// embedded build compiles, with no exceptions (controller.hpp: Prevalidated).

namespace ehs {

CfBackstepping::CfBackstepping(const RobustNnConfig& paper, const CommandFilterConfig& filter,
                               const DisturbanceObserverConfig& observer, const ActuatorParams& nominal)
    : CfBackstepping((paper.validate(), filter.validate(), observer.validate(), nominal.validate(), paper), filter,
                     observer, nominal, kPrevalidated) {}

}  // namespace ehs
