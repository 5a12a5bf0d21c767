#pragma once
/// \file How a subcommand names its scenario: an optional SCENARIO.toml (the built-in paper
/// scenario when absent) and any number of `--set section.key=value` overrides, validated
/// like the file.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/io/scenario_file.hpp"

namespace ehsctl {

struct ScenarioOptions {
  std::string file;                ///< "" for the built-in paper scenario
  std::vector<std::string> sets;   ///< --set overrides, in order
  std::string integrator;          ///< --integrator, "" when not given
};

/// Adds the SCENARIO positional, --set and --integrator to `cmd`.
void add_scenario_options(CLI::App& cmd, ScenarioOptions& opts, bool file_required = false);

/// The resolved, validated scenario; std::nullopt after printing every problem to stderr as
/// "ehsctl COMMAND: ..." lines (the caller exits with kBadInput).
[[nodiscard]] std::optional<ehs::Scenario> resolve_scenario(const ScenarioOptions& opts,
                                                           const std::string& command,
                                                           const std::vector<ehs::io::Override>& shorthand = {});

/// Prints plausibility_warnings(s) (ehs/core/sim/plausibility.hpp) to stderr, each as
/// "ehsctl COMMAND: warning: ...".
void print_plausibility_warnings(const ehs::Scenario& s, const std::string& command);

/// For the commands that run the scenario's law sampled whatever simulation.mode says (export-c,
/// replay): what its period T_s requires of its gains (an observer's bandwidth against 0.5/T_s,
/// ...), which the scenario's own check makes only in sampled mode. false after printing every
/// problem as "ehsctl COMMAND: ..." lines (the caller exits with kBadInput).
[[nodiscard]] bool check_sampled_law(const ehs::Scenario& s, const std::string& command);

/// Adds --precision double|single (the law's arithmetic; default double) to `cmd`: run, replay
/// and export-c. `help` says what it means for the command.
void add_precision_option(CLI::App& cmd, std::string& precision, const std::string& help);

/// For --precision single: that the scenario's law has a float version and its gains are within
/// float's range (single_precision.hpp). false after printing "ehsctl COMMAND: --precision
/// single: why" and `tail` (the caller exits with kBadInput).
[[nodiscard]] bool check_single_precision(const ehs::Scenario& s, const std::string& command,
                                          const std::string& tail = "");

/// A seed as the user typed it: decimal digits only, in [0, 2^64 − 1]; std::nullopt for a
/// sign, another base, a fraction or a value out of range (which CLI11 would wrap).
[[nodiscard]] std::optional<std::uint64_t> parse_seed(const std::string& text);

/// `text`, cut to 60 characters for a message.
[[nodiscard]] std::string shorten(const std::string& text);

/// Prints a bad-input message "ehsctl COMMAND: invalid input: TEXT" to stderr.
void print_bad_input(const std::string& command, const std::string& text);
/// The same for a refused request: an ehs::ArgumentError in the command line's spelling
/// ("--at y=0.5: ..."), any other exception by its what().
void print_bad_input(const std::string& command, const std::exception& e);

/// The checks every command makes of where its outputs go before it does any work: `out_dir`
/// names a directory that exists or can be made and is writable (nothing is created), and,
/// when `figures`, gnuplot is on PATH. false after printing the problem to stderr (the caller
/// exits with kBadInput); so a command never does its work and then loses it, and never leaves
/// an empty directory behind.
[[nodiscard]] bool check_output_dir(const std::string& command, const std::string& out_dir, bool figures);

/// For --out and --resume of the batch commands: an empty DIR is refused (exit 2), never taken
/// for the option's absence, which would start a fresh batch elsewhere or write nothing.
CLI::Validator non_empty_directory();

/// Writes a command's files into `out_dir` as one set (ehs::io::OutputDir: staged, then moved
/// in): write(stage) fills the stage. false, after printing "ehsctl COMMAND: why", when the
/// directory cannot be made (the caller exits with kBadInput).
[[nodiscard]] bool write_staged(const std::string& command, const std::string& out_dir,
                                const std::function<void(const std::filesystem::path&)>& write);

}  // namespace ehsctl
