#include "scenario_handle.hpp"

#include <utility>

namespace ehs::bindings {

ScenarioHandle::ScenarioHandle(Kind kind, std::string source, std::string toml,
                               std::vector<io::Override> overrides)
    : kind_(kind), source_(std::move(source)), toml_(std::move(toml)), overrides_(std::move(overrides)) {
  switch (kind_) {
    case Kind::builtin:
      scenario_ = io::builtin_scenario(overrides_);
      break;
    case Kind::file:
      scenario_ = io::load_scenario(source_, overrides_);
      break;
    case Kind::text:
      scenario_ = io::parse_scenario(toml_, source_, overrides_);
      break;
  }
}

ScenarioHandle ScenarioHandle::builtin(std::vector<io::Override> overrides) {
  return {Kind::builtin, "built-in", "", std::move(overrides)};
}

ScenarioHandle ScenarioHandle::file(const std::filesystem::path& path, std::vector<io::Override> overrides) {
  return {Kind::file, path.string(), "", std::move(overrides)};
}

ScenarioHandle ScenarioHandle::text(std::string toml, std::string source_name, std::vector<io::Override> overrides) {
  return {Kind::text, std::move(source_name), std::move(toml), std::move(overrides)};
}

ScenarioHandle ScenarioHandle::with_overrides(const std::vector<io::Override>& more) const {
  std::vector<io::Override> all = overrides_;
  all.insert(all.end(), more.begin(), more.end());
  return {kind_, source_, toml_, std::move(all)};
}

}  // namespace ehs::bindings
