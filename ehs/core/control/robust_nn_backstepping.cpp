#include "ehs/core/control/robust_nn_backstepping.hpp"

#include <cmath>

namespace ehs {


RobustNnBackstepping::RobustNnBackstepping(const RobustNnConfig& config, const ActuatorParams& nominal,
                                           Prevalidated) noexcept
    : c_(config),
      supply_pressure_pa_(config.supply_pressure_pa.value_or(nominal.supply_pressure_pa)),
      valve_law_(config.valve_law.value_or(nominal.valve_law)) {
  friction_ = make_component(nominal.friction, nominal);
  inv_piston_area_ = 1.0 / nominal.piston_area_m2;
  sqrt_xi_ = std::sqrt(c_.xi);
  rho_r2_ = c_.rho_r * c_.rho_r;
  rho_z2_ = c_.rho_z * c_.rho_z;
  sqrt_p_s_ = theta_z0_for(0.0, 0.0);
  inv_sqrt_p_s_ = 1.0 / sqrt_p_s_;
  reset();
}

}  // namespace ehs
