#include "ehs/core/sim/scenario.hpp"

#include <string>

#include "ehs/core/validation.hpp"

namespace ehs {

void Scenario::validate() const {
  plant.validate();
  controller.validate();
  reference.validate();
  sim.validate();
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const std::string f = "metrics.windows[" + std::to_string(i) + "]";
    check::finite(f + ".t0", windows[i].t0_s);
    check::finite(f + ".t1", windows[i].t1_s);
    if (windows[i].t0_s < 0.0) check::fail(f + ".t0", windows[i].t0_s, "must be >= 0");
    if (!(windows[i].t1_s > windows[i].t0_s)) {
      check::fail(f + ".t1", windows[i].t1_s, "must be > t0 = " + check::format_value(windows[i].t0_s));
    }
    if (windows[i].t1_s > sim.duration_s * (1.0 + 1e-12)) {
      check::fail(f + ".t1", windows[i].t1_s,
                  "must be <= sim.duration_s = " + check::format_value(sim.duration_s));
    }
  }
}

Scenario paper_scenario(bool nn_enabled) {
  Scenario s;  // every default in the structs is the paper's value
  s.name = nn_enabled ? "proposed" : "without_nn";
  s.controller.nn_enabled = nn_enabled;
  s.controller.supply_pressure_pa = s.plant.supply_pressure_pa;
  return s;
}

}  // namespace ehs
