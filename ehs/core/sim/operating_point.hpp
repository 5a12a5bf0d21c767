#pragma once
/// \file A scenario's operating points for linearisation (analysis/linearize.hpp): the state
/// its closed loop reaches at a time, or its equilibrium at a position.

#include <string>

#include "ehs/core/analysis/linearize.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs {

/// The closed loop's augmented state X at t = n·dt (n = round(T/dt)), reached by the rk4
/// reference loop at the scenario's dt (docs/design.md §6; continuous mode whatever the
/// scenario's mode and integrator), with the controller's projection after every step.
/// Throws ArgumentError (at) for T outside [0, simulation.duration_s] or a run that diverges
/// before T.
[[nodiscard]] OperatingPoint operating_point_at_time(const Scenario& scenario, double t_s);

/// The point's argument: ehsctl.linearize(at=) and `ehsctl linearize --at`.
inline constexpr Argument kAtArgument{"at", "--at"};

/// How `ehsctl linearize --at` names its point.
struct LinearizeAt {
  enum class Kind { time, position } kind = Kind::position;
  double value = 0.0;  ///< T [s] or Y [m]
};

/// "t=T", "y=Y,v=0" or "y=Y" (what `ehsctl linearize --at` and ehsctl.linearize(at=) take);
/// ArgumentError saying what is allowed otherwise (v ≠ 0 is not an equilibrium).
[[nodiscard]] LinearizeAt parse_linearize_at(const std::string& text);

/// The scenario's plant and controller linearised at `at` (validated first: std::invalid_argument).
[[nodiscard]] Linearization linearize_scenario(const Scenario& scenario, const LinearizeAt& at);

}  // namespace ehs
