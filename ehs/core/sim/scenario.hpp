#pragma once
/// \file A whole study: plant, controller, reference, simulation and metric windows; and the
/// paper's Section V as the built-in scenario (docs/design.md).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/core/analysis/metrics.hpp"
#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/model/load.hpp"
#include "ehs/core/reference/reference.hpp"
#include "ehs/core/sim/sensor.hpp"
#include "ehs/core/sim/sim_config.hpp"
#include "ehs/core/sim/uncertainty.hpp"

#include "ehs/core/validation.hpp"

namespace ehs {

struct Scenario {
  std::string name = "paper";
  ActuatorParams plant{};
  LoadProfile load{};  ///< F_L(t) = load.force_n(t, plant.load_force_n)
  ControllerType controller_type{};  ///< The first of the registry: the paper's law.
  /// Every registered controller's configuration ([controller]: the paper's gains, [pid], ...);
  /// config<C>() reaches one.
  ControllerConfigs controllers{};
  ReferenceSpec reference{};
  SensorSpec sensor{};  ///< Sampled mode only.
  SimConfig sim{};
  std::vector<TimeWindow> windows{{22.0, 23.0}};  ///< Metric windows [s] (docs/design.md §10).
  /// Length of the final-cycle window of e_F [s], ≥ 0; 0: the reference's own cycle
  /// (Reference::cycle_s), or the last 10 % of the horizon when it has none.
  double final_cycle_s = 0.0;
  /// The settling band of the step-response metrics, a fraction of each move, in (0, 1).
  double settling_band = 0.02;
  /// The plant the model-based controllers assume; unset: `plant`. A Monte Carlo run sets
  /// it to the scenario's plant and draws `plant`.
  std::optional<ActuatorParams> nominal_plant;
  /// How `ehsctl montecarlo` draws the true plant of each run (none by default; `run` ignores it).
  UncertaintySpec uncertainty{};

  /// Records every problem (field, value, allowed range) in `problems`.
  void validate(check::Problems& problems) const;
  /// Throws ValidationError (a std::invalid_argument) listing every problem.
  void validate() const;

  /// The plant the controllers assume.
  [[nodiscard]] const ActuatorParams& nominal() const noexcept { return nominal_plant ? *nominal_plant : plant; }
  /// One controller configuration, e.g. config<RobustNnConfig>().k_e.
  template <class C>
  [[nodiscard]] C& config() noexcept {
    return controllers.get<C>();
  }
  template <class C>
  [[nodiscard]] const C& config() const noexcept {
    return controllers.get<C>();
  }
  /// The final-cycle window [T − c, T] of e_F.
  [[nodiscard]] TimeWindow final_cycle_window(const Reference& ref) const noexcept;
};

/// The paper's study (Section V); `nn_enabled` picks "proposed" (true) or "without NN".
[[nodiscard]] Scenario paper_scenario(bool nn_enabled = true);

/// "" for a scenario in sampled mode; else the warning for `target` ("the FMU", "the C API's
/// controller", "the generated parameters"), which runs the law sampled at T_s: the
/// scenario's gains were set, and by `ehsctl tune` scored, in continuous mode, and a law
/// tuned so can saturate nearly all the time when sampled. It names the check to run.
[[nodiscard]] std::string continuous_gains_warning(const Scenario& s, std::string_view target);

}  // namespace ehs
