// ehsctl export-c: a scenario's controller as the parameters of a chip's build
// (ehs/embedded/ehs_mcu.h, docs/embedded.md).
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "scenario_options.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/export_c.hpp"

namespace ehsctl {
namespace {

struct ExportOptions {
  ScenarioOptions scenario;
  std::string out_dir;
  std::string precision = "double";
  bool quiet = false;
};

int export_c(const ExportOptions& o) {
  if (!check_output_dir("export-c", o.out_dir, false)) return kBadInput;
  const auto resolved = resolve_scenario(o.scenario, "export-c");
  if (!resolved || !check_sampled_law(*resolved, "export-c")) return kBadInput;
  const std::string source = o.scenario.file.empty() ? std::string("(the built-in paper scenario)") : o.scenario.file;
  const bool single = o.precision == "single";
  if (single && !check_single_precision(*resolved, "export-c", "; nothing was written")) return kBadInput;
  const ehs::io::ExportedC out = ehs::io::export_c(*resolved, source, single);
  const bool ok = write_staged("export-c", o.out_dir, [&](const std::filesystem::path& stage) {
    ehs::io::write_file_atomically(stage / "ehs_params.h", out.params_h);
    ehs::io::write_file_atomically(stage / "ehs_params.c", out.params_c);
  });
  if (!ok) return kBadInput;
  if (!o.quiet) {
    fmt::print("ehsctl export-c: {} ({}, in {} precision), {} parameters, T_s = {:g} s\n", resolved->name, out.law,
               single ? "single" : "double", out.count, resolved->sim.sample_time_s);
    fmt::print("  {}/ehs_params.h, {}/ehs_params.c (layout 0x{:08x}, storage {} bytes)\n", o.out_dir, o.out_dir,
               out.layout, out.controller_bytes);
  }
  if (const std::string w = ehs::continuous_gains_warning(*resolved, "the chip"); !w.empty() && !o.quiet) {
    fmt::print(stderr, "ehsctl export-c: warning: {}\n", w);
  }
  return kOk;
}

}  // namespace

Command add_export_c_command(CLI::App& app) {
  auto opts = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export-c",
      "Write the scenario's controller as C for a microcontroller: DIR/ehs_params.h (the law, its\n"
      "storage and the struct of its parameters, one per scenario key) and DIR/ehs_params.c (the\n"
      "scenario's values), for ehs/embedded/ehs_mcu.h (docs/embedded.md).");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option("--out", opts->out_dir, "Output directory")->required();
  add_precision_option(*cmd, opts->precision,
                       "The law's arithmetic on the chip: double (default), or single (float, for a\n"
                       "single-precision FPU such as a Cortex-M4F's; the paper's law)");
  cmd->add_flag("-q,--quiet", opts->quiet, "Print nothing on success");
  return [opts] { return export_c(*opts); };
}

}  // namespace ehsctl
