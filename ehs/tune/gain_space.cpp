#include "ehs/tune/gain_space.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/core.h>

namespace ehs::tune {

namespace {

bool is_controller_section(std::string_view section) {
  for (const auto& info : kControllerInfos) {
    for (const auto s : info.sections) {
      if (s == section) return true;
    }
  }
  return false;
}

std::string sections_of(ControllerType type) {
  std::string list;
  for (const auto s : type.info().sections) list.append(list.empty() ? "" : ", ").append(fmt::format("[{}]", s));
  return list;
}

// Keys of a controller section that configure the law rather than tune it.
bool is_setting(const io::FieldSpec& f) {
  return f.full_key() == "controller.type" || f.full_key() == "controller.nn_enabled";
}

}  // namespace

std::vector<GainRange> default_gains(ControllerType type) {
  std::vector<GainRange> out;
  const Scenario base = [&] {
    Scenario s = paper_scenario(true);
    s.controller_type = type;
    return s;
  }();
  for (const TuneRange& d : type.info().tune_ranges) {
    out.push_back(make_gain_range(std::string(d.key), d.lower, d.upper, base, "the default gains"));
  }
  return out;
}

GainRange make_gain_range(const std::string& key, double lower, double upper, const Scenario& base,
                          const std::string& origin) {
  const auto dot = key.find('.');
  const std::string section = dot == std::string::npos ? "" : key.substr(0, dot);
  const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
  const io::FieldSpec* f = io::find_field(section, name);
  const ControllerType type = base.controller_type;
  if (f == nullptr) {
    std::vector<std::string> keys;
    std::vector<std::string_view> views;
    for (const auto& field : io::scenario_fields()) {
      if (is_controller_section(field.section) && field.kind == io::ValueKind::number) keys.push_back(field.full_key());
    }
    for (const auto& k : keys) views.push_back(k);
    const std::string guess = io::closest_match(key, views);
    throw GainError(fmt::format("{}: '{}' is not a scenario key{}; the gains of {} are the number keys of {}", origin,
                                key, guess.empty() ? std::string() : fmt::format(" (did you mean {}?)", guess),
                                type.name(), sections_of(type)));
  }
  if (!is_controller_section(f->section)) {
    throw GainError(fmt::format("{}: {} is not a controller gain; tune searches the keys of {} for {}", origin, key,
                                sections_of(type), type.name()));
  }
  const auto& own = type.info().sections;
  if (std::find(own.begin(), own.end(), f->section) == own.end()) {
    throw GainError(fmt::format("{}: {} is a gain of another controller; controller.type = \"{}\" reads {}", origin,
                                key, type.name(), sections_of(type)));
  }
  if (f->kind != io::ValueKind::number || is_setting(*f)) {
    throw GainError(fmt::format("{}: {} is a setting, not a number to tune", origin, key));
  }
  if (!std::isfinite(lower) || !std::isfinite(upper)) {
    throw GainError(fmt::format("{}: [{}, {}]: the bounds must be finite", origin, lower, upper));
  }
  if (!(lower < upper)) {
    throw GainError(fmt::format("{}: [{}, {}] is {}; give LOWER < UPPER", origin, lower, upper,
                                lower == upper ? "an empty interval" : "inverted"));
  }
  for (const double bound : {lower, upper}) {
    Scenario s = base;
    f->set(s, io::FieldValue(bound));
    try {
      s.validate();
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      throw GainError(fmt::format("{}: {} = {} is not allowed ({} must be {}): {}", origin, key, bound, key,
                                  f->allowed, msg.substr(0, msg.find('\n'))));
    }
  }
  return GainRange{key, f, lower, upper, lower > 0.0};
}

GainRange parse_gain_range(const std::string& text, const Scenario& base) {
  const std::string origin = "--gains " + text;
  const auto eq = text.find('=');
  const auto open = text.find('[', eq == std::string::npos ? 0 : eq);
  const auto comma = text.find(',', open == std::string::npos ? 0 : open);
  const auto close = text.find(']', comma == std::string::npos ? 0 : comma);
  if (eq == std::string::npos || eq == 0 || open == std::string::npos || comma == std::string::npos ||
      close == std::string::npos || close + 1 != text.size()) {
    throw GainError(fmt::format("{}: must read KEY=[LOWER,UPPER], e.g. --gains 'controller.k_e=[0.1,100]'", origin));
  }
  auto number = [&](std::size_t from, std::size_t to) {
    while (from < to && text[from] == ' ') ++from;
    while (to > from && text[to - 1] == ' ') --to;
    double v = 0.0;
    const auto r = std::from_chars(text.data() + from, text.data() + to, v);
    if (from == to || r.ec != std::errc() || r.ptr != text.data() + to) {
      throw GainError(fmt::format("{}: '{}' is not a number", origin, text.substr(from, to - from)));
    }
    return v;
  };
  const std::string key = text.substr(0, eq);
  return make_gain_range(key, number(open + 1, comma), number(comma + 1, close), base, origin);
}

std::vector<double> to_unit(std::span<const GainRange> gains, std::span<const double> values) {
  std::vector<double> u(gains.size());
  for (std::size_t i = 0; i < gains.size(); ++i) {
    const auto& g = gains[i];
    const double x = std::clamp(values[i], g.lower, g.upper);
    u[i] = g.log_scale ? (std::log10(x) - std::log10(g.lower)) / (std::log10(g.upper) - std::log10(g.lower))
                       : (x - g.lower) / (g.upper - g.lower);
    u[i] = std::clamp(u[i], 0.0, 1.0);
  }
  return u;
}

std::vector<double> from_unit(std::span<const GainRange> gains, std::span<const double> unit) {
  std::vector<double> x(gains.size());
  for (std::size_t i = 0; i < gains.size(); ++i) {
    const auto& g = gains[i];
    const double u = std::clamp(unit[i], 0.0, 1.0);
    x[i] = g.log_scale ? std::pow(10.0, std::log10(g.lower) + u * (std::log10(g.upper) - std::log10(g.lower)))
                       : g.lower + u * (g.upper - g.lower);
    x[i] = std::clamp(x[i], g.lower, g.upper);  // pow's last bit
  }
  return x;
}

std::vector<double> read_gains(std::span<const GainRange> gains, const Scenario& s) {
  std::vector<double> v;
  v.reserve(gains.size());
  for (const auto& g : gains) v.push_back(std::get<double>(g.field->get(s)));
  return v;
}

void write_gains(std::span<const GainRange> gains, std::span<const double> values, Scenario& s) {
  for (std::size_t i = 0; i < gains.size(); ++i) gains[i].field->set(s, io::FieldValue(values[i]));
}

}  // namespace ehs::tune
