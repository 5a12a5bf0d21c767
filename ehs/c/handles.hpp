#pragma once
/// \file The objects behind the C API's handles, in C++: a validated scenario and what is made
/// from it, and the checked operations on them. The FMUs (ehs/fmi) build on these directly;
/// a C user sees only ehs.h, whose handles are values of the handle table (handle_table.hpp),
/// never these objects' addresses.

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "ehs/c/ehs.h"
#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/model/plant.hpp"
#include "ehs/core/reference/reference.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs::c {

/// The longest controller period ehs_controller_update() takes [s].
inline constexpr double kMaxControllerStepS = EHS_CONTROLLER_MAX_DT_S;
/// The most RK4 sub-steps one ehs_plant_step() takes.
inline constexpr double kMaxPlantSubSteps = EHS_PLANT_MAX_SUBSTEPS;

struct Error {
  std::vector<std::string> messages;
  std::vector<std::string> keys;
  std::string text;  ///< The messages, one per line.
};

struct Controller {
  /// Throws std::invalid_argument when the scenario's gains are invalid.
  explicit Controller(const Scenario& s);
  Scenario scenario;
  AnyController law;
  SpoolLimits spool;  ///< The nominal plant's, for the saturation flag.
  std::string warning;  ///< continuous_gains_warning(): "" when the scenario is in sampled mode
};

struct Plant {
  explicit Plant(const Scenario& s);
  Scenario scenario;
  AnyPlant actuator;  ///< The paper's, or the rig's when the scenario turns its physics on.
  /// The plant's state: its first Plant::kNumStates entries (3 for the paper's, 6 for the rig's).
  std::array<double, kMaxPlantStates> x{};
  double t_s = 0.0;
  double external_force_n = 0.0;
};

struct Trajectory {
  explicit Trajectory(const Scenario& s) : scenario(s), reference(s.reference) {}
  Scenario scenario;
  Reference reference;
};

/// The error for an exception thrown while a scenario was read, validated or made into objects:
/// one message per diagnostic or problem. Never throws (an allocation failure gives nullptr).
[[nodiscard]] std::unique_ptr<Error> error_from_current_exception() noexcept;
/// An error of one message.
[[nodiscard]] std::unique_ptr<Error> make_error(const std::string& key, const std::string& message) noexcept;

/// Sets the plant's state from y, ẏ, p_L (a rig plant's chambers and spool at rest for them).
void set_plant_state(Plant& p, const State& x0) noexcept;
/// y, ẏ, p_L of the plant's state.
[[nodiscard]] Measurement plant_measurement(const Plant& p) noexcept;

/// The RK4 sub-steps of a plant step of h_s > 0: simulation.dt_s when h_s is a multiple of it
/// to within rounding, else h_s / ceil(h_s / dt_s). Their count may exceed kMaxPlantSubSteps
/// (or be inf): plant_step() refuses such a step.
struct SubSteps {
  double count = 0.0;
  double size_s = 0.0;
};
[[nodiscard]] SubSteps plant_substeps(const Plant& p, double h_s) noexcept;

/// Integrates `p` over h_s with the spool command u held, as sampled mode does (sub-steps of
/// plant_substeps()). EHS_INVALID_ARGUMENT (nothing changed): h_s not finite and > 0, u NaN,
/// more than kMaxPlantSubSteps sub-steps, or t + h_s not above t. EHS_DIVERGED: the state left
/// the finite numbers; it is kept as it was.
[[nodiscard]] ehs_status plant_step(Plant& p, double u_m, double h_s) noexcept;

/// One control period (ehs_controller_update): EHS_INVALID_ARGUMENT (nothing changed) for a
/// dt_s not in [0, kMaxControllerStepS]; EHS_HELD as documented in ehs.h.
[[nodiscard]] ehs_status controller_update(Controller& c, const ehs_measurement& m, const ehs_reference_sample& r,
                                           double dt_s, double& u_m, ehs_signals* signals) noexcept;
/// u and the signals at the current states (ehs_controller_output); `own`, when not NULL, gets
/// the law's own signals (kMaxLawSignals values, those it does not declare 0).
[[nodiscard]] ehs_status controller_output(const Controller& c, const ehs_measurement& m,
                                           const ehs_reference_sample& r, double& u_m, ehs_signals* signals,
                                           double* own = nullptr) noexcept;
/// y_d(t) and its derivatives: EHS_INVALID_ARGUMENT for a non-finite t_s or a non-finite result.
[[nodiscard]] ehs_status trajectory_sample(const Trajectory& r, double t_s, ehs_reference_sample& out) noexcept;

}  // namespace ehs::c
