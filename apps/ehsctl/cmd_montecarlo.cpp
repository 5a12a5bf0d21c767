// ehsctl montecarlo: N runs with true plants drawn from the scenario's [uncertainty], on K
// threads; runs.csv, summary.json and histograms.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "interrupts.hpp"
#include "scenario_options.hpp"
#include "ehs/io/checkpoint.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/montecarlo.hpp"
#include "ehs/io/mpi_batch.hpp"

namespace ehsctl {

namespace {

struct MonteCarloCliOptions {
  ScenarioOptions scenario;
  std::size_t runs = 100;
  unsigned threads = 0;
  std::string seed = "1";
  std::string out_dir = "results/montecarlo";
  std::string resume;
  bool out_given = false;
  bool no_figures = false;
  bool no_nn = false;
  bool quiet = false;
};

int montecarlo(const MonteCarloCliOptions& o) {
  std::vector<ehs::io::Override> shorthand;
  if (o.no_nn) shorthand.emplace_back("controller.nn_enabled=false", "--no-nn");
  const auto s = resolve_scenario(o.scenario, "montecarlo", shorthand);
  if (!s) return kBadInput;
  try {
    ehs::io::check_montecarlo_scenario(*s);
  } catch (const ehs::SpelledError& e) {
    print_bad_input("montecarlo", e);
    return kBadInput;
  }
  if (!o.resume.empty() && o.out_given && o.out_dir != o.resume) {
    print_bad_input("montecarlo", fmt::format("--out {} and --resume {}: a resumed batch writes where it started; "
                                              "give --resume DIR alone",
                                              o.out_dir, o.resume));
    return kBadInput;
  }
  if (!o.no_figures && !ehs::io::gnuplot_available()) {
    fmt::print(stderr, "ehsctl montecarlo: gnuplot is not installed (Debian: gnuplot-nox); install it or pass --no-figures\n");
    return kBadInput;
  }
  const std::optional<std::uint64_t> seed = parse_seed(o.seed);
  if (!seed) {
    print_bad_input("montecarlo", fmt::format("--seed {}: must be an integer in [0, 2^64 - 1 = "
                                              "18446744073709551615]", shorten(o.seed)));
    return kBadInput;
  }
  ehs::io::MonteCarloOptions mo;
  mo.runs = o.runs;
  mo.threads = o.threads;
  mo.seed = *seed;
  mo.out_dir = o.resume.empty() ? o.out_dir : o.resume;
  mo.resume = !o.resume.empty();
  // A batch interrupted by SIGINT or SIGTERM keeps its checkpoint: say how to go on.
  set_interrupt_hint(fmt::format("ehsctl montecarlo: the finished runs are kept in {}/{}; continue the batch with "
                                 "the same command and --resume {}{}",
                                 mo.out_dir.string(), ehs::io::kPartialDirName, mo.out_dir.string(),
                                 o.resume.empty() ? " in place of --out" : ""));
  mo.figures = !o.no_figures;
  const bool tty = ::isatty(STDERR_FILENO) == 1 && !o.quiet;
  const auto start = std::chrono::steady_clock::now();
  if (tty) {
    mo.progress = [start](std::size_t done, std::size_t total) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double rate = el > 0 ? static_cast<double>(done) / el : 0.0;
      const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
      const int width = 30;
      const int fill = static_cast<int>(width * static_cast<double>(done) / static_cast<double>(total));
      fmt::print(stderr, "\r[{:<{}}] {}/{} runs, {:.1f} runs/s, ETA {:.0f} s   ", std::string(static_cast<std::size_t>(fill), '#'),
                 width, done, total, rate, eta);
      if (done == total) fmt::print(stderr, "\n");
    };
  }
  ehs::io::MonteCarloResult r;
  try {
    r = ehs::io::run_montecarlo(*s, mo);
  } catch (const std::invalid_argument& e) {
    print_bad_input("montecarlo", e);
    ehs::io::mpi::abort(kBadInput);  // the other ranks wait for rank 0's runs: end them too
    return kBadInput;
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "ehsctl montecarlo: {}\n", e.what());
    ehs::io::mpi::abort(kFailure);
    return kFailure;
  }
  if (r.worker_rank) return kOk;
  if (!r.figure_error.empty()) {
    fmt::print(stderr, "ehsctl montecarlo: nothing is written ({} keeps what it had): the histograms failed: {}\n",
               mo.out_dir.string(), r.figure_error);
    return kFailure;
  }
  if (r.replaced_runs > 0) {
    fmt::print(stderr, "ehsctl montecarlo: note: {} held an unfinished batch ({} runs done), replaced by this one; "
                       "--resume {} would have continued it\n",
               mo.out_dir.string(), r.replaced_runs, mo.out_dir.string());
  }
  if (!o.quiet) {
    if (r.resumed_runs > 0) fmt::print("ehsctl montecarlo: resumed after {} of {} runs\n", r.resumed_runs, r.runs);
    fmt::print("ehsctl montecarlo: {} runs of {} ({}), seed {}, {} failed, {:.2f} s{}\n", r.runs, s->name,
               !s->controller_type.is<ehs::RobustNnBackstepping>() ? std::string(ehs::to_string(s->controller_type))
               : s->config<ehs::RobustNnConfig>().nn_enabled       ? "robust_nn_backstepping, with NN"
                                                                   : "robust_nn_backstepping, without NN",
               *seed, r.failed, r.wall_time_s,
               ehs::io::mpi::active() ? fmt::format(" on {} MPI ranks", ehs::io::mpi::size()) : std::string());
    fmt::print("| metric | runs | mean | std | p5 | p50 | p95 | max |\n|---|---|---|---|---|---|---|---|\n");
    for (const auto& st : r.stats) {
      if (st.name == "t_end_s") continue;
      const bool pct = st.name == "saturation_time_fraction";
      const double k = pct ? 100.0 : 1e3;
      // A statistic over no runs is "-", never a number.
      const auto cell = [&st, k](double v) { return st.count == 0 ? std::string("-") : fmt::format("{:.4f}", k * v); };
      // The errors in metres are shown in mm, the IAE (m·s) in mm·s, the saturated fraction in %.
      const char* unit = pct ? "%" : st.name == "iae_m_s" ? "mm·s" : "mm";
      fmt::print("| {} [{}] | {} | {} | {} | {} | {} | {} | {} |\n", st.name, unit, st.count,
                 cell(st.mean), cell(st.std), cell(st.p5), cell(st.p50), cell(st.p95), cell(st.max));
    }
    fmt::print("wrote {}/runs.csv, summary.json{}\n", mo.out_dir.string(), r.figures.empty() ? "" : " and the histograms");
  }
  if (r.failed == r.runs) {
    fmt::print(stderr, "ehsctl montecarlo: none of the {} runs finished (each diverged or faulted: see the status "
                       "column of {}/runs.csv)\n", r.runs, mo.out_dir.string());
    return kDiverged;
  }
  return kOk;
}

}  // namespace

