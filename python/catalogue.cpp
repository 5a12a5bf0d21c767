// ehsctl.controllers() and ehsctl.scenario_keys(): the controllers and the scenario keys, from
// their registries; and the docstrings of Result's columns and metrics, from theirs.
#include <cstddef>
#include <string>
#include <string_view>

#include "bindings.hpp"
#include "ehs/core/analysis/metric_registry.hpp"
#include "ehs/core/control/registry.hpp"
#include "ehs/core/sim/timeseries_columns.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/scenario_schema.hpp"
#include "python_values.hpp"

namespace ehs::bindings {

py::dict controllers() {
  py::dict out;
  for (const auto& info : kControllerInfos) out[py::str(std::string(info.name))] = std::string(info.description);
  return out;
}

namespace {

std::string_view kind_name(io::ValueKind k) {
  switch (k) {
    case io::ValueKind::number: return "number";
    case io::ValueKind::boolean: return "boolean";
    case io::ValueKind::choice: return "choice";
    case io::ValueKind::text: return "text";
    case io::ValueKind::windows: return "windows";
    case io::ValueKind::spread: return "spread";
    case io::ValueKind::numbers: return "numbers";
    case io::ValueKind::integer: return "integer";
  }
  return "?";
}

}  // namespace

py::list scenario_keys() {
  const Scenario defaults = io::builtin_scenario();
  py::list out;
  for (const auto& f : io::scenario_fields()) {
    py::dict d;
    d["key"] = f.full_key();
    d["kind"] = std::string(kind_name(f.kind));
    d["unit"] = std::string(f.unit);
    d["allowed"] = std::string(f.allowed);
    py::list choices;
    for (const auto c : f.choices) choices.append(std::string(c));
    d["choices"] = choices;
    d["default"] = to_python(f.get(defaults));
    d["doc"] = std::string(f.doc);
    out.append(d);
  }
  return out;
}

std::string column_doc(const TimeseriesColumn& c) {
  std::string doc(c.description);
  if (!c.unit.empty()) doc.append(" [").append(c.unit).append("]");
  if (c.group == ColumnGroup::law) {
    doc.append(" (").append(kControllerInfos[c.law].name).append("'s own signal; only its runs have it)");
  } else if (c.group != ColumnGroup::every_plant) {
    doc.append(" (a rig plant's; absent for the paper's)");
  }
  return doc + " (numpy float64, one value per output interval)";
}

std::string metrics_doc() {
  std::string names;
  for (std::size_t i = 0; i < kRunMetrics.size(); ++i) {
    names.append(i == 0 ? "" : i % 6 == 0 ? ",\n" : ", ").append(kRunMetrics[i].name);
  }
  return "summary.json's metrics: " + names +
         ", final_cycle and\nwindows = [{t0, t1, max_abs_error_m, rms_error_m, samples}] and moves,\n"
         "accumulated at every integration step (not only at the recorded samples).";
}

}  // namespace ehs::bindings
