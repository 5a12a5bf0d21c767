#pragma once
/// \file `ehsctl replay`: a scenario's controller run sample by sample on a recorded sensor
/// trajectory, as a controller on the rig (or on a chip: ehs_mcu.h) runs it, one update() per row.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "ehs/core/control/controller.hpp"
#include "ehs/core/model/measurement.hpp"
#include "ehs/core/sim/scenario.hpp"

namespace ehs::io {

/// One row of a sensor trajectory: the time, what the sensors read, and the reference sample.
struct ReplayRow {
  double t_s = 0.0;
  Measurement m{};
  ReferenceSample ref{};
};

/// A sensor trajectory from a CSV file with a header row: t, y, y_dot and p_L (SI units, the
/// columns of `ehsctl run`'s timeseries.csv), and optionally y_d, dy_d, ddy_d and dddy_d; where
/// those are absent, the scenario's reference at t gives them. Throws std::invalid_argument
/// naming the file, the line and the column for a missing column, a cell that is not a finite
/// number, t not increasing, or no rows; and for rows whose median spacing is not
/// simulation.sample_time_s (within 1 %), since the law updates once a row with dt = T_s.
[[nodiscard]] std::vector<ReplayRow> read_sensor_trajectory(const std::filesystem::path& file,
                                                            const Scenario& scenario);

/// The law's output at each row: u, whether the update held it (a fault), and its states after.
struct ReplayResult {
  std::vector<std::string> state_names;
  std::vector<double> u_m;
  std::vector<int> fault;
  std::vector<std::vector<double>> states;  ///< per row, the law's states after its update
};

/// The scenario's controller (its nominal plant, its configuration) updated once per row with
/// dt = simulation.sample_time_s, from its initial states; with `single_precision`, its law in
/// float (single_precision.hpp: std::invalid_argument for a law without one).
[[nodiscard]] ReplayResult replay(const Scenario& scenario, const std::vector<ReplayRow>& rows,
                                  bool single_precision = false);

/// The rows and the result as CSV: t, u, fault, then the states; every number exact (%.17g).
[[nodiscard]] std::string replay_csv(const std::vector<ReplayRow>& rows, const ReplayResult& r);

/// The rows as the chip's test program reads them (embedded/): per row the doubles y, ẏ, p_L,
/// y_d, ẏ_d, ÿ_d, y_d⁽³⁾, little-endian IEEE 754, no header.
[[nodiscard]] std::string replay_inputs_binary(const std::vector<ReplayRow>& rows);

}  // namespace ehs::io
