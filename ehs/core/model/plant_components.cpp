#include <stdexcept>
#include <string>

#include "ehs/core/model/plant_components.hpp"

namespace ehs::detail {

void throw_unknown_component(std::string_view what, std::string_view name, std::string_view names_joined) {
  throw std::invalid_argument(std::string(what) + " '" + std::string(name) + "' is not known; expected one of: " +
                              std::string(names_joined));
}

}  // namespace ehs::detail
