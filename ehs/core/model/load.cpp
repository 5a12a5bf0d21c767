#include "ehs/core/model/load.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace ehs {

std::string_view to_string(LoadType type) noexcept {
  switch (type) {
    case LoadType::constant: return "constant";
    case LoadType::step: return "step";
    case LoadType::sinusoid: return "sinusoid";
  }
  return "constant";
}

LoadType parse_load_type(std::string_view name) {
  for (const auto t : {LoadType::constant, LoadType::step, LoadType::sinusoid}) {
    if (to_string(t) == name) return t;
  }
  throw std::invalid_argument("load \"" + std::string(name) + "\": must be \"constant\", \"step\" or \"sinusoid\"");
}

void LoadProfile::validate(check::Problems& problems) const {
  problems.finite("load.step_n", step_n);
  problems.non_negative("load.step_time_s", step_time_s);
  problems.finite("load.amplitude_n", amplitude_n);
  problems.non_negative("load.frequency_hz", frequency_hz);
}

void LoadProfile::validate() const { check::throw_if_invalid(*this); }

}  // namespace ehs
