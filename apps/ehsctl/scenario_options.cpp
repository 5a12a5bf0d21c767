#include "scenario_options.hpp"

#include "ehs/core/sim/plausibility.hpp"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/control/single_precision.hpp"
#include "ehs/core/sim/integrator_choice.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/output_dir.hpp"
#include "ehs/io/scenario_file.hpp"

namespace ehsctl {

void add_scenario_options(CLI::App& cmd, ScenarioOptions& opts, bool file_required) {
  auto* file = cmd.add_option("scenario", opts.file,
                              file_required ? "Scenario file (TOML); see docs/scenarios.md"
                                            : "Scenario file (TOML); see docs/scenarios.md.\n"
                                              "Without one, the paper's Section V scenario");
  if (file_required) file->required();
  cmd.add_option("--set", opts.sets,
                 "Override one key, e.g. --set plant.mass_kg=3.5 --set simulation.mode=sampled;\n"
                 "validated like the file. Repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  // The choices and their lines come from the integrator registry, as the schema's do.
  std::string help = "Continuous mode's integrator; same as --set simulation.integrator=NAME:\n  " +
                     std::string(ehs::kAutoIntegratorName) + ": the default, " + ehs::describe_auto_choice();
  for (const auto& m : ehs::integrator_infos()) help.append("\n  ").append(m.name).append(": ").append(m.description);
  const auto names = ehs::integrator_names();
  cmd.add_option("--integrator", opts.integrator, help)
      ->check(CLI::IsMember(std::vector<std::string>(names.begin(), names.end())));
}

std::optional<std::uint64_t> parse_seed(const std::string& text) {
  if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  std::uint64_t v = 0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::string shorten(const std::string& text) {
  return text.size() <= 60 ? text : text.substr(0, 57) + "...";
}

void print_bad_input(const std::string& command, const std::string& text) {
  fmt::print(stderr, "ehsctl {}: invalid input: {}\n", command, text);
}

void print_bad_input(const std::string& command, const std::exception& e) {
  const auto* a = dynamic_cast<const ehs::SpelledError*>(&e);
  print_bad_input(command, a != nullptr ? a->shown(ehs::FrontEnd::command_line) : std::string(e.what()));
}

CLI::Validator non_empty_directory() {
  return CLI::Validator(
      [](const std::string& dir) {
        return dir.empty() ? std::string("must name a directory, got an empty string") : std::string();
      },
      "", "non-empty directory");
}

std::optional<ehs::Scenario> resolve_scenario(const ScenarioOptions& opts, const std::string& command,
                                              const std::vector<ehs::io::Override>& shorthand) {
  std::vector<ehs::io::Override> sets = shorthand;
  if (!opts.integrator.empty()) {
    sets.emplace_back("simulation.integrator=" + opts.integrator, "--integrator " + opts.integrator);
  }
  sets.insert(sets.end(), opts.sets.begin(), opts.sets.end());
  for (const auto& set : opts.sets) {
    if (set.rfind("--", 0) == 0 || (set.rfind("-", 0) == 0 && set.find('=') == std::string::npos)) {
      print_bad_input(command, fmt::format("--set needs KEY=VALUE, e.g. --set plant.mass_kg=3.5; got the option "
                                           "'{}' instead", shorten(set)));
      return std::nullopt;
    }
  }
  if (!opts.file.empty() && opts.file.find('=') != std::string::npos && !std::filesystem::exists(opts.file)) {
    print_bad_input(command, fmt::format("'{}' is not a scenario file; to override a key, write --set {}",
                                         shorten(opts.file), shorten(opts.file)));
    return std::nullopt;
  }
  try {
    return opts.file.empty() ? ehs::io::builtin_scenario(sets) : ehs::io::load_scenario(opts.file, sets);
  } catch (const ehs::io::ScenarioError& e) {
    const auto& d = e.diagnostics();
    if (d.size() == 1) {
      fmt::print(stderr, "ehsctl {}: invalid scenario: {}\n", command, d.front().message());
    } else {
      fmt::print(stderr, "ehsctl {}: invalid scenario ({} problems):\n", command, d.size());
      for (const auto& item : d) fmt::print(stderr, "  {}\n", item.message());
    }
  }
  return std::nullopt;
}

bool check_output_dir(const std::string& command, const std::string& out_dir, bool figures) {
  if (out_dir.empty()) {
    print_bad_input(command, "--out must name a directory, got an empty string");
    return false;
  }
  if (const std::string why = ehs::io::why_unwritable_directory(out_dir); !why.empty()) {
    print_bad_input(command, fmt::format("--out {}: {}; nothing was run", out_dir, why));
    return false;
  }
  if (figures && !ehs::io::gnuplot_available()) {
    print_bad_input(command, "the figures need gnuplot, which is not on PATH (Debian: gnuplot-nox; "
                             "scripts/install-deps.sh installs it): install it or pass --no-figures; nothing was run");
    return false;
  }
  return true;
}

bool write_staged(const std::string& command, const std::string& out_dir,
                  const std::function<void(const std::filesystem::path&)>& write) {
  std::optional<ehs::io::OutputDir> out;
  try {
    out.emplace(std::filesystem::path(out_dir));
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "ehsctl {}: {}\n", command, e.what());
    return false;
  }
  write(out->stage());
  out->commit();
  return true;
}

bool check_sampled_law(const ehs::Scenario& s, const std::string& command) {
  ehs::check::Problems problems;
  ehs::validate_controller(s.controller_type, s.controllers, s.nominal(), s.sim.sample_time_s, problems);
  for (const auto& p : problems.items()) {
    print_bad_input(command, p.message() + " (the law runs sampled, every simulation.sample_time_s = " +
                                 fmt::format("{:g}", s.sim.sample_time_s) + " s)");
  }
  return problems.empty();
}

bool check_single_precision(const ehs::Scenario& s, const std::string& command, const std::string& tail) {
  try {
    ehs::validate_single_precision(s.controller_type, s.controllers, s.nominal());
  } catch (const std::invalid_argument& e) {
    print_bad_input(command, std::string("--precision single: ") + e.what() + tail);
    return false;
  }
  return true;
}

void add_precision_option(CLI::App& cmd, std::string& precision, const std::string& help) {
  cmd.add_option("--precision", precision, help)->check(CLI::IsMember({"double", "single"}))->capture_default_str();
}

void print_plausibility_warnings(const ehs::Scenario& s, const std::string& command) {
  for (const auto& w : ehs::plausibility_warnings(s)) fmt::print(stderr, "ehsctl {}: warning: {}\n", command, w);
}

}  // namespace ehsctl
