// ehsctl sweep: the paper's two cases over a list of values of one scenario key, for the
// sensitivity study of docs/reproduction.md.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "interrupts.hpp"
#include "scenario_options.hpp"
#include "ehs/io/atomic_file.hpp"
#include "ehs/io/checkpoint.hpp"
#include "ehs/io/mpi_batch.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/output_dir.hpp"
#include "ehs/io/paper_study.hpp"
#include "ehs/io/study.hpp"

namespace ehsctl {

namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  ScenarioOptions scenario;
  std::string vary;  // KEY=V1,V2,...
  std::string out_dir;
  std::string resume;
  unsigned threads = 0;
  bool quiet = false;
};

// Max |e| over the scenario's first metrics window, if it has one and the run reached it.
std::optional<double> window_error(const ehs::io::CaseSummary& c) {
  const auto& w = c.outcome.metrics.windows;
  if (w.empty() || w.front().samples == 0) return std::nullopt;
  return w.front().max_abs_error_m;
}

int sweep(const SweepOptions& o) {
  const auto eq = o.vary.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 >= o.vary.size()) {
    print_bad_input("sweep", fmt::format("--vary {}: must read KEY=V1,V2,..., e.g. --vary controller.xi=1e-8,1e-6",
                                         o.vary));
    return kBadInput;
  }
  const std::string key = o.vary.substr(0, eq);
  std::vector<std::string> values;
  std::stringstream list(o.vary.substr(eq + 1));
  for (std::string v; std::getline(list, v, ',');) values.push_back(v);
  if (values.empty() || values.size() > 64) {
    print_bad_input("sweep", fmt::format("--vary {}: give 1 to 64 values", o.vary));
    return kBadInput;
  }
  // Every value is validated like a --set, before anything runs.
  std::vector<ehs::io::CaseSpec> specs;
  for (const auto& v : values) {
    const auto s = resolve_scenario(o.scenario, "sweep", {ehs::io::Override(key + "=" + v, "--vary " + key + "=" + v)});
    if (!s) return kBadInput;
    // The sweep runs the paper's law with and without its NN term: another law would be
    // silently replaced, so it is refused.
    if (!s->controller_type.is<ehs::RobustNnBackstepping>()) {
      print_bad_input("sweep", fmt::format("controller.type = \"{}\": sweep runs the paper's law "
                                           "(robust_nn_backstepping) with and without its NN term; compare runs "
                                           "other controllers side by side",
                                           ehs::to_string(s->controller_type)));
      return kBadInput;
    }
    for (const auto& c : ehs::io::paper_cases(*s)) specs.push_back({c.name, c, std::nullopt, "", {}, {}});
  }
  const std::string out_dir = o.resume.empty() ? o.out_dir : o.resume;
  if (!o.resume.empty() && !o.out_dir.empty() && o.out_dir != o.resume) {
    print_bad_input("sweep", fmt::format("--out {} and --resume {}: a resumed sweep writes where it started; give "
                                         "--resume DIR alone", o.out_dir, o.resume));
    return kBadInput;
  }
  if (!out_dir.empty() && !(ehs::io::mpi::active() && ehs::io::mpi::rank() != 0)) {
    try {
      ehs::io::ensure_writable_directory(out_dir);
    } catch (const std::runtime_error& e) {
      fmt::print(stderr, "ehsctl sweep: {}\n", e.what());
      return kBadInput;
    }
  }
  if (!o.quiet) {
    fmt::print(stderr, "ehsctl sweep: {} values of {}, 2 cases each ...\n", values.size(), key);
  }
  // One case, as it travels between ranks: its row of sweep.csv.
  const auto compute = [&](std::size_t i) {
    const auto run = ehs::io::run_case(specs[i]);
    const auto& c = run.summary;
    const auto w = window_error(c);
    const auto& m = c.outcome.metrics;
    return fmt::format("{},{},{},{},{},{},{},{},{},{}\n", key, values[i / 2], c.name,
                       ehs::io::to_string(c.outcome.sim.status), c.outcome.sim.t_end_s, m.max_abs_error_m,
                       w ? fmt::format("{}", *w) : "", m.rms_error_m, m.saturation_time_fraction, m.saturation_entries);
  };
  const std::string header =
      "key,value,case,status,t_end_s,max_abs_error_m,window_max_abs_error_m,rms_error_m,"
      "saturation_time_fraction,saturation_entries\n";
  if (ehs::io::mpi::active() && ehs::io::mpi::rank() != 0) {
    ehs::io::mpi::distribute(0, specs.size(), o.threads, compute, [](std::size_t, std::string&&) {});
    return kOk;
  }
  // With --out the rows grow in a checkpoint (--resume continues a killed sweep); rows leave in
  // case order whatever finishes first.
  std::vector<std::string> rows(specs.size());
  std::unique_ptr<ehs::io::RowCheckpoint> checkpoint;
  std::size_t first = 0;
  try {
    if (!out_dir.empty()) {
      const ehs::io::BatchIdentity identity = {{"command", "sweep"},
                                               {"scenario", ehs::io::text_hash(ehs::io::to_toml(specs.front().scenario))},
                                               {"vary", o.vary}};
      checkpoint = std::make_unique<ehs::io::RowCheckpoint>(out_dir, "sweep.csv", identity, header, !o.resume.empty());
      first = checkpoint->resumed_rows();
    }
  } catch (const std::invalid_argument& e) {
    print_bad_input("sweep", e.what());
    ehs::io::mpi::abort(kBadInput);
    return kBadInput;
  }
  if (checkpoint && first > 0) {
    std::ifstream in(checkpoint->rows_path());
    std::string line;
    std::getline(in, line);
    for (std::size_t i = 0; i < first && std::getline(in, line); ++i) rows[i] = line + "\n";
  }
  std::size_t next_to_write = first;
  const auto consume = [&](std::size_t i, std::string&& row) {
    rows[i] = std::move(row);
    if (!checkpoint) return;
    while (next_to_write < rows.size() && !rows[next_to_write].empty()) checkpoint->append(rows[next_to_write++]);
    checkpoint->checkpoint();
  };
  if (checkpoint) {
    set_interrupt_hint(fmt::format("ehsctl sweep: the finished cases are kept in {}/{}; continue with the same command "
                                   "and --resume {}{}",
                                   out_dir, ehs::io::kPartialDirName, out_dir,
                                   o.resume.empty() ? " in place of --out" : ""));
  }
  try {
    ehs::io::mpi::distribute(first, specs.size(), o.threads, compute, consume);
  } catch (const std::exception& e) {
    fmt::print(stderr, "ehsctl sweep: {}\n", e.what());
    ehs::io::mpi::abort(kFailure);
    return kFailure;
  }
  if (checkpoint) checkpoint->checkpoint(true);

  // The table, from the rows: (status, t_end, window error, saturation) of each case.
  struct Cell {
    std::string status;
    double t_end = 0, window = std::nan(""), saturation = 0;
  };
  auto cell = [](const std::string& row) {
    std::vector<std::string> f;
    std::stringstream ss(row.substr(0, row.size() - 1));
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (row.size() > 1 && row[row.size() - 2] == ',') f.emplace_back();
    Cell c;
    c.status = f.at(3);
    c.t_end = std::stod(f.at(4));
    if (!f.at(6).empty()) c.window = std::stod(f.at(6));
    c.saturation = std::stod(f.at(8));
    return c;
  };
  const auto shown = [](const Cell& c) {
    if (c.status != "ok") return fmt::format("{} at {:.4g} s", c.status, c.t_end);
    return std::isnan(c.window) ? std::string("-") : fmt::format("{:.4f}", c.window * 1e3);
  };
  // The column is the scenario's own first window ([22, 23] s for the paper's).
  const auto& windows = specs.front().scenario.windows;
  const std::string window_label =
      windows.empty() ? std::string("(no metrics window)")
                      : fmt::format("[{}, {}] s", windows.front().t0_s, windows.front().t1_s);
  std::string md = fmt::format(
      "| {} | max \\|e\\| {}, with NN [mm] | without NN [mm] | improvement | time saturated, with NN | "
      "without NN |\n|---|---|---|---|---|---|\n",
      key, window_label);
  std::string csv = header;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const Cell with = cell(rows[2 * i]);
    const Cell without = cell(rows[2 * i + 1]);
    const bool ok = with.status == "ok" && without.status == "ok" && !std::isnan(with.window) && !std::isnan(without.window);
    md += fmt::format("| {} | {} | {} | {} | {:.2f} % | {:.2f} % |\n", values[i], shown(with), shown(without),
                      ok ? fmt::format("{:.2f} %", ehs::io::improvement(with.window, without.window) * 100.0) : "-",
                      with.saturation * 100.0, without.saturation * 100.0);
    csv += rows[2 * i] + rows[2 * i + 1];
  }
  if (!out_dir.empty()) {
    ehs::io::OutputDir out(out_dir);
    ehs::io::write_file_atomically(out.stage() / "sweep.csv", csv);
    ehs::io::write_file_atomically(out.stage() / "sweep.md", md);
    out.commit();
    checkpoint->discard();
  }
  if (!o.quiet) {
    fmt::print("{}", md);
    if (ehs::io::paper_window_error_m(specs.front().scenario)) {
      fmt::print("paper: {:.2f} mm with NN, {:.2f} mm without, improvement {:.2f} %\n",
                 ehs::io::kPaperWindowErrorProposedM * 1e3, ehs::io::kPaperWindowErrorWithoutNnM * 1e3,
                 ehs::io::kPaperImprovement * 100.0);
    }
    if (!out_dir.empty()) fmt::print("wrote {}/sweep.csv and sweep.md\n", out_dir);
  }
  return kOk;
}

}  // namespace

