#include "ehs/core/sim/scenario.hpp"

#include <cmath>
#include <string>

#include "ehs/core/validation.hpp"

namespace ehs {

namespace {
std::string window_text(const TimeWindow& w) {
  std::string text(1, '[');  // append, not "[" + …: GCC 12 warns falsely (-Wrestrict)
  text.append(check::format_value(w.t0_s)).append(", ").append(check::format_value(w.t1_s)).append("]");
  return text;
}
}  // namespace

void Scenario::validate(check::Problems& problems) const {
  // The name appears in outputs and may name a directory, so it is kept to a safe alphabet.
  const bool name_ok = !name.empty() && name.size() <= 64 &&
                       name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_-.") == std::string::npos &&
                       name != "." && name != "..";
  if (!name_ok) {
    std::string shown(1, '"');
    shown.append(name.substr(0, 64)).append("\"");
    problems.add_text("name", shown, "must be 1-64 characters of letters, digits, '_', '-' and '.'");
  }
  plant.validate(problems);
  controller.validate(problems);
  reference.validate(problems);
  sim.validate(problems);
  uncertainty.validate(problems);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const std::string f = "metrics.windows_s[" + std::to_string(i) + "]";
    const double t0 = windows[i].t0_s;
    const double t1 = windows[i].t1_s;
    if (!(std::isfinite(t0) && std::isfinite(t1) && t0 >= 0.0 && t1 > t0)) {
      problems.add_text(f, window_text(windows[i]),
                        "must be [t0, t1] with 0 <= t0 < t1, both finite");
    } else if (std::isfinite(sim.duration_s) && t1 > sim.duration_s * (1.0 + 1e-12)) {
      problems.add_text(f, window_text(windows[i]),
                        "must lie inside the horizon: t1 <= simulation.duration_s = " +
                            check::format_value(sim.duration_s));
    }
  }
}

void Scenario::validate() const { check::throw_if_invalid(*this); }

Scenario paper_scenario(bool nn_enabled) {
  Scenario s;  // every default in the structs is the paper's value
  s.name = nn_enabled ? "proposed" : "without_nn";
  s.controller.nn_enabled = nn_enabled;
  s.controller.supply_pressure_pa = s.plant.supply_pressure_pa;
  return s;
}

}  // namespace ehs
