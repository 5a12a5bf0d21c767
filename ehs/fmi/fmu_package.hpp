#pragma once
/// \file Writes an FMU: the zip archive of modelDescription.xml, binaries/linux64/<model>.so and
/// resources/scenario.toml (the scenario whose values are the parameters' start values, and
/// which the binary reads when it is instantiated).

#include <filesystem>
#include <string>

#include "ehs/core/sim/scenario.hpp"
#include "ehs/fmi/fmu_model.hpp"

namespace ehs::fmi {

/// The scenario as an FMU carries it: `scenario` itself, except that a table reference
/// (reference.type = "csv"), which neither FMU reads, is replaced by the default reference so
/// that the FMU needs no file beside it; a table load (load.type = "csv") likewise becomes the
/// constant plant.load_force_n, to which the plant FMU's F_L input adds.
[[nodiscard]] Scenario scenario_for_fmu(const Scenario& scenario);

/// The platform folder the binaries go to (binaries/linux64) and what it requires of a binary:
/// a 64-bit little-endian ELF shared object for the machine ehsctl is built for.
inline constexpr const char* kPlatformFolder = "linux64";

/// "" when `binary` is an FMU binary for kPlatformFolder (read from its ELF header and program
/// headers); else what it is instead: "not an ELF file (it starts with \"#!/b\")", "an ELF
/// relocatable object (.o), not a shared object", "an ELF shared object for AArch64 (machine
/// 183), not x86-64", "a position-independent executable (it has a program interpreter)", ...
[[nodiscard]] std::string check_fmu_binary(const std::filesystem::path& binary);

/// Writes `fmu_file` for `kind` and `scenario` with the binary `binary` (ehs_controller.so or
/// ehs_plant.so). Throws std::runtime_error naming the file when it cannot be read or written,
/// or when check_fmu_binary() refuses it.
void write_fmu(FmuKind kind, const Scenario& scenario, const std::filesystem::path& binary,
               const std::filesystem::path& fmu_file);

}  // namespace ehs::fmi
