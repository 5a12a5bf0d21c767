// ehsctl.compare() and ehsctl.sweep(): the scenario with each controller, as full Results, and
// a grid over scenario keys run on threads, one row of sweep.csv per case, as {column: array}.
#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "ehs/core/control/registry.hpp"
#include "ehs/core/sim/run.hpp"
#include "ehs/io/compare.hpp"
#include "ehs/io/montecarlo.hpp"
#include "ehs/io/parallel.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/sweep.hpp"
#include "ehs/io/table.hpp"
#include "python_values.hpp"
#include "scenario_handle.hpp"

namespace ehs::bindings {

py::dict compare(py::handle scenario_obj, py::handle overrides, py::handle controllers) {
  const ScenarioHandle base = to_scenario(scenario_obj, overrides);
  std::vector<std::string> names;
  if (controllers.is_none()) {
    for (const auto& info : kControllerInfos) names.emplace_back(info.name);
  } else {
    std::string list;
    for (const auto item : controllers) list += (list.empty() ? "" : ",") + py::str(item).cast<std::string>();
    try {
      for (const auto t : io::parse_controller_list(list)) names.emplace_back(to_string(t));
    } catch (const std::invalid_argument& e) {
      raise(PyExc_ValueError, std::string("controllers: ") + e.what());
    }
  }
  py::dict out;
  for (const auto& name : names) {
    const ScenarioHandle h = base.with_overrides({io::Override("controller.type=\"" + name + "\"",
                                                               "controllers['" + name + "']")});
    out[py::str(name)] = run(py::cast(h), py::none(), py::none(), py::none(), py::none(), py::none());
  }
  return out;
}

py::dict sweep(py::handle scenario_obj, py::handle overrides, py::dict vary, const std::string& cases_text,
               unsigned threads, py::object progress) {
  if (vary.empty()) raise(PyExc_ValueError, "vary must name at least one key: {'controller.k_e': [1, 5, 20]}");
  const ScenarioHandle base = to_scenario(scenario_obj, overrides);
  std::vector<io::SweepAxis> axes;
  io::SweepCases cases{};
  try {
    cases = io::parse_sweep_cases(cases_text);
    for (const auto& [key, values] : vary) {
      const std::string k = py::str(key).cast<std::string>();
      std::string text;
      if (py::isinstance<py::str>(values)) {  // "logspace(1e-8,1e-4,9)", "1,2,3"
        text = values.cast<std::string>();
      } else {
        // (Built up in steps: GCC 12 warns falsely of -Wrestrict on "lit" + k + "lit".)
        std::string origin = "vary['";
        origin += k;
        origin += "']";
        for (const auto v : values) {
          if (!text.empty()) text += ",";
          text += toml_value(v, origin);
        }
      }
      axes.push_back(io::parse_sweep_axis(k + "=" + text));
    }
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());
  }
  io::SweepPlan plan;
  try {
    plan = io::plan_sweep(
        axes, cases, [&](const std::vector<io::Override>& set) { return base.with_overrides(set).scenario(); }, "vary");
  } catch (const io::ScenarioError&) {
    throw;  // ScenarioError, naming the value
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());
  }
  const auto& specs = plan.scenarios;
  std::vector<io::TableRow> rows(specs.size());
  std::atomic<std::size_t> done{0};
  Progress shown(progress, specs.size(), "case");
  run_interruptibly(
      [&](const std::atomic<bool>& cancel) {
        io::parallel_for(specs.size(), threads, [&](std::size_t i) {
          if (cancel) throw io::BatchCancelled();
          NullSink sink;
          rows[i] = plan.cells(i, run_scenario(specs[i], sink));
          ++done;
        });
      },
      [&] { shown.show(done.load()); });
  shown.close();
  return table_dict(plan.columns.names(), rows);
}

}  // namespace ehs::bindings
