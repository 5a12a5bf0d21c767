// ehsctl fmu: FMI 2.0 Co-Simulation FMUs of a scenario's controller and plant, with the
// scenario's values as the parameters' start values (docs/embedding.md).
#include <algorithm>
#include <climits>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include <fmt/core.h>

#include "commands.hpp"
#include "scenario_options.hpp"
#include "ehs/fmi/fmu_package.hpp"
#include "ehs/io/output_dir.hpp"

namespace ehsctl {
namespace {

namespace fs = std::filesystem;

struct FmuOptions {
  ScenarioOptions scenario;
  std::string out_dir = "results/fmu";
  std::string binaries;  ///< "" → beside the program
  std::string model = "all";
  bool variables = false;
  bool quiet = false;
};

/// Where the FMU binaries are: lib/ehsctl/fmu beside the program (the build tree) or one
/// level up (an installed prefix/bin/ehsctl).
std::optional<fs::path> default_binaries() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return std::nullopt;
  for (const fs::path& dir : {exe.parent_path() / "lib/ehsctl/fmu", exe.parent_path().parent_path() / "lib/ehsctl/fmu"}) {
    if (fs::is_regular_file(dir / "ehs_controller.so", ec)) return dir;
  }
  return std::nullopt;
}

int make_fmus(const FmuOptions& o) {
  if (o.out_dir.empty()) {
    print_bad_input("fmu", "--out must name a directory, got an empty string");
    return kBadInput;
  }
  const auto resolved = resolve_scenario(o.scenario, "fmu");
  if (!resolved) return kBadInput;
  std::vector<ehs::fmi::FmuKind> kinds;
  for (const auto kind : ehs::fmi::kAllFmuKinds) {
    if (o.model == "all" || "ehs_" + o.model == ehs::fmi::model_identifier(kind)) kinds.push_back(kind);
  }
  if (o.variables) {  // the tables of docs/embedding.md; nothing is written
    for (const auto kind : kinds) fmt::print("{}\n", ehs::fmi::variables_markdown(kind, *resolved));
    return kOk;
  }
  fs::path binaries;
  if (!o.binaries.empty()) {
    binaries = o.binaries;
  } else if (const auto found = default_binaries()) {
    binaries = *found;
  } else {
    fmt::print(stderr,
               "ehsctl fmu: the FMU binaries (ehs_controller.so, ehs_plant.so, ehs_reference.so) are not in lib/ehsctl/fmu beside this "
               "program or above it; name their folder with --binaries DIR\n");
    return kBadInput;
  }
  for (const auto kind : kinds) {
    const fs::path bin = binaries / (std::string(ehs::fmi::model_identifier(kind)) + ".so");
    if (!fs::is_regular_file(bin)) {
      fmt::print(stderr, "ehsctl fmu: --binaries {}: no {} there\n", binaries.string(), bin.filename().string());
      return kBadInput;
    }
    // Each goes to binaries/linux64 of its FMU: every one is checked before anything is written.
    if (const std::string what = ehs::fmi::check_fmu_binary(bin); !what.empty()) {
      fmt::print(stderr, "ehsctl fmu: --binaries {}: {} is {}; binaries/{} takes a 64-bit ELF shared object built for "
                 "this platform (the targets ehs_fmu_controller, ehs_fmu_plant, ehs_fmu_reference)\n",
                 binaries.string(), bin.string(), what, ehs::fmi::kPlatformFolder);
      return kBadInput;
    }
  }
  std::optional<ehs::io::OutputDir> out;
  try {
    out.emplace(fs::path(o.out_dir));
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "ehsctl fmu: {}\n", e.what());
    return kBadInput;
  }
  std::vector<std::string> written;
  for (const auto kind : kinds) {
    const std::string id(ehs::fmi::model_identifier(kind));
    ehs::fmi::write_fmu(kind, *resolved, binaries / (id + ".so"), out->stage() / (id + ".fmu"));
    written.push_back((fs::path(o.out_dir) / (id + ".fmu")).string());
  }
  out->commit();
  const bool controller = std::find(kinds.begin(), kinds.end(), ehs::fmi::FmuKind::controller) != kinds.end();
  if (const std::string w = ehs::continuous_gains_warning(*resolved, "the controller FMU");
      controller && !w.empty() && !o.quiet) {
    fmt::print(stderr, "ehsctl fmu: warning: {}\n", w);
  }
  if (!o.quiet) {
    fmt::print("ehsctl fmu: {} ({} controller), FMI 2.0 Co-Simulation\n", resolved->name,
               resolved->controller_type.name());
    for (std::size_t i = 0; i < kinds.size(); ++i) {
      const auto mi = ehs::fmi::model_info(kinds[i], *resolved);
      fmt::print("  {}  guid {}, {} variables\n", written[i], mi.guid, mi.variables.size());
    }
  }
  return kOk;
}

}  // namespace

Command add_fmu_command(CLI::App& app) {
  auto opts = std::make_shared<FmuOptions>();
  CLI::App* cmd = app.add_subcommand(
      "fmu",
      "Write FMI 2.0 Co-Simulation FMUs of the scenario's controller (DIR/ehs_controller.fmu),\n"
      "plant (DIR/ehs_plant.fmu) and reference (DIR/ehs_reference.fmu), for Simulink, OpenModelica,\n"
      "Dymola, Python masters and HIL rigs.\n"
      "The scenario's values are the parameters' start values (parameters are named by their\n"
      "scenario keys); each FMU's binary is self-contained (docs/embedding.md).");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option("--out", opts->out_dir, "Output directory")->capture_default_str();
  cmd->add_option("--model", opts->model, "Which FMUs: controller, plant, reference or all")
      ->check(CLI::IsMember({"controller", "plant", "reference", "all"}))
      ->capture_default_str();
  cmd->add_option("--binaries", opts->binaries,
                  "Folder of ehs_controller.so and ehs_plant.so (default: lib/ehsctl/fmu beside the program)");
  cmd->add_flag("--variables", opts->variables,
                "Print each FMU's variables (name, causality, type, unit, start, meaning) as Markdown; write nothing");
  cmd->add_flag("-q,--quiet", opts->quiet, "Print nothing on success");
  return [opts] {
    try {
      return make_fmus(*opts);
    } catch (const std::runtime_error& e) {
      fmt::print(stderr, "ehsctl fmu: {}\n", e.what());
      return static_cast<int>(kFailure);
    }
  };
}

}  // namespace ehsctl
