#pragma once
/// \file The scenario file's keys, in one table: section, key, kind, unit, allowed range and
/// documentation, with how each reads and writes a Scenario. The parser, `ehsctl check`,
/// `--set` overrides, summary.json and docs/scenarios.md all come from this one table, so a
/// key cannot be parsed under one name and reported under another.
///
/// Units: every value is in SI units, and every key with a dimension ends in its unit
/// (`mass_kg`, `supply_pressure_pa`, `dt_s`). Dimensionless keys have no suffix.

#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "ehs/core/sim/scenario.hpp"

namespace ehs::io {

enum class ValueKind {
  number,   ///< TOML float or integer, stored as double
  boolean,  ///< TOML boolean
  choice,   ///< TOML string, one of FieldSpec::choices
  text,     ///< TOML string, any non-empty
  windows,  ///< TOML array of [t0, t1] pairs of numbers
  spread,   ///< TOML string: "none", "uniform 20%", "normal 5%", "uniform 50" (uncertainty.hpp)
  numbers,  ///< TOML array of numbers, stored as std::vector<double>
  integer,  ///< TOML integer (or a float with an integral value) in [min_value, max_value], stored as double
};

using FieldValue = std::variant<double, bool, std::string, std::vector<TimeWindow>, std::vector<double>>;

struct FieldSpec {
  std::string_view section;  ///< "" for a top-level key
  std::string_view key;
  ValueKind kind = ValueKind::number;
  std::string_view unit;     ///< SI unit as text ("kg", "Pa", "-")
  std::string_view allowed;  ///< Allowed range as text, for docs and `--help`
  std::string_view doc;
  std::vector<std::string_view> choices;  ///< For ValueKind::choice
  double min_value = 0.0;  ///< For ValueKind::integer (exact: at most 2^53)
  double max_value = 0.0;
  ParameterTags tags{};    ///< What the plant's key may be beyond its bound (parameters.hpp)
  std::function<FieldValue(const Scenario&)> get;
  std::function<void(Scenario&, const FieldValue&)> set;

  /// "section.key", or "key" at top level.
  [[nodiscard]] std::string full_key() const;
};

/// Every key, in file order.
[[nodiscard]] const std::vector<FieldSpec>& scenario_fields();
/// The sections, in file order (without the top level).
[[nodiscard]] const std::vector<std::string_view>& scenario_sections();
/// The field `section.key`, or nullptr.
[[nodiscard]] const FieldSpec* find_field(std::string_view section, std::string_view key);

/// The candidate closest to `word` by edit distance, when close enough to be a likely typo
/// (at most 1 edit for short words, a third of the length for long ones); else "".
[[nodiscard]] std::string closest_match(std::string_view word, std::span<const std::string_view> candidates);

/// A value as TOML text: numbers in shortest round-trip form ("2.5e-11", "40.0", "inf"),
/// strings quoted, windows as [[22.0, 23.0]].
[[nodiscard]] std::string toml_text(const FieldValue& value);

/// True when `a` and `b` hold the same value for every key of the given sections, except the
/// keys listed (full keys, e.g. "controller.nn_enabled"). Used to tell whether a run is the
/// paper's study, so that the paper's numbers are shown beside it only then.
[[nodiscard]] bool same_values(const Scenario& a, const Scenario& b,
                               std::span<const std::string_view> sections,
                               std::span<const std::string_view> except = {});

}  // namespace ehs::io
