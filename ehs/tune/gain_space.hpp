#pragma once
/// \file The gains `ehsctl tune` searches: scenario keys of the chosen controller's sections,
/// each with an interval, searched on a log scale when its lower bound is positive (gains
/// that span decades) and linearly otherwise.

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/io/scenario_schema.hpp"

namespace ehs::tune {

/// A gain request that cannot be used: the key, what is wrong and what is allowed.
class GainError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct GainRange {
  std::string key;                        ///< "controller.k_e"
  const io::FieldSpec* field = nullptr;   ///< The key's row of the scenario schema.
  double lower = 0.0;
  double upper = 0.0;
  bool log_scale = false;                 ///< lower > 0: searched as log10 of the gain.
};

/// The gains searched when none are named, with intervals that span 1.5-2 decades either side
/// of each law's shipped gains (the feed-forward of PID linearly from 0).
[[nodiscard]] std::vector<GainRange> default_gains(ControllerType type);

/// A checked range for `key` over [lower, upper] for the scenario `base` (whose controller the
/// key must belong to). `origin` names the request in messages ("--gains controller.k_e=[1,2]").
/// Throws GainError for an unknown key, a key that is not a number, a key of another
/// controller or of no controller, an empty or inverted or non-finite interval, or a bound
/// that the key does not allow.
[[nodiscard]] GainRange make_gain_range(const std::string& key, double lower, double upper, const Scenario& base,
                                        const std::string& origin);

/// Parses "KEY=[LOWER,UPPER]" (as --gains takes it) into make_gain_range.
[[nodiscard]] GainRange parse_gain_range(const std::string& text, const Scenario& base);

/// The point of the search space [0, 1]ⁿ (log or linear per gain) of these gain values.
[[nodiscard]] std::vector<double> to_unit(std::span<const GainRange> gains, std::span<const double> values);
/// The gain values of a point of [0, 1]ⁿ.
[[nodiscard]] std::vector<double> from_unit(std::span<const GainRange> gains, std::span<const double> unit);

/// The gains' values in `s`.
[[nodiscard]] std::vector<double> read_gains(std::span<const GainRange> gains, const Scenario& s);
/// Writes the gains' values into `s` (not validated here).
void write_gains(std::span<const GainRange> gains, std::span<const double> values, Scenario& s);

}  // namespace ehs::tune
