#include "ehs/core/control/controller_type.hpp"

#include <stdexcept>
#include <string>

namespace ehs {

std::string_view to_string(ControllerType type) noexcept {
  switch (type) {
    case ControllerType::robust_nn_backstepping: return "robust_nn_backstepping";
    case ControllerType::robust_backstepping: return "robust_backstepping";
    case ControllerType::pid: return "pid";
    case ControllerType::backstepping: return "backstepping";
    case ControllerType::aux_backstepping: return "aux_backstepping";
  }
  return "robust_nn_backstepping";
}

ControllerType parse_controller_type(std::string_view name) {
  std::string names;
  for (const auto t : kAllControllers) {
    if (to_string(t) == name) return t;
    names.append(names.empty() ? "" : ", ").append(to_string(t));
  }
  throw std::invalid_argument("controller \"" + std::string(name) + "\": must be one of " + names);
}

std::string_view describe(ControllerType type) noexcept {
  switch (type) {
    case ControllerType::robust_nn_backstepping:
      return "the paper's robust backstepping, eqs. (11)-(25), with the single-neuron NN saturation "
             "compensator of eqs. (26)-(27)";
    case ControllerType::robust_backstepping:
      return "the paper's robust backstepping without the NN term (its \"without NN\" case)";
    case ControllerType::pid:
      return "PID with filtered derivative, velocity feed-forward and anti-windup (back-calculation, "
             "clamping or none; Astrom & Hagglund 2006)";
    case ControllerType::backstepping:
      return "model-based backstepping with nominal parameters, saturation not seen (Kaddissi, Kenne "
             "& Saad 2007)";
    case ControllerType::aux_backstepping:
      return "backstepping with an auxiliary system driven by the saturation excess (Chen, Ge & Ren "
             "2011)";
  }
  return "";
}

}  // namespace ehs
