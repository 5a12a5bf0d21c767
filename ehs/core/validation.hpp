#pragma once
/// \file Checks for user-supplied parameters. A check that fails records a Problem naming
/// the field, the value and what is allowed, e.g.
///   "plant.mass_kg = -3: must be finite and > 0".
/// Field names are the scenario file's keys (docs/scenarios.md), so that a reader of a file
/// can map a problem to its line. Every validate() collects all problems of a struct before
/// anything throws; ValidationError carries them all.

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ehs {

/// One rejected value: "field = value: allowed".
struct Problem {
  std::string field;    ///< Scenario key, e.g. "plant.mass_kg".
  std::string value;    ///< The value as text ("-3", "nan", "\"fast\"").
  std::string allowed;  ///< What is allowed, e.g. "must be finite and > 0".
  [[nodiscard]] std::string message() const;
};

/// Thrown by validate(): what() lists every problem, one per line.
class ValidationError : public std::invalid_argument {
 public:
  explicit ValidationError(std::vector<Problem> problems);
  [[nodiscard]] const std::vector<Problem>& problems() const noexcept { return problems_; }

 private:
  std::vector<Problem> problems_;
};

namespace check {

/// Shortest round-trip text of a double ("2.5e-11", "inf", "nan").
[[nodiscard]] std::string format_value(double v);

/// Collects the problems of one or more validate() calls.
class Problems {
 public:
  void add(std::string_view field, double value, std::string_view allowed);
  void add_text(std::string_view field, std::string_view value, std::string_view allowed);

  // Each returns true when the value passes, and records a problem otherwise.
  bool finite(std::string_view field, double v);
  bool positive(std::string_view field, double v);      ///< finite and > 0
  bool non_negative(std::string_view field, double v);  ///< finite and ≥ 0

  [[nodiscard]] bool empty() const noexcept { return items_.empty(); }
  [[nodiscard]] const std::vector<Problem>& items() const noexcept { return items_; }
  /// Throws ValidationError with every problem recorded so far, if any.
  void throw_if_any() const;

 private:
  std::vector<Problem> items_;
};

/// Runs `x.validate(problems)` and throws ValidationError with everything it recorded: the
/// body of every throwing validate().
template <typename T>
void throw_if_invalid(const T& x) {
  Problems problems;
  x.validate(problems);
  problems.throw_if_any();
}

/// Throws a ValidationError with the single problem "field = value: allowed".
[[noreturn]] void fail(std::string_view field, double value, std::string_view allowed);

}  // namespace check
}  // namespace ehs
