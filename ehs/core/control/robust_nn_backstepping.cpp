#include "ehs/core/control/robust_nn_backstepping.hpp"

#include <cmath>

#include "ehs/core/validation.hpp"

namespace ehs {

void RobustNnConfig::validate(check::Problems& problems) const {
  problems.positive("controller.k_e", k_e);
  problems.positive("controller.k_r", k_r);
  problems.positive("controller.k_z", k_z);
  problems.positive("controller.gamma_w", gamma_w);
  problems.positive("controller.k_w", k_w);
  problems.positive("controller.rho_r", rho_r);
  problems.positive("controller.rho_z", rho_z);
  problems.positive("controller.eps_r", eps_r);
  problems.positive("controller.eps_z", eps_z);
  problems.positive("controller.xi", xi);
  problems.positive("controller.sigma_input_scale_per_pa", sigma_input_scale_per_pa);
  const bool bound_ok = !std::isnan(weight_bound) && weight_bound > 0.0;
  if (!bound_ok) {
    problems.add("controller.weight_bound", weight_bound, "must be > 0 (inf disables the projection)");
  }
  if (problems.finite("controller.w_hat_initial", w_hat_initial) && bound_ok &&
      std::abs(w_hat_initial) > weight_bound) {
    problems.add("controller.w_hat_initial", w_hat_initial,
                 "must satisfy |w_hat_initial| <= controller.weight_bound = " +
                     check::format_value(weight_bound));
  }
  problems.positive("controller.theta_floor_pa", theta_floor_pa);
  if (supply_pressure_pa) problems.positive("controller.supply_pressure_pa", *supply_pressure_pa);
}

void RobustNnConfig::validate() const { check::throw_if_invalid(*this); }

RobustNnBackstepping::RobustNnBackstepping(const RobustNnConfig& config, const ActuatorParams& nominal)
    : c_(config),
      supply_pressure_pa_(config.supply_pressure_pa.value_or(nominal.supply_pressure_pa)),
      valve_law_(config.valve_law.value_or(nominal.valve_law)) {
  c_.validate();
  nominal.validate();
  sqrt_xi_ = std::sqrt(c_.xi);
  rho_r2_ = c_.rho_r * c_.rho_r;
  rho_z2_ = c_.rho_z * c_.rho_z;
  sqrt_p_s_ = theta_z0_for(0.0, 0.0);
  inv_sqrt_p_s_ = 1.0 / sqrt_p_s_;
  reset();
}

}  // namespace ehs
