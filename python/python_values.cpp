#include "python_values.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

namespace ehs::bindings {

namespace {

std::string repr_text(py::handle h) { return py::repr(h).cast<std::string>(); }

bool is_section(std::string_view name) {
  const auto& sections = io::scenario_sections();
  return std::find(sections.begin(), sections.end(), name) != sections.end();
}

std::string key_text(py::handle key, const std::string& where) {
  if (!py::isinstance<py::str>(key)) {
    throw py::type_error(where + ": a scenario key is a str such as 'plant.mass_kg', got " + repr_text(key));
  }
  return key.cast<std::string>();
}

}  // namespace

std::string toml_value(py::handle value, const std::string& origin) {
  // bool before int: True is an int in Python.
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
  if (py::isinstance<py::float_>(value)) return io::toml_text(io::FieldValue(value.cast<double>()));
  if (py::isinstance<py::str>(value)) return io::toml_text(io::FieldValue(value.cast<std::string>()));
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    std::string out = "[";
    std::size_t i = 0;
    for (const py::handle item : value) {
      if (i > 0) out += ", ";
      out += toml_value(item, origin + "[" + std::to_string(i) + "]");
      ++i;
    }
    return out + "]";
  }
  // numpy scalars and arrays: their Python equivalents.
  if (py::hasattr(value, "tolist") && !py::isinstance<py::dict>(value)) {
    const py::object plain = value.attr("tolist")();
    if (!plain.is(value)) return toml_value(plain, origin);
  }
  throw py::type_error(origin + ": a scenario value is a bool, int, float, str, a list of numbers or a list of [t0, t1] pairs, got " +
                       repr_text(value) + " (" + py::str(value.get_type().attr("__name__")).cast<std::string>() +
                       ")");
}

std::vector<io::Override> overrides_from(py::handle obj, std::string_view name) {
  std::vector<io::Override> out;
  if (obj.is_none()) return out;
  const std::string base(name);
  if (py::isinstance<py::dict>(obj)) {
    for (const auto& [k, v] : obj.cast<py::dict>()) {
      const std::string where = base + "[" + repr_text(k) + "]";
      const std::string key = key_text(k, where);
      if (py::isinstance<py::dict>(v)) {
        if (!is_section(key)) {
          throw py::type_error(where + ": only a section ([plant], [controller], ...) takes a dict of keys, and '" +
                               key + "' is not a section");
        }
        for (const auto& [k2, v2] : v.cast<py::dict>()) {
          const std::string where2 = where + "[" + repr_text(k2) + "]";
          out.emplace_back(key + "." + key_text(k2, where2) + "=" + toml_value(v2, where2), where2);
        }
      } else if (is_section(key)) {
        throw py::type_error(where + ": '" + key + "' is a section; give it a dict of its keys, e.g. {'" + key +
                             "': {...}}, or name the key as '" + key + ".KEY'");
      } else {
        out.emplace_back(key + "=" + toml_value(v, where), where);
      }
    }
    return out;
  }
  if (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    std::size_t i = 0;
    for (const py::handle item : obj) {
      const std::string where = base + "[" + std::to_string(i++) + "]";
      if (!py::isinstance<py::str>(item)) {
        throw py::type_error(where + ": a list of overrides holds 'section.key=value' strings, got " + repr_text(item));
      }
      out.emplace_back(item.cast<std::string>(), where);
    }
    return out;
  }
  throw py::type_error(base + ": overrides are a dict {'section.key': value} or a list of 'section.key=value' "
                       "strings, got " + repr_text(obj));
}

py::object to_python(const io::FieldValue& value) {
  if (const auto* d = std::get_if<double>(&value)) return py::float_(*d);
  if (const auto* b = std::get_if<bool>(&value)) return py::bool_(*b);
  if (const auto* s = std::get_if<std::string>(&value)) return py::str(*s);
  if (const auto* v = std::get_if<std::vector<double>>(&value)) {
    py::list out;
    for (const double x : *v) out.append(x);
    return out;
  }
  py::list windows;
  for (const auto& w : std::get<std::vector<TimeWindow>>(value)) {
    py::list pair;
    pair.append(w.t0_s);
    pair.append(w.t1_s);
    windows.append(pair);
  }
  return windows;
}

py::object to_python(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(value.get<double>());
    case nlohmann::json::value_t::string: return py::str(value.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& x : value) out.append(to_python(x));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [k, x] : value.items()) out[py::str(k)] = to_python(x);
      return out;
    }
    default: break;  // binary, discarded: never in a result document
  }
  throw std::logic_error("a result document holds a value JSON has no name for");
}

}  // namespace ehs::bindings
