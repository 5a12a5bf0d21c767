#include "ehs/core/model/valve.hpp"

#include <stdexcept>
#include <string>

namespace ehs {

std::string_view to_string(ValveLaw law) noexcept {
  switch (law) {
    case ValveLaw::signed_load_pressure: return "signed";
    case ValveLaw::unsigned_load_pressure: return "unsigned";
  }
  return "signed";
}

ValveLaw parse_valve_law(std::string_view name) {
  if (name == "signed") return ValveLaw::signed_load_pressure;
  if (name == "unsigned") return ValveLaw::unsigned_load_pressure;
  throw std::invalid_argument("valve law '" + std::string(name) +
                              "' is not known; expected one of: signed, unsigned");
}

}  // namespace ehs
