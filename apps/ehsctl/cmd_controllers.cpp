// ehsctl controllers: the control laws a scenario's controller.type can name.
#include <memory>

#include <fmt/core.h>

#include "commands.hpp"
#include "ehs/core/control/controller_type.hpp"

namespace ehsctl {

Command add_controllers_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "controllers",
      "List the controllers (controller.type, ehsctl compare --controllers), one line each.\n"
      "Their gains are in the scenario's [controller], [pid], [backstepping] and\n"
      "[aux_backstepping] sections (docs/scenarios.md); docs/comparison.md compares them.");
  (void)cmd;
  return [] {
    for (const auto t : ehs::kAllControllers) {
      fmt::print("{:<24}{}\n", ehs::to_string(t), ehs::describe(t));
    }
    return kOk;
  };
}

}  // namespace ehsctl
