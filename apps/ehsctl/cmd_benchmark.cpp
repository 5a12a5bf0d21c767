// ehsctl benchmark: every law tuned alike on every task of a suite, then scored on held-out
// plants (ehs/tune/benchmark.hpp, docs/benchmark.md).
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "interrupts.hpp"
#include "scenario_options.hpp"
#include "ehs/io/checkpoint.hpp"
#include "ehs/io/montecarlo.hpp"
#include "ehs/io/mpi_batch.hpp"
#include "ehs/tune/benchmark.hpp"
#include "ehs/tune/tuner.hpp"

namespace ehsctl {

namespace {

namespace fs = std::filesystem;

struct BenchmarkCliOptions {
  std::vector<std::string> tasks;  // files or directories; none: scenarios/benchmark
  std::vector<std::string> sets;
  std::string laws;
  std::size_t max_evals = 120;
  std::size_t robust = 4;
  std::size_t held_out = 16;
  unsigned threads = 0;
  std::string seed = "1";
  std::string out_dir = "results/benchmark";
  std::string resume;
  bool out_given = false;
  bool no_figures = false;
  bool quiet = false;
};

constexpr const char* kCmd = "benchmark";

// The task files: each file as given, each directory's *.toml in name order.
std::optional<std::vector<fs::path>> task_files(const std::vector<std::string>& given) {
  std::vector<fs::path> files;
  const std::vector<std::string> items = given.empty() ? std::vector<std::string>{"scenarios/benchmark"} : given;
  for (const auto& item : items) {
    std::error_code ec;
    if (fs::is_directory(item, ec)) {
      std::vector<fs::path> in;
      try {
        in = ehs::tune::suite_files(item);
      } catch (const std::runtime_error& e) {
        print_bad_input(kCmd, e.what());
        return std::nullopt;
      }
      if (in.empty()) {
        print_bad_input(kCmd, fmt::format("{}: the directory holds no task (*.toml)", item));
        return std::nullopt;
      }
      files.insert(files.end(), in.begin(), in.end());
    } else {
      files.emplace_back(item);
    }
  }
  return files;
}

int benchmark(const BenchmarkCliOptions& o) {
  if (!o.resume.empty() && o.out_given && o.out_dir != o.resume) {
    print_bad_input(kCmd, fmt::format("--out {} and --resume {}: a resumed benchmark writes where it started; give "
                                      "--resume DIR alone",
                                      o.out_dir, o.resume));
    return kBadInput;
  }
  const auto files = task_files(o.tasks);
  if (!files) return kBadInput;
  ehs::tune::BenchmarkOptions bo;
  bool bad = false;
  for (const auto& f : *files) {
    ScenarioOptions so;
    so.file = f.string();
    so.sets = o.sets;
    const auto s = resolve_scenario(so, kCmd);
    if (!s) {
      bad = true;
      continue;
    }
    bo.tasks.push_back({f.stem().string(), *s, f.string()});
  }
  if (bad) return kBadInput;
  if (!o.laws.empty()) {
    std::size_t start = 0;
    while (start <= o.laws.size()) {
      const std::size_t comma = std::min(o.laws.find(',', start), o.laws.size());
      const std::string name = o.laws.substr(start, comma - start);
      try {
        bo.laws.push_back(ehs::parse_controller_type(name));
      } catch (const std::invalid_argument& e) {
        print_bad_input(kCmd, fmt::format("--laws {}: {}", o.laws, e.what()));
        return kBadInput;
      }
      start = comma + 1;
    }
  }
  const std::optional<std::uint64_t> seed = parse_seed(o.seed);
  if (!seed) {
    print_bad_input(kCmd, fmt::format("--seed {}: must be an integer in [0, 2^64 - 1 = 18446744073709551615]",
                                      shorten(o.seed)));
    return kBadInput;
  }
  bo.max_evals = o.max_evals;
  bo.robust = o.robust;
  bo.held_out = o.held_out;
  bo.seed = *seed;
  bo.threads = o.threads;
  bo.out_dir = o.resume.empty() ? o.out_dir : o.resume;
  bo.resume = !o.resume.empty();
  bo.figures = !o.no_figures;
  try {
    ehs::tune::check_benchmark(bo);
  } catch (const std::invalid_argument& e) {
    print_bad_input(kCmd, e);
    return kBadInput;
  }
  if (!bo.resume && !check_output_dir(kCmd, bo.out_dir.string(), bo.figures)) return kBadInput;
  set_interrupt_hint(fmt::format("ehsctl benchmark: the finished cells are kept in {}/{}; continue with the same "
                                 "command and --resume {}{}",
                                 bo.out_dir.string(), ehs::io::kPartialDirName, bo.out_dir.string(),
                                 o.resume.empty() ? " in place of --out" : ""));
  const bool tty = ::isatty(STDERR_FILENO) == 1 && !o.quiet;
  const auto start = std::chrono::steady_clock::now();
  if (tty) {
    bo.progress = [start](std::size_t done, std::size_t total) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = done > 0 ? el * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
      const int width = 30;
      const auto fill = static_cast<std::size_t>(width * static_cast<double>(done) / static_cast<double>(total));
      fmt::print(stderr, "\rehsctl benchmark: [{:<{}}] {}/{} cells, {:.0f} s, ETA {:.0f} s   ", std::string(fill, '#'),
                 width, done, total, el, eta);
      if (done == total) fmt::print(stderr, "\n");
    };
  }
  ehs::tune::BenchmarkResult r;
  try {
    r = ehs::tune::run_benchmark(bo);
  } catch (const std::invalid_argument& e) {
    print_bad_input(kCmd, e);
    ehs::io::mpi::abort(kBadInput);
    return kBadInput;
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "ehsctl benchmark: {}\n", e.what());
    ehs::io::mpi::abort(kFailure);
    return kFailure;
  }
  if (r.worker_rank) return kOk;
  if (r.replaced_cells > 0) {
    fmt::print(stderr, "ehsctl benchmark: note: {} held an unfinished benchmark ({} cells done), replaced by this "
                       "one; --resume {} would have continued it\n",
               bo.out_dir.string(), r.replaced_cells, bo.out_dir.string());
  }
  if (!o.quiet) {
    if (r.resumed_cells > 0) fmt::print("ehsctl benchmark: resumed after {} of {} cells\n", r.resumed_cells, r.cells.size());
    fmt::print("{}\nehsctl benchmark: {} laws × {} tasks in {:.1f} s{}; wrote {}/table.md, table.csv, summary.json, "
               "tuned/{}\n",
               r.table_md, r.laws.size(), r.tasks.size(), r.wall_time_s,
               ehs::io::mpi::active() ? fmt::format(" on {} MPI ranks", ehs::io::mpi::size()) : std::string(),
               bo.out_dir.string(), bo.figures ? ", heatmap.png" : "");
  }
  std::size_t ok = 0;
  for (const auto& c : r.cells) ok += c.status == "ok" ? 1U : 0U;
  if (ok == 0) {
    fmt::print(stderr, "ehsctl benchmark: no cell is ok (each infeasible, diverged or past a constraint on the "
                       "held-out plants): see the status column of {}/table.csv\n",
               bo.out_dir.string());
    return kDiverged;
  }
  return kOk;
}

}  // namespace

