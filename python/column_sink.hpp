#pragma once
/// \file A SampleSink that keeps the columns of timeseries.csv in memory, one std::vector per
/// column, for the Python module's numpy arrays: the columns of kTimeseriesColumns
/// (ehs/core/sim/timeseries_columns.hpp) that the run's plant has, in its order, the values
/// its getters give, as the CSV writer writes them; tests/python holds the two equal, value for
/// value.

#include <array>
#include <cstddef>
#include <string_view>
#include <utility>
#include <vector>

#include "ehs/core/sim/recorder.hpp"
#include "ehs/core/sim/timeseries_columns.hpp"
#include "ehs/io/csv_writer.hpp"

namespace ehs::bindings {

/// Appends every sample it is given (the recorder gives it the output-interval samples).
class ColumnSink {
 public:
  /// `rig`: the rig plant's columns to keep too (x_v; p_A, p_B), as timeseries.csv has them.
  ColumnSink(std::size_t expected_rows, io::RigColumns rig) : indices_(io::timeseries_column_indices(rig)) {
    for (const std::size_t i : indices_) columns_[i].reserve(expected_rows);
  }

  void operator()(const Sample& s) {
    const auto row = timeseries_values(s);
    for (const std::size_t i : indices_) columns_[i].push_back(row[row_value_index(i)]);
  }

  /// The run's columns by name, in timeseries.csv's order.
  [[nodiscard]] std::vector<std::pair<std::string_view, std::vector<double>*>> columns() {
    std::vector<std::pair<std::string_view, std::vector<double>*>> out;
    for (const std::size_t i : indices_) out.emplace_back(kTimeseriesColumns[i].name, &columns_[i]);
    return out;
  }

 private:
  std::vector<std::size_t> indices_;  ///< The run's columns, as indices into kTimeseriesColumns.
  std::array<std::vector<double>, kNumTimeseriesColumns> columns_;
};

}  // namespace ehs::bindings
