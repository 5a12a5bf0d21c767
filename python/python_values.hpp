#pragma once
/// \file Python values to and from scenario values. From Python, a value becomes the TOML text
/// that `--set section.key=TEXT` would carry, and the parser of ehs::io checks it exactly as it
/// checks the command line's: one set of rules and messages for both.

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "ehs/io/scenario_file.hpp"
#include "ehs/io/scenario_schema.hpp"

namespace ehs::bindings {

namespace py = pybind11;

/// A Python value as TOML value text: bool → true/false, int → its digits, float → shortest
/// round-trip ("3.5", "inf"), str → quoted, list/tuple (or a numpy array) → [a, b, …]. numpy
/// scalars count as their Python types. Throws py::type_error naming `origin` otherwise.
[[nodiscard]] std::string toml_value(py::handle value, const std::string& origin);

/// Overrides given from Python, each named in messages by where it came from:
///   None                               → none
///   {"plant.mass_kg": 3.5}             → "plant.mass_kg=3.5", origin "NAME['plant.mass_kg']"
///   {"plant": {"mass_kg": 3.5}}        → the same, origin "NAME['plant']['mass_kg']"
///   ["plant.mass_kg=3.5", …]           → as given (the value text as on the command line),
///                                        origin "NAME[0]"
/// Throws py::type_error for anything else.
[[nodiscard]] std::vector<io::Override> overrides_from(py::handle obj, std::string_view name);

/// A scenario value in Python: float, bool, str, or a list of [t0, t1] lists.
[[nodiscard]] py::object to_python(const io::FieldValue& value);

/// A result document (what summary.json holds) in Python: objects as dicts, arrays as lists,
/// integers as int, numbers as float, null as None; so that a result's dict is its
/// summary.json, name for name.
[[nodiscard]] py::object to_python(const nlohmann::json& value);

}  // namespace ehs::bindings
