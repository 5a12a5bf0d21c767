#pragma once
/// \file The [tune] section of a scenario file: what `ehsctl tune` searches when the command
/// line does not say.
///
///   [tune]
///   objective = "rms_error_m"
///   constraints = ["chattering <= 0.05", "saturation_time_fraction <= 0.2"]
///   loop_at = "y=0.03,v=0"             # where the loop metrics linearise (default: y_d(0))
///   [tune.gains]
///   "controller.k_e" = [0.1, 100.0]     # or: controller.k_e = [0.1, 100.0]
///   "controller.k_z" = [1e-6, 1e-2]
///
/// Every other command ignores the section.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ehs::tune {

struct GainRequest {
  std::string key;
  double lower = 0.0;
  double upper = 0.0;
  std::string origin;  ///< "paper.toml:31:1"
};

struct TuneSection {
  std::vector<GainRequest> gains;
  std::optional<std::string> objective;
  std::vector<std::string> constraints;
  std::optional<std::string> loop_at;
};

/// The file's [tune] section (empty when it has none). Throws io::ScenarioError, with
/// file:line:column, for a malformed section; the file's own TOML errors are left to the
/// scenario parser, which reads the file first.
[[nodiscard]] TuneSection read_tune_section(const std::filesystem::path& file);

}  // namespace ehs::tune
