#pragma once
/// \file A whole study: plant, controller, reference, simulation and metric windows; and the
/// paper's Section V as the built-in scenario (DESIGN.md items 1-10).

#include <string>
#include <vector>

#include <optional>

#include "ehs/core/analysis/metrics.hpp"
#include "ehs/core/control/aux_backstepping.hpp"
#include "ehs/core/control/backstepping.hpp"
#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/control/pid.hpp"
#include "ehs/core/control/robust_nn_backstepping.hpp"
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
  /// The piston's stroke [m], > 0: y_d must stay in [0, stroke] (58 mm: the paper's
  /// reference spans 3.5-52.5 mm).
  double stroke_m = 0.058;
  LoadProfile load{};  ///< F_L(t) = load.force_n(t, plant.load_force_n)
  ControllerType controller_type = ControllerType::robust_nn_backstepping;
  RobustNnConfig controller{};  ///< The paper's gains ([controller]).
  PidConfig pid{};
  BacksteppingConfig backstepping{};  ///< Also the stage gains of aux_backstepping.
  AuxBacksteppingConfig aux_backstepping{};
  ReferenceSpec reference{};
  SensorSpec sensor{};  ///< Sampled mode only.
  SimConfig sim{};
  std::vector<TimeWindow> windows{{22.0, 23.0}};  ///< Metric windows [s] (DESIGN.md §10).
  /// Length of the final-cycle window of e_F [s], ≥ 0; 0: the reference's own cycle
  /// (Reference::cycle_s), or the last 10 % of the horizon when it has none.
  double final_cycle_s = 0.0;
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
  /// The final-cycle window [T − c, T] of e_F.
  [[nodiscard]] TimeWindow final_cycle_window(const Reference& ref) const noexcept;
};

/// The paper's study (Section V); `nn_enabled` picks "proposed" (true) or "without NN".
[[nodiscard]] Scenario paper_scenario(bool nn_enabled = true);

}  // namespace ehs