Command add_benchmark_command(CLI::App& app) {
  auto opts = std::make_shared<BenchmarkCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "benchmark",
      "Tune every law alike on every task (the same budget, constraints and drawn plants), then\n"
      "score each tuned law on held-out plants drawn from the task's [uncertainty]. Writes\n"
      "table.md, table.csv, summary.json, tuned/TASK/LAW.toml (ehsctl run takes them) and a heat\n"
      "map. See docs/benchmark.md.");
  cmd->add_option("TASK", opts->tasks,
                  "Task scenarios, or directories of them (default: scenarios/benchmark, the shipped suite)");
  cmd->add_option("--set", opts->sets, "Override a key of every task (repeatable), as run's --set");
  cmd->add_option("--laws", opts->laws, "Comma-separated laws (default: every registered law)");
  cmd->add_option("--max-evals", opts->max_evals, "Candidates each cell's tuning scores")->capture_default_str();
  cmd->add_option("--robust", opts->robust, "Drawn plants each candidate is scored on")->capture_default_str();
  cmd->add_option("--held-out", opts->held_out, "Drawn plants the tuned gains are scored on")->capture_default_str();
  cmd->add_option("--threads", opts->threads, "Threads (0: one per core); the result does not depend on it")
      ->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Seed of the searches and of the drawn plants")->capture_default_str();
  auto* out = cmd->add_option("--out", opts->out_dir, "Output directory")
                   ->capture_default_str()
                   ->check(non_empty_directory());
  cmd->add_option("--resume", opts->resume,
                  "Continue the benchmark that was killed part-way in DIR, with the same tasks and options")
      ->type_name("DIR")
      ->check(non_empty_directory());
  cmd->parse_complete_callback([opts, out] { opts->out_given = out->count() > 0; });
  cmd->add_flag("--no-figures", opts->no_figures, "No heat map (no gnuplot)");
  cmd->add_flag("-q,--quiet", opts->quiet, "Print nothing on success (no progress bar)");
  cmd->footer("Example: ehsctl benchmark --laws pid,adrc,cf_backstepping --max-evals 60 --out results/bench\n"
              "Runs across MPI ranks under mpirun; a progress bar is drawn on stderr when it is a terminal.");
  return [opts] { return benchmark(*opts); };
}

}  // namespace ehsctl
