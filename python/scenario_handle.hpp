#pragma once
/// \file A validated Scenario together with how it was made: the built-in paper scenario, a
/// file or a TOML text, and the overrides applied over it, in order. Adding overrides resolves
/// the whole again, exactly as `ehsctl run FILE --set A --set B` does, so that a key whose
/// default follows another (controller.supply_pressure_pa follows plant.supply_pressure_pa
/// unless set) keeps following it.

#include <filesystem>
#include <string>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/io/scenario_file.hpp"

namespace ehs::bindings {

class ScenarioHandle {
 public:
  /// Each throws io::ScenarioError listing every problem.
  [[nodiscard]] static ScenarioHandle builtin(std::vector<io::Override> overrides);
  [[nodiscard]] static ScenarioHandle file(const std::filesystem::path& path, std::vector<io::Override> overrides);
  [[nodiscard]] static ScenarioHandle text(std::string toml, std::string source_name,
                                           std::vector<io::Override> overrides);

  /// The same source with `more` applied after the overrides it already has. A file is read
  /// again.
  [[nodiscard]] ScenarioHandle with_overrides(const std::vector<io::Override>& more) const;

  [[nodiscard]] const Scenario& scenario() const noexcept { return scenario_; }
  /// "built-in", the file's path, or the text's source name.
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  [[nodiscard]] const std::vector<io::Override>& overrides() const noexcept { return overrides_; }

 private:
  enum class Kind { builtin, file, text };
  ScenarioHandle(Kind kind, std::string source, std::string toml, std::vector<io::Override> overrides);

  Kind kind_;
  std::string source_;
  std::string toml_;  ///< Kind::text only.
  std::vector<io::Override> overrides_;
  Scenario scenario_;
};

}  // namespace ehs::bindings
