// ehsctl check: validate a scenario and print it resolved, without running it.
#include <cstdio>
#include <memory>

#include <fmt/core.h>

#include "commands.hpp"
#include "scenario_options.hpp"
#include "ehs/io/scenario_file.hpp"

namespace ehsctl {

Command add_check_command(CLI::App& app) {
  auto opts = std::make_shared<ScenarioOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Validate a scenario file (and --set overrides) and print the resolved scenario as TOML,\n"
      "every key with its value, unit and allowed range. Runs nothing and writes no file.\n"
      "Every problem is reported at once, each with its file:line:column; exit code 2.");
  add_scenario_options(*cmd, *opts);
  auto keys = std::make_shared<bool>(false);
  cmd->add_flag("--keys", *keys, "Print every scenario key (unit, default, allowed range) as a Markdown table");
  return [opts, keys] {
    if (*keys) {
      fmt::print("{}", ehs::io::keys_markdown());
      return static_cast<int>(kOk);
    }
    const auto s = resolve_scenario(*opts, "check");
    if (!s) return static_cast<int>(kBadInput);
    print_plausibility_warnings(*s, "check");
    fmt::print("# ehsctl check: {} is valid; the resolved scenario (SI units):\n\n{}",
               opts->file.empty() ? std::string("the built-in scenario") : opts->file,
               ehs::io::to_toml(*s));
    return static_cast<int>(kOk);
  };
}

}  // namespace ehsctl
