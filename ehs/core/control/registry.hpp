#pragma once
/// \file The controllers ehsctl offers: one line each, in the order `ehsctl controllers`
/// lists them. Everything else (the names a scenario's controller.type takes, the sections
/// of gains in the scenario file, the variant the loops dispatch on, `ehsctl controllers`,
/// the Python module) is derived from this list and from each entry's own declarations:
///
///   kName, kDescription        the name and one line on what it is
///   Configs                    TypeList of the configuration structs it reads; each has
///                              kSection, describe() (parameters.hpp) and validate()
///   kUsesNominalPlant          whether its law uses the nominal plant's parameters
///   make(setup)                the law, from setup.config<C>() and setup.nominal(), built by
///                              setup.build<Law>(args...) (which checks them on the host, and
///                              trusts export-c's on the chip: embedded/)
///   check_sample_time(...)     optional: what sampled mode's period T_s requires of it
///   kTuneRanges                the gains `ehsctl tune` searches without --gains, and their
///                              intervals (TuneRange, controller.hpp)
///
/// and of its law (the type make() returns): kStates (name, unit and error scale of each
/// continuous state), evaluate(), project() and the SampledController update().
///
/// Adding a controller: its header/source pair, and one line here.

#include "ehs/core/control/adrc.hpp"
#include "ehs/core/control/arc.hpp"
#include "ehs/core/control/aux_backstepping.hpp"
#include "ehs/core/control/backstepping.hpp"
#include "ehs/core/control/cf_backstepping.hpp"
#include "ehs/core/control/pid.hpp"
#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/util/type_list.hpp"

namespace ehs {

using ControllerRegistry = TypeList<
    RobustNnBackstepping,  // the default: the paper's
    RobustBackstepping,
    Pid,
    Backstepping,
    AuxBackstepping,
    Adrc,
    CfBackstepping,
    Arc>;

}  // namespace ehs
