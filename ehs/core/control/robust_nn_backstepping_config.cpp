#include "ehs/core/control/robust_nn_backstepping.hpp"

#include <cmath>
#include <limits>
#include <type_traits>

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

namespace {

/// In float, each gain valid in double must stay what it is: finite, and not flushed to 0 (or to
/// a subnormal, which loses digits): |x| in [1.18e-38, 3.4e38] where x ≠ 0.
template <std::floating_point T>
void check_in_range_of(const RobustNnConfig& c, const ActuatorParams& nominal) {
  if constexpr (!std::is_same_v<T, double>) {
    check::Problems problems;
    const auto one = [&](const char* key, double x) {
      const double lo = static_cast<double>(std::numeric_limits<T>::min());
      const double hi = static_cast<double>(std::numeric_limits<T>::max());
      if (std::isfinite(x) && x != 0.0 && !(std::abs(x) >= lo && std::abs(x) <= hi)) {
        problems.add(key, x, "must be within the range of float for the law in single precision: |x| in [" +
                                 check::format_value(lo) + ", " + check::format_value(hi) + "]");
      }
    };
    one("controller.k_e", c.k_e);
    one("controller.k_r", c.k_r);
    one("controller.k_z", c.k_z);
    one("controller.gamma_w", c.gamma_w);
    one("controller.k_w", c.k_w);
    one("controller.rho_r", c.rho_r);
    one("controller.rho_z", c.rho_z);
    one("controller.eps_r", c.eps_r);
    one("controller.eps_z", c.eps_z);
    one("controller.xi", c.xi);
    one("controller.sigma_input_scale_per_pa", c.sigma_input_scale_per_pa);
    one("controller.weight_bound", c.weight_bound);
    one("controller.w_hat_initial", c.w_hat_initial);
    one("controller.theta_floor_pa", c.theta_floor_pa);
    one("plant.supply_pressure_pa", c.supply_pressure_pa.value_or(nominal.supply_pressure_pa));
    problems.throw_if_any();
  }
}

}  // namespace

template <std::floating_point T>
BasicRobustNnBackstepping<T>::BasicRobustNnBackstepping(const RobustNnConfig& config, const ActuatorParams& nominal)
    : BasicRobustNnBackstepping(
          (config.validate(), nominal.validate(), check_in_range_of<T>(config, nominal), config), nominal,
          kPrevalidated) {}

template BasicRobustNnBackstepping<double>::BasicRobustNnBackstepping(const RobustNnConfig&, const ActuatorParams&);
template BasicRobustNnBackstepping<float>::BasicRobustNnBackstepping(const RobustNnConfig&, const ActuatorParams&);

}  // namespace ehs
