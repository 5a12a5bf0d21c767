#pragma once
/// \file The plant a scenario's parameters describe: the paper's Actuator (eqs. 1-2) when no
/// option of the rig is on, byte for byte the paper's plant and its speed; else RigActuator
/// (valve dynamics, two chambers, friction, end stops, pressure limits). A std::variant, so
/// that each loop is instantiated for each and every call inside stays static.

#include <algorithm>
#include <cstddef>
#include <variant>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/model/rig_actuator.hpp"

namespace ehs {

using AnyPlant = std::variant<Actuator, RigActuator>;

/// The most states a plant has: what a buffer that holds any plant's state (the C API's
/// ehs_plant, the plant FMU) reserves.
inline constexpr std::size_t kMaxPlantStates = std::max(Actuator::kNumStates, RigActuator::kNumStates);

/// Validates (std::invalid_argument) and builds the plant of `params` and `load`.
[[nodiscard]] inline AnyPlant make_plant(const ActuatorParams& params, const LoadProfile& load = {}) {
  if (params.is_paper_plant()) return AnyPlant(std::in_place_type<Actuator>, params, load);
  return AnyPlant(std::in_place_type<RigActuator>, params, load);
}

}  // namespace ehs
