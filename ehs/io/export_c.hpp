#pragma once
/// \file `ehsctl export-c`: a scenario's controller as the parameters of the chip's build
/// (ehs/embedded/ehs_mcu.h): the generated ehs_params.h (the law, the layout, the storage it
/// needs, and the struct of its parameters, one double per scenario key) and ehs_params.c (the
/// scenario's values, `ehs_scenario_params`).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "ehs/core/sim/scenario.hpp"

namespace ehs::io {

struct ExportedC {
  std::string law;                   ///< the registry's name of the law
  std::size_t count = 0;             ///< parameters, the period included
  std::uint32_t layout = 0;          ///< the keys' fingerprint (param_layout.hpp)
  std::size_t controller_bytes = 0;  ///< EHS_CONTROLLER_BYTES
  bool single_precision = false;     ///< EHS_PARAMS_SINGLE: the law in float
  std::string params_h;              ///< ehs_params.h
  std::string params_c;              ///< ehs_params.c
};

/// The generated files for `scenario`'s controller, its nominal plant and its
/// simulation.sample_time_s; `source` names the scenario in their first comment. The scenario
/// is validated by whoever made it (the scenario reader). With `single_precision`, the chip builds
/// the law in float (single_precision.hpp; std::invalid_argument for a law without one).
[[nodiscard]] ExportedC export_c(const Scenario& scenario, std::string_view source, bool single_precision = false);

/// The C identifier of a scenario key: "controller.k_e" → "controller_k_e".
[[nodiscard]] std::string c_field_name(std::string_view section, std::string_view key);

}  // namespace ehs::io