Command add_montecarlo_command(CLI::App& app) {
  auto opts = std::make_shared<MonteCarloCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "montecarlo",
      "N runs of a scenario, each with a true plant drawn from its [uncertainty] section (the\n"
      "controller keeps its nominal gains), on K threads. Writes runs.csv (one row per run:\n"
      "drawn parameters, metrics, status), summary.json (mean, std, p5, p50, p95, max of each\n"
      "metric, failed runs) and histograms of max |e| and of the saturation time. The same\n"
      "seed gives a byte-identical runs.csv whatever the number of threads.");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option("--runs", opts->runs, "Number of runs")->capture_default_str()->check(CLI::Range(1, 10000000));
  cmd->add_option("--threads", opts->threads, "Threads (0: one per core)")->capture_default_str();
  cmd->add_option("--seed", opts->seed,
                  "Seed, an integer in [0, 2^64 - 1]; run i draws its plant from the stream (seed, i),\n"
                  "and its sensor noise from another, unless sensor.seed is set")
      ->capture_default_str()
      ->type_name("UINT");
  auto* out = cmd->add_option("--out", opts->out_dir, "Output directory")
                   ->capture_default_str()
                   ->check(non_empty_directory());
  cmd->add_option("--resume", opts->resume,
                  "Continue the batch that was killed part-way in DIR (its checkpoint), with the same\n"
                  "scenario, overrides, seed and --runs; the outputs equal an uninterrupted batch's")
      ->type_name("DIR")
      ->check(non_empty_directory());
  cmd->parse_complete_callback([opts, out] { opts->out_given = out->count() > 0; });
  cmd->add_flag("--no-nn", opts->no_nn, "The controller without the NN term");
  cmd->add_flag("--no-figures", opts->no_figures, "No histograms (no gnuplot)");
  cmd->add_flag("-q,--quiet", opts->quiet, "Print nothing on success (no progress bar)");
  cmd->footer(
      "Example: ehsctl montecarlo scenarios/paper.toml --runs 200 --set simulation.integrator=ros34pw2 \\\n"
      "           --set 'uncertainty.mass_kg=\"uniform 20%\"' --set 'uncertainty.bulk_modulus_pa=\"uniform 20%\"'\n"
      "A progress bar is drawn on stderr when it is a terminal.");
  return [opts] { return montecarlo(*opts); };
}

}  // namespace ehsctl
