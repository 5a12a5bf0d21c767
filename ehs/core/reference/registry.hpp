#pragma once
/// \file The references a scenario's reference.type can name: one line each. Each is a
/// trajectory class (trajectory.hpp) that also declares
///   kName, kDescription   the name reference.type takes, and one line on what it is
///   Params                its parameters: describe() (parameters.hpp, keys in [reference],
///                         a key shared with another kind keeping one meaning and default),
///                         validate(problems), and optionally validate_horizon(problems, T)
///   cycle_s()             its own cycle, for the final-cycle metric e_F (0: none)
/// and is built from its Params. The scenario's keys, the variant the loops sample and the
/// names all follow from this list (reference.hpp).
///
/// Adding a reference: its header/source pair, and one line here.

#include "ehs/core/reference/chirp.hpp"
#include "ehs/core/reference/multisine.hpp"
#include "ehs/core/reference/prefiltered_step.hpp"
#include "ehs/core/reference/scurve.hpp"
#include "ehs/core/reference/sinusoid.hpp"
#include "ehs/core/reference/table.hpp"
#include "ehs/core/util/type_list.hpp"

namespace ehs {

using ReferenceRegistry = TypeList<
    Sinusoid,  // the default: the paper's
    MultiSine,
    Chirp,
    SCurve,
    PrefilteredStep,
    TableTrajectory>;

}  // namespace ehs
