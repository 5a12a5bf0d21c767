#pragma once
/// \file A whole study: plant, controller, reference, simulation and metric windows; and the
/// paper's Section V as the built-in scenario (DESIGN.md items 1-10).

#include <string>
#include <vector>

#include "ehs/core/analysis/metrics.hpp"
#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/reference/sinusoid.hpp"
#include "ehs/core/sim/sim_config.hpp"
#include "ehs/core/sim/uncertainty.hpp"

#include "ehs/core/validation.hpp"

namespace ehs {

struct Scenario {
  std::string name = "paper";
  ActuatorParams plant{};
  RobustNnConfig controller{};
  SinusoidParams reference{};
  SimConfig sim{};
  std::vector<TimeWindow> windows{{22.0, 23.0}};  ///< Metric windows [s] (DESIGN.md §10).
  /// How `ehsctl montecarlo` draws the true plant of each run (none by default; `run` ignores it).
  UncertaintySpec uncertainty{};

  /// Records every problem (field, value, allowed range) in `problems`.
  void validate(check::Problems& problems) const;
  /// Throws ValidationError (a std::invalid_argument) listing every problem.
  void validate() const;
};

/// The paper's study (Section V); `nn_enabled` picks "proposed" (true) or "without NN".
[[nodiscard]] Scenario paper_scenario(bool nn_enabled = true);

}  // namespace ehs
