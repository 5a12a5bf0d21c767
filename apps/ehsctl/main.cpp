// ehsctl: position control of electro-hydraulic actuators, from the command line.
//
// Built twice (CMakeLists.txt). `ehsctl-full` has every command. `ehsctl`
// (EHS_CTL_DELEGATES) has those that need only ehs::io and ehs::core - run, check, reproduce,
// sweep, bounds, montecarlo, compare, controllers - and execs ehsctl-full, from its own
// directory and with the same arguments, for anything else (the other commands, --help, no
// command, any launch across MPI ranks). Ceres, NLopt, libzip and FFTW with their dependencies were 25 of the program's 42
// shared libraries, and loading them cost every start about 7.5 ms, more than half of an
// `ehsctl --version`; the commands that need them run for seconds, so the exec's few
// milliseconds do not show there.
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <exception>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include "commands.hpp"
#include "interrupts.hpp"
#include "ehs/io/mpi_batch.hpp"

namespace {

#ifdef EHS_CTL_DELEGATES
// The command lines this program runs itself; any other goes to ehsctl-full, and so does every
// launch across MPI ranks (this program is built without MPI: CMakeLists.txt).
bool runs_here(int argc, char** argv) {
  if (argc < 2 || ehs::io::mpi::launched_across_ranks()) return false;
  static constexpr std::array<std::string_view, 11> kHere{
      "run", "check", "reproduce", "sweep", "bounds", "montecarlo", "compare", "controllers", "export-c", "replay", "--version"};
  const std::string_view word = argv[1];
  for (const auto w : kHere) {
    if (w == word) return true;
  }
  return false;
}

// Replaces this process with ehsctl-full beside this program; returns only on failure.
int exec_full(char** argv) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) self = argv[0];
  const fs::path full = self.parent_path() / "ehsctl-full";
  ::execv(full.c_str(), argv);
  if (errno == ENOENT) {
    fmt::print(stderr,
               "ehsctl: this command is in {}, which is not built: bash scripts/build.sh builds it\n",
               full.string());
  } else {
    fmt::print(stderr, "ehsctl: cannot run {}, which has this command: {}\n", full.string(), std::strerror(errno));
  }
  return ehsctl::kFailure;
}
#endif

