#pragma once
/// \file Scenario files: TOML text → a validated Scenario, with every problem reported at
/// once, each with where it came from ("paper.toml:12:11", "--set plant.mass_kg=-3").
///
/// Keys not given take the paper's values (ehs::paper_scenario), except that the controller's
/// assumed supply pressure and valve law follow the plant's unless set. The keys, their units
/// and ranges are listed by scenario_schema.hpp and docs/scenarios.md.

#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/validation.hpp"

namespace ehs::io {

/// The name of the section `ehsctl tune` reads its request from ([tune]: gains, objective,
/// constraints). The scenario parser accepts it and reads nothing from it.
inline constexpr std::string_view kTuneSection = "tune";

/// One problem with a scenario, and where it came from.
struct Diagnostic {
  std::string location;  ///< "file:line:column", "file", or "--set key=value"
  std::string key;       ///< The scenario key, e.g. "plant.mass_kg"; "" for a syntax error
  std::string text;      ///< What is wrong and what is allowed
  [[nodiscard]] std::string message() const;  ///< "location: text"
};

/// Thrown for a scenario that cannot be used; what() holds every diagnostic, one per line.
class ScenarioError : public std::invalid_argument {
 public:
  explicit ScenarioError(std::vector<Diagnostic> diagnostics);
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const noexcept { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// The assignments over a scenario, as each front-end takes them: --set on the command line,
/// overrides= in Python.
inline constexpr Argument kOverridesArgument{"overrides", "--set"};

/// One `section.key=value` assignment applied over the file, and what to call it in messages
/// (by default "--set section.key=value"; a shorthand flag such as --dt names itself).
struct Override {
  Override(std::string assignment_text);  // NOLINT: implicit, so a list of strings will do
  Override(const char* assignment_text) : Override(std::string(assignment_text)) {}  // NOLINT
  Override(std::string assignment_text, std::string origin_text);
  std::string assignment;
  std::string origin;
};

/// Reads, parses, overrides and validates a scenario file. Throws ScenarioError (for an
/// unreadable, over-large, empty or invalid file) listing every problem.
[[nodiscard]] Scenario load_scenario(const std::filesystem::path& file,
                                     std::span<const Override> overrides = {});

/// The same for TOML text; `source` names it in diagnostics. An empty text is an error
/// unless `allow_empty` (the built-in scenario with overrides).
[[nodiscard]] Scenario parse_scenario(std::string_view toml, std::string_view source,
                                      std::span<const Override> overrides = {},
                                      bool allow_empty = false);

/// The built-in paper scenario with `--set` overrides applied and validated.
[[nodiscard]] Scenario builtin_scenario(std::span<const Override> overrides = {});

/// The whole resolved scenario as a TOML document, every key with its unit and range as a
/// comment. parse_scenario(to_toml(s)) gives back s exactly.
[[nodiscard]] std::string to_toml(const Scenario& scenario);

/// Every key as a Markdown table: key, unit, default (the paper's), allowed, meaning.
/// docs/scenarios.md carries this table, and a test holds the two equal.
[[nodiscard]] std::string keys_markdown();

}  // namespace ehs::io
