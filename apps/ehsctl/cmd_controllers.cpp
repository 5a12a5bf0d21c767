// ehsctl controllers: the control laws a scenario's controller.type can name, from the registry.
#include <memory>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "ehs/core/control/controller_type.hpp"

namespace ehsctl {

Command add_controllers_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "controllers",
      "List the controllers (controller.type, ehsctl compare --controllers), one line each.\n"
      "Their gains are in the scenario sections --details names (docs/scenarios.md);\n"
      "docs/comparison.md compares them.");
  auto details = std::make_shared<bool>(false);
  cmd->add_flag("-d,--details", *details,
                "Also the scenario sections of each one's gains, its continuous states (name [unit], error "
                "scale), whether its law uses the nominal plant, and the signals it records of its own");
  return [details] {
    for (const auto& info : ehs::kControllerInfos) {
      fmt::print("{:<24}{}\n", info.name, info.description);
      if (!*details) continue;
      std::string sections;
      for (const auto s : info.sections) sections.append(sections.empty() ? "[" : ", [").append(s).append("]");
      std::string states;
      for (const auto& st : info.states) {
        states.append(states.empty() ? "" : ", ").append(fmt::format("{} [{}] (scale {})", st.name, st.unit, st.scale));
      }
      fmt::print("{:<24}gains: {}; states: {}; nominal plant: {}\n", "", sections, states.empty() ? "none" : states,
                 info.uses_nominal_plant ? "yes" : "no");
      if (info.signals.empty()) continue;
      std::string signals;  // its own columns of timeseries.csv
      for (const auto& sig : info.signals) {
        signals.append(signals.empty() ? "" : ", ").append(fmt::format("{} [{}]", sig.name, sig.unit));
      }
      fmt::print("{:<24}own signals (timeseries columns): {}\n", "", signals);
    }
    return kOk;
  };
}

}  // namespace ehsctl
