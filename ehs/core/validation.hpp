#pragma once
/// \file Checks for user-supplied parameters: each throws std::invalid_argument whose message
/// names the field, the value and what is allowed, e.g.
///   "actuator.mass_kg = -3: must be finite and > 0".

#include <string>
#include <string_view>

namespace ehs::check {

/// Shortest round-trip text of a double ("2.5e-11", "inf", "nan").
[[nodiscard]] std::string format_value(double v);

[[noreturn]] void fail(std::string_view field, double value, std::string_view allowed);

void finite(std::string_view field, double v);
void positive(std::string_view field, double v);      ///< finite and > 0
void non_negative(std::string_view field, double v);  ///< finite and ≥ 0

}  // namespace ehs::check
