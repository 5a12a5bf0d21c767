#pragma once
/// \file Writes an FMU: the zip archive of modelDescription.xml, binaries/linux64/<model>.so and
/// resources/scenario.toml (the scenario whose values are the parameters' start values, and
/// which the binary reads when it is instantiated).

#include <filesystem>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/fmi/fmu_model.hpp"

namespace ehs::fmi {

/// The scenario as an FMU carries it: `scenario` itself, except that a table reference
/// (reference.type = "csv"), which neither FMU reads, is replaced by the default reference so
/// that the FMU needs no file beside it; a table load (load.type = "csv") likewise becomes the
/// constant plant.load_force_n, to which the plant FMU's F_L input adds.
[[nodiscard]] Scenario scenario_for_fmu(const Scenario& scenario);

/// Writes `fmu_file` for `kind` and `scenario` with the binary `binary` (ehs_controller.so or
/// ehs_plant.so). Throws std::runtime_error naming the file when it cannot be read or written.
void write_fmu(FmuKind kind, const Scenario& scenario, const std::filesystem::path& binary,
               const std::filesystem::path& fmu_file);

}  // namespace ehs::fmi
