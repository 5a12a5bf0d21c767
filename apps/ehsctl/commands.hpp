#pragma once
/// \file The subcommands of ehsctl, one file each. Each registers its options on the CLI11
/// app and returns the callback that runs it; the callback returns the process exit code.

#include <functional>

#include <string>

#include <CLI/CLI.hpp>

#include "ehs/io/summary.hpp"

namespace ehsctl {

/// Exit codes shared by every subcommand.
enum ExitCode : int {
  kOk = 0,
  kFailure = 1,    ///< I/O or internal failure.
  kBadInput = 2,   ///< Invalid option, value or scenario.
  kDiverged = 3,   ///< The simulation diverged, or tune found no feasible gains (outputs say so).
};

using Command = std::function<int()>;

Command add_run_command(CLI::App& app);
Command add_check_command(CLI::App& app);
Command add_reproduce_command(CLI::App& app);
Command add_sweep_command(CLI::App& app);
Command add_bounds_command(CLI::App& app);
Command add_montecarlo_command(CLI::App& app);
Command add_controllers_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_fmu_command(CLI::App& app);
Command add_identify_command(CLI::App& app);
Command add_excite_command(CLI::App& app);
Command add_tune_command(CLI::App& app);
Command add_benchmark_command(CLI::App& app);
Command add_linearize_command(CLI::App& app);
Command add_frf_command(CLI::App& app);
Command add_export_c_command(CLI::App& app);
Command add_replay_command(CLI::App& app);

/// For a case that stopped early, prints "ehsctl COMMAND: case NAME: the simulation diverged at
/// t = ... (state)" to stderr and returns false; for one that finished resolved only to its
/// floor dt (describe_floor), prints the warning and returns true; otherwise true.
[[nodiscard]] bool report_case(const std::string& command, const ehs::io::CaseSummary& c);

}  // namespace ehsctl
