#include "ehs/core/sim/run.hpp"

namespace ehs {

AnyController make_controller(const Scenario& s) {
  switch (s.controller_type) {
    case ControllerType::robust_nn_backstepping: return AnyController(std::in_place_type<RobustNnBackstepping>, s.controller);
    case ControllerType::robust_backstepping: {
      RobustNnConfig c = s.controller;
      c.nn_enabled = false;
      return AnyController(std::in_place_type<RobustNnBackstepping>, c);
    }
    case ControllerType::pid: return AnyController(std::in_place_type<Pid>, s.pid, s.nominal().spool);
    case ControllerType::backstepping:
      return AnyController(std::in_place_type<Backstepping>, s.backstepping, s.nominal());
    case ControllerType::aux_backstepping:
      return AnyController(std::in_place_type<AuxBackstepping>, s.backstepping, s.aux_backstepping, s.nominal());
  }
  return AnyController(std::in_place_type<RobustNnBackstepping>, s.controller);
}

}  // namespace ehs
