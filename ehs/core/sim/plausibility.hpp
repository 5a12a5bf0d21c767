#pragma once
/// \file What a valid scenario may still get wrong without a word: values that pass their
/// bounds but no rig has (a unit slip: a spool limit of 7.9 m, a supply of 40 Pa), and a
/// reference the valve cannot follow at the supply pressure. `ehsctl check` and `ehsctl run`
/// print each as a warning with its numbers; nothing is refused (a study may want them).
///
/// The reference's speed is held against the fastest steady speed the valve gives, eqs. (1)-(3)
/// at rest in acceleration with the spool fully open: ṗ_L = 0 and ÿ = 0 give
///   A_p v + C_tl p_L = C_d ω x √((p_s − sgn(x) p_L)/ρ),   p_L = (b v + F_L)/A_p,
/// solved for v by bisection, for each direction with its spool limit (u_u out, u_l in; sgn(x)
/// as the scenario's valve law takes it). A y_d whose |ẏ_d| passes it cannot be tracked at
/// steady speed: the law saturates. The spring k y is left out (it lowers the bound one way and
/// raises it the other, with where the piston is), and so are the inertia and a rig's
/// two chambers (A_p for both edges): the check names a likely infeasibility, it does not
/// measure one. (On the paper's plant the leakage through p_L = b v/A_p takes the no-load
/// 34 mm/s to 14.2 mm/s.)

#include <string>
#include <vector>

#include "ehs/core/sim/scenario.hpp"

namespace ehs {

/// The steady piston speed with the spool held at `x_m` [m/s], signed as x_m (the file
/// comment); the load F_L is plant.load_force_n.
[[nodiscard]] double steady_speed_m_s(const ActuatorParams& plant, double x_m) noexcept;

/// Every warning for `s` (empty when there is none), each one sentence naming the key, the
/// value and what is plausible or feasible.
[[nodiscard]] std::vector<std::string> plausibility_warnings(const Scenario& s);

}  // namespace ehs
