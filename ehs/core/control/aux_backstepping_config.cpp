#include "ehs/core/control/aux_backstepping.hpp"

// The configuration's side of the auxiliary-system backstepping: its checks, its names, and the constructor that
// validates before it builds the law. Host only: the law itself (aux_backstepping.cpp) is what the
// embedded build compiles, with no exceptions (controller.hpp: Prevalidated).

namespace ehs {

void AuxBacksteppingConfig::validate(check::Problems& problems) const {
  check::check_value_bounds(problems, *this);  // c_λ > 0; μ > 0, or inf
}

void AuxBacksteppingConfig::validate() const { check::throw_if_invalid(*this); }

AuxBackstepping::AuxBackstepping(const BacksteppingConfig& stages, const AuxBacksteppingConfig& aux,
                                 const ActuatorParams& nominal)
    : AuxBackstepping((stages.validate(), aux.validate(), nominal.validate(), stages), aux, nominal, kPrevalidated) {}

}  // namespace ehs
