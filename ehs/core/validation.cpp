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
SpelledText argument_text(const std::vector<ArgumentError::Given>& given, SpelledText problem) {
  SpelledText out;
  bool first = true;
  for (const auto& g : given) {
    if (!first) out.append(", ");
    first = false;
    out.append(ArgumentValue{g.argument, g.value, g.value});
  }
  return out.append(": ").append(problem);
}
}  // namespace

std::string ArgumentValue::shown(FrontEnd front_end) const {
  std::string out;
  if (front_end == FrontEnd::command_line) return out.append(argument.option).append(" ").append(option_value);
  return out.append(argument.keyword).append("=").append(keyword_value);
}

SpelledText& SpelledText::append(std::string text) {
  if (!text.empty()) pieces_.push_back({std::move(text), std::nullopt});
  return *this;
}
SpelledText& SpelledText::append(ArgumentValue argument) {
  pieces_.push_back({std::string(), std::move(argument)});
  return *this;
}
SpelledText& SpelledText::append(const SpelledText& more) {
  pieces_.insert(pieces_.end(), more.pieces_.begin(), more.pieces_.end());
  return *this;
}
std::string SpelledText::shown(FrontEnd front_end) const {
  std::string out;
  for (const Piece& p : pieces_) out.append(p.argument ? p.argument->shown(front_end) : p.text);
  return out;
}

ArgumentError::ArgumentError(std::vector<Given> given, SpelledText problem)
    : SpelledError(argument_text(given, std::move(problem))), given_(std::move(given)) {}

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