int run_ehsctl(int argc, char** argv) {
  CLI::App app{
      "ehsctl " EHS_VERSION
      " - position control of electro-hydraulic actuators.\n"
      "Implements \"Robust Control of Electro-Hydraulic Systems Subject to Input Constraints\":\n"
      "the third-order actuator model with spool saturation and the robust backstepping\n"
      "controller with a neural-network saturation compensator.\n"
      "Examples: ehsctl run --out results/run        (the paper's Section V scenario)\n"
      "          ehsctl check scenarios/paper.toml   (validate a scenario file)",
      "ehsctl"};
  app.set_version_flag("--version", EHS_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 1 write failure or internal error, 2 invalid input (or an unwritable\n"
      "output directory), 3 the simulation diverged.\n"
      "Run 'ehsctl SUBCOMMAND --help' for the options of each subcommand.");

  const ehsctl::Command run = ehsctl::add_run_command(app);
  const ehsctl::Command check = ehsctl::add_check_command(app);
  const ehsctl::Command reproduce = ehsctl::add_reproduce_command(app);
  const ehsctl::Command sweep = ehsctl::add_sweep_command(app);
  const ehsctl::Command bounds = ehsctl::add_bounds_command(app);
  const ehsctl::Command montecarlo = ehsctl::add_montecarlo_command(app);
  const ehsctl::Command compare = ehsctl::add_compare_command(app);
  const ehsctl::Command controllers = ehsctl::add_controllers_command(app);
  const ehsctl::Command export_c = ehsctl::add_export_c_command(app);
  const ehsctl::Command replay = ehsctl::add_replay_command(app);
#ifndef EHS_CTL_DELEGATES
  const ehsctl::Command fmu = ehsctl::add_fmu_command(app);
  const ehsctl::Command identify = ehsctl::add_identify_command(app);
  const ehsctl::Command excite = ehsctl::add_excite_command(app);
  const ehsctl::Command tune = ehsctl::add_tune_command(app);
  const ehsctl::Command benchmark = ehsctl::add_benchmark_command(app);
  const ehsctl::Command linearize = ehsctl::add_linearize_command(app);
  const ehsctl::Command frf = ehsctl::add_frf_command(app);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RequiredError& e) {
    // A word that is no subcommand: say so, with the list. A subcommand's own missing option
    // (sweep without --vary) is CLI11's message.
    const bool has_word = argc > 1 && argv[1][0] != '-';
    std::string names;
    bool known = false;
    for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known = known || (has_word && sub->get_name() == argv[1]);
    }
    if (has_word && !known) {
      fmt::print(stderr, "ehsctl: unknown subcommand '{}'; the subcommands are: {}\n"
                         "Run with --help for more information.\n", argv[1], names);
      return ehsctl::kBadInput;
    }
    app.exit(e);
    return ehsctl::kBadInput;
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return ehsctl::kBadInput;  // CLI11 would return its own code; ours is 2 for any bad input
  }
  for (const auto* sub : app.get_subcommands()) ehsctl::set_interrupted_command(sub->get_name().c_str());
  // By name: got_subcommand("tune") throws where tune is not registered (EHS_CTL_DELEGATES).
  const std::string command = app.get_subcommands().front()->get_name();
  if (ehs::io::mpi::active() && command != "montecarlo" && command != "sweep" && command != "tune" &&
      command != "benchmark") {
    fmt::print(stderr, "ehsctl {}: runs in one process; of ehsctl's commands montecarlo, sweep, tune and benchmark run "
                       "across MPI ranks. Run it without mpirun\n",
               command);
    return ehsctl::kBadInput;
  }
  try {
    if (app.got_subcommand("run")) return run();
    if (app.got_subcommand("check")) return check();
    if (app.got_subcommand("reproduce")) return reproduce();
    if (app.got_subcommand("sweep")) return sweep();
    if (app.got_subcommand("bounds")) return bounds();
    if (app.got_subcommand("montecarlo")) return montecarlo();
    if (app.got_subcommand("compare")) return compare();
    if (app.got_subcommand("controllers")) return controllers();
    if (app.got_subcommand("export-c")) return export_c();
    if (app.got_subcommand("replay")) return replay();
#ifndef EHS_CTL_DELEGATES
    if (app.got_subcommand("fmu")) return fmu();
    if (app.got_subcommand("identify")) return identify();
    if (app.got_subcommand("excite")) return excite();
    if (app.got_subcommand("tune")) return tune();
    if (app.got_subcommand("benchmark")) return benchmark();
    if (app.got_subcommand("linearize")) return linearize();
    if (app.got_subcommand("frf")) return frf();
#endif
  } catch (const std::exception& e) {
    fmt::print(stderr, "ehsctl: error: {}\n", e.what());
    return ehsctl::kFailure;
  }
  return ehsctl::kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef EHS_CTL_DELEGATES
  // Before anything starts (the interrupt thread, MPI), so that ehsctl-full starts as if run.
  if (!runs_here(argc, argv)) return exec_full(argv);
#endif
  ehsctl::handle_interrupts();
  // Under mpirun every rank runs this program; rank 0 speaks for all of them.
  std::string why;
  if (!ehs::io::mpi::init(argc, argv, why)) {
    // Without MPI running, the launcher's environment says which rank this is.
    const char* r = std::getenv("OMPI_COMM_WORLD_RANK");
    if (r == nullptr) r = std::getenv("PMI_RANK");
    if (r == nullptr || std::string(r) == "0") fmt::print(stderr, "ehsctl: {}\n", why);
    ehs::io::mpi::finalize();
    return ehsctl::kBadInput;
  }
  if (ehs::io::mpi::active() && ehs::io::mpi::rank() != 0) {
    std::FILE* out = std::freopen("/dev/null", "w", stdout);
    std::FILE* err = std::freopen("/dev/null", "w", stderr);
    (void)out;
    (void)err;
  }
  const int rc = run_ehsctl(argc, argv);
  ehs::io::mpi::finalize();
  return rc;
}
