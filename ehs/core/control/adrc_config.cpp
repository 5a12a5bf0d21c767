#include "ehs/core/control/adrc.hpp"

#include <stdexcept>
#include <string>

// The configuration's side of ADRC: its checks, its names, and the constructor that
// validates before it builds the law. Host only: the law itself (adrc.cpp) is what the
// embedded build compiles, with no exceptions (controller.hpp: Prevalidated).

namespace ehs {

std::string_view to_string(AdrcModel m) noexcept {
  switch (m) {
    case AdrcModel::first_order: return "first_order";
    case AdrcModel::third_order: return "third_order";
  }
  return "third_order";
}

AdrcModel parse_adrc_model(std::string_view name) {
  for (const auto m : {AdrcModel::first_order, AdrcModel::third_order}) {
    if (to_string(m) == name) return m;
  }
  throw std::invalid_argument("ADRC model \"" + std::string(name) + "\": must be \"first_order\" or \"third_order\"");
}

void AdrcConfig::validate(check::Problems& problems) const { check::check_value_bounds(problems, *this); }

void AdrcConfig::validate() const { check::throw_if_invalid(*this); }

Adrc::Adrc(const AdrcConfig& config, const ActuatorParams& nominal)
    : Adrc((config.validate(), nominal.validate(), config), nominal, kPrevalidated) {}

}  // namespace ehs
