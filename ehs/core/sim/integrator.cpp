#include "ehs/core/sim/integrator.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "ehs/core/sim/integrator_registry.hpp"

namespace ehs {

namespace {

constexpr auto kNames = [] {
  std::array<std::string_view, IntegratorRegistry::size + 1> names{};
  names[0] = kAutoIntegratorName;
  for (std::size_t i = 0; i < kIntegratorInfos.size(); ++i) names[i + 1] = kIntegratorInfos[i].name;
  return names;
}();

constexpr bool names_unique() {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    for (std::size_t j = i + 1; j < kNames.size(); ++j) {
      if (kNames[i] == kNames[j]) return false;
    }
  }
  return true;
}
static_assert(names_unique(), "two integrators (or one and \"auto\") share a name");

}  // namespace

std::span<const IntegratorInfo> integrator_infos() noexcept { return kIntegratorInfos; }

const IntegratorInfo& info(Integrator method) noexcept { return kIntegratorInfos[method.method_index()]; }

std::string_view to_string(Integrator integrator) noexcept {
  return integrator.is_automatic() ? kAutoIntegratorName : info(integrator).name;
}

std::span<const std::string_view> integrator_names() noexcept { return kNames; }

Integrator parse_integrator(std::string_view name) {
  if (name == kAutoIntegratorName) return Integrator::automatic();
  for (std::size_t i = 0; i < kIntegratorInfos.size(); ++i) {
    if (kIntegratorInfos[i].name == name) return Integrator::method_at(i);
  }
  std::string list;
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    list.append(i == 0 ? "" : i + 1 == kNames.size() ? " or " : ", ").append("\"").append(kNames[i]).append("\"");
  }
  throw std::invalid_argument("integrator '" + std::string(name) + "': must be " + list);
}

std::string adaptive_integrator_names() {
  std::vector<std::string_view> names;
  for (const auto& m : kIntegratorInfos) {
    if (m.policy.adaptive) names.push_back(m.name);
  }
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    text.append(i == 0 ? "" : i + 1 == names.size() ? " and " : ", ").append(names[i]);
  }
  return text;
}

}  // namespace ehs
