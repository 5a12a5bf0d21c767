#pragma once
/// \file What every plant component (plant_components.hpp) declares beside its states: the
/// timeseries columns it adds.

namespace ehs {

/// The group of timeseries columns (sim/timeseries_columns.hpp) a plant component adds to a
/// run's file: the metering spool x_v, or the chambers' p_A and p_B.
enum class ComponentColumns {
  none,      ///< nothing beyond the contract's columns
  spool,     ///< x_v
  chambers,  ///< p_A, p_B
};

}  // namespace ehs
