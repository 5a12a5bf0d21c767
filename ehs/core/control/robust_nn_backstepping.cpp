#include "ehs/core/control/robust_nn_backstepping.hpp"

#include <cmath>

namespace ehs {

template <std::floating_point T>
BasicRobustNnBackstepping<T>::BasicRobustNnBackstepping(const RobustNnConfig& config, const ActuatorParams& nominal,
                                                        Prevalidated) noexcept
    : c_(config),
      g_{static_cast<T>(config.k_e),      static_cast<T>(config.k_r),          static_cast<T>(config.k_z),
         static_cast<T>(config.gamma_w),  static_cast<T>(config.k_w),          static_cast<T>(config.rho_r),
         static_cast<T>(config.rho_z),    static_cast<T>(config.eps_r),        static_cast<T>(config.eps_z),
         static_cast<T>(config.xi),       static_cast<T>(config.sigma_input_scale_per_pa),
         static_cast<T>(config.weight_bound), static_cast<T>(config.theta_floor_pa)},
      supply_pressure_pa_(static_cast<T>(config.supply_pressure_pa.value_or(nominal.supply_pressure_pa))),
      valve_law_(config.valve_law.value_or(nominal.valve_law)) {
  friction_ = make_component(nominal.friction, nominal);
  inv_piston_area_ = 1.0 / nominal.piston_area_m2;
  sqrt_xi_ = std::sqrt(g_.xi);
  rho_r2_ = g_.rho_r * g_.rho_r;
  rho_z2_ = g_.rho_z * g_.rho_z;
  sqrt_p_s_ = theta_z0_for(T(0), T(0));
  inv_sqrt_p_s_ = T(1) / sqrt_p_s_;
  this->reset();
}

// The law in double (every loop's) and in float (a single-precision chip's: docs/embedded.md).
template class BasicRobustNnBackstepping<double>;
template class BasicRobustNnBackstepping<float>;

}  // namespace ehs
