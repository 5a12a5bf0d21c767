#include "ehs/core/validation.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <utility>

namespace ehs {

namespace {
std::string join(const std::vector<Problem>& problems) {
  std::string out;
  for (const auto& p : problems) {
    if (!out.empty()) out += '\n';
    out += p.message();
  }
  return out;
}

// "--at y=0.5: problem" (the command line) or "at=y=0.5: problem" (Python).
std::string argument_text(const std::vector<ArgumentError::Given>& given, const std::string& problem, FrontEnd f) {
  std::string out;
  for (const auto& g : given) {
    if (!out.empty()) out += ", ";
    if (f == FrontEnd::command_line) {
      out.append(g.argument.option).append(" ").append(g.value);
    } else {
      out.append(g.argument.keyword).append("=").append(g.value);
    }
  }
  return out.append(": ").append(problem);
}
}  // namespace

ArgumentError::ArgumentError(std::vector<Given> given, std::string problem)
    : std::invalid_argument(argument_text(given, problem, FrontEnd::python)), given_(std::move(given)),
      problem_(std::move(problem)) {}

std::string ArgumentError::shown(FrontEnd front_end) const { return argument_text(given_, problem_, front_end); }

std::string Problem::message() const {
  std::string msg = field;
  msg.append(" = ").append(value).append(": ").append(allowed);
  return msg;
}

ValidationError::ValidationError(std::vector<Problem> problems)
    : std::invalid_argument(join(problems)), problems_(std::move(problems)) {}

namespace check {

std::string format_value(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void Problems::add(std::string_view field, double value, std::string_view allowed) {
  add_text(field, format_value(value), allowed);
}

void Problems::add_text(std::string_view field, std::string_view value, std::string_view allowed) {
  items_.push_back({std::string(field), std::string(value), std::string(allowed)});
}

bool Problems::finite(std::string_view field, double v) {
  if (std::isfinite(v)) return true;
  add(field, v, "must be a finite number");
  return false;
}

bool Problems::positive(std::string_view field, double v) {
  if (std::isfinite(v) && v > 0.0) return true;
  add(field, v, "must be finite and > 0");
  return false;
}

bool Problems::non_negative(std::string_view field, double v) {
  if (std::isfinite(v) && v >= 0.0) return true;
  add(field, v, "must be finite and >= 0");
  return false;
}

void Problems::throw_if_any() const {
  if (!items_.empty()) throw ValidationError(items_);
}

void fail(std::string_view field, double value, std::string_view allowed) {
  Problems p;
  p.add(field, value, allowed);
  p.throw_if_any();
  throw ValidationError({});  // not reached
}

}  // namespace check
}  // namespace ehs
