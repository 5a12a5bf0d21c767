#include "ehs/core/validation.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ehs::check {

std::string format_value(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void fail(std::string_view field, double value, std::string_view allowed) {
  std::string msg;
  msg.append(field).append(" = ").append(format_value(value)).append(": ").append(allowed);
  throw std::invalid_argument(msg);
}

void finite(std::string_view field, double v) {
  if (!std::isfinite(v)) fail(field, v, "must be a finite number");
}

void positive(std::string_view field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) fail(field, v, "must be finite and > 0");
}

void non_negative(std::string_view field, double v) {
  if (!std::isfinite(v) || !(v >= 0.0)) fail(field, v, "must be finite and >= 0");
}

}  // namespace ehs::check
