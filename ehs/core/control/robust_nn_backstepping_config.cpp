#include "ehs/core/control/robust_nn_backstepping.hpp"

#include <cmath>

#include "ehs/core/validation.hpp"

// The configuration's side of the paper's law: its checks, its names, and the constructor that
// validates before it builds the law. Host only: the law itself (robust_nn_backstepping.cpp) is what the
// embedded build compiles, with no exceptions (controller.hpp: Prevalidated).

namespace ehs {

void RobustNnConfig::validate(check::Problems& problems) const {
  // Each number's own bound as describe() declares it; below, the bound between two keys.
  check::check_value_bounds(problems, *this);
  if (std::isfinite(w_hat_initial) && weight_bound > 0.0 && std::abs(w_hat_initial) > weight_bound) {
    problems.add("controller.w_hat_initial", w_hat_initial,
                 "must satisfy |w_hat_initial| <= controller.weight_bound = " +
                     check::format_value(weight_bound));
  }
}

void RobustNnConfig::validate() const { check::throw_if_invalid(*this); }

template <std::floating_point T>
BasicRobustNnBackstepping<T>::BasicRobustNnBackstepping(const RobustNnConfig& config, const ActuatorParams& nominal)
    : BasicRobustNnBackstepping((config.validate(), nominal.validate(), config), nominal, kPrevalidated) {}

template BasicRobustNnBackstepping<double>::BasicRobustNnBackstepping(const RobustNnConfig&, const ActuatorParams&);
template BasicRobustNnBackstepping<float>::BasicRobustNnBackstepping(const RobustNnConfig&, const ActuatorParams&);

}  // namespace ehs
