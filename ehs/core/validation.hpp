#pragma once
/// \file Checks for user-supplied parameters. A check that fails records a Problem naming
/// the field, the value and what is allowed, e.g.
///   "plant.mass_kg = -3: must be finite and > 0".
/// Field names are the scenario file's keys (docs/scenarios.md), so that a reader of a file
/// can map a problem to its line. Every validate() collects all problems of a struct before
/// anything throws; ValidationError carries them all.

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/core/parameters.hpp"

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

/// A command's argument (not a scenario key), as each front-end spells it: ehs.linearize()'s
/// keyword "at" is the command line's "--at".
struct Argument {
  std::string_view keyword;  ///< Python's keyword argument ("at_frequency_hz")
  std::string_view option;   ///< the command line's option ("--at-frequency")
};

/// Which front-end shows a refused argument.
enum class FrontEnd { command_line, python };

/// An argument with a value, as each front-end takes it: the command line's option and value
/// ("--columns t=time:ms"), Python's keyword and value ("columns='t=time:ms'"). Both a refused
/// argument and a message's suggestion are one.
struct ArgumentValue {
  Argument argument;
  std::string option_value;   ///< the command line's ("t=time:ms")
  std::string keyword_value;  ///< Python's ("'t=time:ms'")
  [[nodiscard]] std::string shown(FrontEnd front_end) const;
};

/// A message for both front-ends: plain text, with the arguments it names or suggests spelled
/// by the front-end that shows it (shown()). The library writes one; neither front-end edits it.
class SpelledText {
 public:
  SpelledText() = default;
  SpelledText(std::string text) { append(std::move(text)); }  // NOLINT: plain text converts
  SpelledText(const char* text) : SpelledText(std::string(text)) {}  // NOLINT
  SpelledText& append(std::string text);
  SpelledText& append(const char* text) { return append(std::string(text)); }
  SpelledText& append(ArgumentValue argument);
  SpelledText& append(const SpelledText& more);
  [[nodiscard]] std::string shown(FrontEnd front_end) const;
  [[nodiscard]] bool empty() const noexcept { return pieces_.empty(); }

 private:
  struct Piece {
    std::string text;
    std::optional<ArgumentValue> argument;
  };
  std::vector<Piece> pieces_;
};

/// A refusal whose message names the command's arguments (SpelledText): what() is Python's
/// spelling, shown(FrontEnd::command_line) the command line's.
class SpelledError : public std::invalid_argument {
 public:
  explicit SpelledError(SpelledText text)
      : std::invalid_argument(text.shown(FrontEnd::python)), text_(std::move(text)) {}
  [[nodiscard]] std::string shown(FrontEnd front_end) const { return text_.shown(front_end); }

 private:
  SpelledText text_;
};

/// A refused argument of a command's request: the arguments it is about with their values as
/// given, and what is wrong. The library validates a request once and throws this; each
/// front-end shows it in its own spelling (shown()):
///   command line: "--at y=0.5: Y must be in [0, plant.stroke_m = 0.058] m"
///   Python:       "at=y=0.5: Y must be in [0, plant.stroke_m = 0.058] m"
/// what() is Python's.
class ArgumentError : public SpelledError {
 public:
  struct Given {
    Argument argument;
    std::string value;  ///< as the message shows it ("y=0.5", "'x=3'", "10 Hz")
  };
  ArgumentError(std::vector<Given> given, SpelledText problem);
  ArgumentError(Argument argument, std::string value, SpelledText problem)
      : ArgumentError(std::vector<Given>{{argument, std::move(value)}}, std::move(problem)) {}
  [[nodiscard]] const std::vector<Given>& given() const noexcept { return given_; }

 private:
  std::vector<Given> given_;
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

/// Checks every number T::describe lists (and every override of the nominal plant's, when
/// set) against the bound its `allowed` text starts with (value_bound: finite, > 0, >= 0,
/// < 0, > 0 or inf), naming it "section.key"; the bounds on other keys are left to T's
/// validate(). So that a number's own bound is declared once, beside it.
template <DescribedParameters T>
void check_value_bounds(Problems& problems, const T& x);

namespace detail {
/// Records `field` = v unless v keeps the bound `allowed` starts with.
inline void check_bound(Problems& problems, const std::string& field, std::string_view allowed, double v) {
  switch (value_bound(allowed)) {
    case ValueBound::finite: problems.finite(field, v); break;
    case ValueBound::positive: problems.positive(field, v); break;
    case ValueBound::non_negative: problems.non_negative(field, v); break;
    case ValueBound::negative:
      if (!(std::isfinite(v) && v < 0.0)) problems.add(field, v, "must be finite and < 0");
      break;
    case ValueBound::positive_or_infinite:
      if (!(v > 0.0)) problems.add(field, v, "must be > 0, or inf");
      break;
    case ValueBound::relational: break;
  }
}

template <class T>
struct ValueBoundChecker : NullFieldVisitor<T> {
  Problems& problems;
  const T& x;
  std::string_view section_name;
  ValueBoundChecker(Problems& p, const T& t) : problems(p), x(t) {}
  [[nodiscard]] std::string field(std::string_view key) const {
    std::string f(section_name);
    return f.append(".").append(key);
  }
  void section(std::string_view name) { section_name = name; }
  template <class M, class... Rest>
  void number(std::string_view key, std::string_view unit, std::string_view allowed, std::string_view doc,
              M T::*first, Rest... rest) {
    number(key, unit, allowed, doc, ParameterTags{}, first, rest...);
  }
  template <class M, class... Rest>
  void number(std::string_view key, std::string_view, std::string_view allowed, std::string_view, ParameterTags,
              M T::*first, Rest... rest) {
    const auto& head = x.*first;
    if constexpr (sizeof...(Rest) == 0) {
      check_bound(problems, field(key), allowed, static_cast<double>(head));
    } else {
      check_bound(problems, field(key), allowed, static_cast<double>((head .* ... .* rest)));
    }
  }
  // An override of the nominal plant's value: its bound, when it is set.
  void number_or_plant(std::string_view key, std::string_view, std::string_view allowed, std::string_view,
                       std::optional<double> T::*m, double ActuatorParams::*) {
    if (x.*m) check_bound(problems, field(key), allowed, *(x.*m));
  }
};
}  // namespace detail

template <DescribedParameters T>
void check_value_bounds(Problems& problems, const T& x) {
  detail::ValueBoundChecker<T> checker(problems, x);
  T::describe(checker);
}

}  // namespace check
}  // namespace ehs
