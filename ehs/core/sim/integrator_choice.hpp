#pragma once
/// \file What `simulation.integrator = "auto"` (the default) runs: the fastest continuous-mode
/// integrator that stays within 2 µm of rk4 at dt = 1e-6 s, per plant and controller, as
/// measured on every shipped scenario and controller by bench/integrator_survey.py
/// (docs/performance.md, "The default integrator"):
///
/// - the paper's plant, whatever the law: ros34pw2, whose L-stable steps are not held to the
///   loop's fast poles and cross output times (dense output), with the relay of eq. (25)
///   integrated by its equivalent control for the paper's laws (sliding_system.hpp). Paper
///   run at the default rel_tol = 1e-6: 7 328 steps, 0.032 µm, against dopri5's 607 118. On
///   the smooth laws (pid, backstepping, aux_backstepping) it takes 964-6 017 steps against
///   dopri5's 21 566-86 380, within 0.025 µm (at rel_tol = 1e-7, 40 Monte Carlo runs were
///   2.4-3.7× faster);
/// - the rig's plant (RigActuator): dopri5, whatever the law. ros34pw2's error estimate is
///   not to be trusted on its C⁰/C¹ spool clamp, orifice transition and contact (10.4 µm
///   with F_S = F_C against dopri5's 0.025 µm, docs/fidelity.md).
///
/// Each method says which plants "auto" runs it on (kAutoFor, integrator_registry.hpp); each
/// plant kind is claimed by exactly one method. Sampled mode integrates the plant with fixed
/// RK4 sub-steps whatever is asked.

#include <string>
#include <string_view>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/sim/sim_config.hpp"

namespace ehs {

/// What "auto" is, in the schema's words.
inline constexpr std::string_view kAutoIntegratorDescription =
    "the fastest of the others that meets 2 µm against rk4 at dt = 1e-6 s for this plant and controller "
    "(docs/performance.md)";

/// Which plant `plant` is for "auto": the paper's, or the rig's once any rig option is on.
[[nodiscard]] PlantKind plant_kind(const ActuatorParams& plant) noexcept;

/// The plant kind in words, as the schema's text on "auto" names it: "the paper's plant,
/// whatever the law", "the rig's".
[[nodiscard]] std::string_view describe(PlantKind kind) noexcept;

/// What "auto" picks, in words: "ros34pw2 for the paper's plant, whatever the law, dopri5 for
/// the rig's".
[[nodiscard]] std::string describe_auto_choice();

/// The integrator that runs for `requested` (never Integrator::automatic): `requested` itself
/// unless it is automatic, then the choice above for this plant and controller.
[[nodiscard]] Integrator resolve_integrator(Integrator requested, const ActuatorParams& plant,
                                            ControllerType controller) noexcept;

/// What integrated a scenario's plant: in continuous mode the resolved integrator, in sampled
/// mode rk4 (its fixed sub-steps of dt). summary.json reports it per case.
[[nodiscard]] Integrator ran_integrator(const Scenario& scenario) noexcept;

/// How a scenario is integrated, in words: "continuous mode, rk4 at dt = 1e-05 s",
/// "continuous mode, ros34pw2 (auto), rel_tol = 1e-06" or "sampled mode, T_s = 0.0001 s,
/// rk4 sub-steps of dt = 1e-05 s".
[[nodiscard]] std::string describe_integration(const Scenario& scenario);

}  // namespace ehs
