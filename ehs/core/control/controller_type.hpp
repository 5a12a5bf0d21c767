#pragma once
/// \file The controllers ehsctl offers, by the names scenarios, `ehsctl controllers` and
/// `ehsctl compare --controllers` use.

#include <array>
#include <string_view>

namespace ehs {

enum class ControllerType {
  robust_nn_backstepping,  ///< The paper's, eqs. (11)-(27) (controller.nn_enabled as given).
  robust_backstepping,     ///< The paper's without the NN term (nn_enabled forced false).
  pid,                     ///< pid.hpp
  backstepping,            ///< backstepping.hpp
  aux_backstepping,        ///< aux_backstepping.hpp
};

inline constexpr std::array<ControllerType, 5> kAllControllers = {
    ControllerType::robust_nn_backstepping, ControllerType::robust_backstepping, ControllerType::pid,
    ControllerType::backstepping, ControllerType::aux_backstepping};

[[nodiscard]] std::string_view to_string(ControllerType type) noexcept;
/// The inverse of to_string(); throws std::invalid_argument listing the names.
[[nodiscard]] ControllerType parse_controller_type(std::string_view name);
/// One line on what the controller is, with its reference.
[[nodiscard]] std::string_view describe(ControllerType type) noexcept;

}  // namespace ehs