Command add_sweep_command(CLI::App& app) {
  auto opts = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run the paper's two cases (with and without the NN term) for each value of one scenario\n"
      "key, in parallel, and print max |e| over the scenario's first metrics window ([22, 23] s\n"
      "for the paper's) and the improvement for each.\n"
      "A run that diverges is reported as such; the sweep goes on.");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option("--vary", opts->vary, "KEY=V1,V2,...  e.g. controller.xi=1e-10,1e-8,1e-6")
      ->required()
      ->type_name("KEY=LIST");
  cmd->add_option("--out", opts->out_dir, "Also write DIR/sweep.csv (one row per case) and DIR/sweep.md");
  cmd->add_option("--resume", opts->resume,
                  "Continue the sweep killed part-way in DIR (same scenario, overrides and --vary)")
      ->type_name("DIR");
  cmd->add_option("--threads", opts->threads, "Threads (0: one per core)")->capture_default_str();
  cmd->add_flag("-q,--quiet", opts->quiet, "Print nothing on success");
  cmd->footer(
      "Examples:\n"
      "  ehsctl sweep --vary controller.xi=1e-10,1e-8,1e-6,1e-4,1e-3\n"
      "  ehsctl sweep --vary simulation.dt_s=1e-6,5e-6,1e-5,5e-5,1e-4\n"
      "  ehsctl sweep --set simulation.mode=sampled --vary simulation.sample_time_s=1e-4,1e-3\n"
      "  ehsctl sweep --vary valve.law=signed,unsigned");
  return [opts] { return sweep(*opts); };
}

}  // namespace ehsctl
