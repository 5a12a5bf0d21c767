#pragma once
/// \file The columns of a run's time series, once: name, unit, what it is, which plants have it
/// and its value in a Sample. timeseries.csv and .npy (their header and rows), `run --columns`,
/// the MAT-file, the Python module's arrays and the FMUs' outputs of the same name read this
/// table; a new column is one line here (tests/io/csv_writer_test.cpp fails when a
/// reader does not see it).
///
/// The first eleven are the output contract's (docs/design.md), in its order; the rest are
/// extras, a rig plant's after them (the paper's plant has none of those, so its file stays
/// as it was), and last the signals each law declares of its own (kSignals,
/// control/controller.hpp), which only its runs have: a law's signal is a column without a
/// line here. A new column goes after the others of its group, never between.

#include <array>
#include <cstddef>
#include <string_view>
#include <utility>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/sim/recorder.hpp"

namespace ehs {

/// Which plants a column belongs to.
enum class ColumnGroup {
  every_plant,  ///< every run
  spool,        ///< a plant with valve dynamics (its metering spool x_v)
  chambers,     ///< a two-chamber cylinder (p_A, p_B)
  law,          ///< one controller's own signals (TimeseriesColumn::law says which)
};

struct TimeseriesColumn {
  std::string_view name;         ///< the CSV's header, the array's name, the FMU's variable
  std::string_view unit;         ///< SI; "" for a number without one
  std::string_view description;  ///< with the paper's equation where it has one
  ColumnGroup group = ColumnGroup::every_plant;
  double (*value)(const Sample&) noexcept = nullptr;
  std::size_t law = 0;           ///< group law: the controller's index in the registry
  std::size_t signal = 0;        ///< group law: its index in the law's kSignals (ControlSignals::own)
};

namespace detail {
// clang-format off
inline constexpr std::array kFixedColumns{
    TimeseriesColumn{"t", "s", "Time", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.t_s; }},
    TimeseriesColumn{"y", "m", "Piston position y", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.x.y_m; }},
    TimeseriesColumn{"y_d", "m", "Reference position y_d", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.ref.y_m; }},
    TimeseriesColumn{"e", "m", "Tracking error e = y_d - y, eq. (11)", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.signals.e_m; }},
    TimeseriesColumn{"u", "m", "Commanded spool position u, before saturation", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.signals.u_m; }},
    TimeseriesColumn{"u_sat", "m", "Spool position the valve gets, sat(u), eq. (5)", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.u_sat_m; }},
    TimeseriesColumn{"p_L", "Pa", "Load pressure p_L", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.x.p_L_pa; }},
    TimeseriesColumn{"p_Ld", "Pa", "Virtual control p_Ld, eq. (18)", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.signals.p_Ld_pa; }},
    TimeseriesColumn{"z", "Pa", "Backstepping error z = p_L - p_Ld, eq. (16)", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.signals.z_pa; }},
    TimeseriesColumn{"r", "m/s", "Filtered error r = de/dt + k_e e, eq. (12)", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.signals.r_m_s; }},
    TimeseriesColumn{"w_hat", "m·√Pa", "NN weight estimate, eq. (26)", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.signals.w_hat; }},
    TimeseriesColumn{"y_dot", "m/s", "Piston velocity dy/dt", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.x.v_m_s; }},
    TimeseriesColumn{"sigma", "", "NN activation sigma(z), eq. (23)", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.signals.sigma; }},
    TimeseriesColumn{"delta_hat", "m·√Pa", "NN compensation, eq. (26)", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.signals.delta_hat; }},
    TimeseriesColumn{"theta_z0", "√Pa", "theta_z0 used to form u, eq. (3)", ColumnGroup::every_plant,
                     [](const Sample& s) noexcept { return s.signals.theta_z0; }},
    TimeseriesColumn{"x_v", "m", "Metering spool position x_v (valve dynamics)", ColumnGroup::spool,
                     [](const Sample& s) noexcept { return s.rig.x_v_m; }},
    TimeseriesColumn{"p_A", "Pa", "Chamber A pressure (two chambers)", ColumnGroup::chambers,
                     [](const Sample& s) noexcept { return s.rig.p_A_pa; }},
    TimeseriesColumn{"p_B", "Pa", "Chamber B pressure (two chambers)", ColumnGroup::chambers,
                     [](const Sample& s) noexcept { return s.rig.p_B_pa; }},
};
// clang-format on

template <std::size_t K>
[[nodiscard]] double own_signal(const Sample& s) noexcept {
  return s.signals.own[K];
}
inline constexpr auto kOwnSignalGetters = []<std::size_t... K>(std::index_sequence<K...>) {
  return std::array<double (*)(const Sample&) noexcept, sizeof...(K)>{&own_signal<K>...};
}(std::make_index_sequence<kMaxLawSignals>{});

constexpr std::size_t count_law_columns() noexcept {
  std::size_t n = 0;
  for (const ControllerInfo& c : kControllerInfos) n += c.signals.size();
  return n;
}

// The fixed columns, then each law's signals in registry order.
constexpr auto all_columns() {
  std::array<TimeseriesColumn, kFixedColumns.size() + count_law_columns()> out{};
  std::size_t n = 0;
  for (const TimeseriesColumn& c : kFixedColumns) out[n++] = c;
  for (std::size_t law = 0; law < kControllerInfos.size(); ++law) {
    const auto& signals = kControllerInfos[law].signals;
    for (std::size_t k = 0; k < signals.size(); ++k) {
      out[n++] = {signals[k].name, signals[k].unit, signals[k].description, ColumnGroup::law, kOwnSignalGetters[k],
                  law, k};
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (out[i].name == out[j].name) throw "a column's name (a law's signal's too) is unique";
    }
  }
  return out;
}
}  // namespace detail

/// Every column, in the order a file has them.
inline constexpr auto kTimeseriesColumns = detail::all_columns();

inline constexpr std::size_t kNumTimeseriesColumns = kTimeseriesColumns.size();

/// The number of the output contract's columns, which come first.
inline constexpr std::size_t kContractColumns = 11;

/// The index of the column `name` in kTimeseriesColumns; kNumTimeseriesColumns when none.
[[nodiscard]] constexpr std::size_t timeseries_column_index(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kNumTimeseriesColumns; ++i) {
    if (kTimeseriesColumns[i].name == name) return i;
  }
  return kNumTimeseriesColumns;
}

/// gnuplot's (1-based) column of `name` in a file of every column a run writes: the columns
/// of every plant come first, so their numbers are the same for every plant.
[[nodiscard]] constexpr int gnuplot_column(std::string_view name) noexcept {
  return static_cast<int>(timeseries_column_index(name)) + 1;
}

/// Which groups a run writes: its plant's, and its law's signals.
struct ColumnGroups {
  bool spool = false;
  bool chambers = false;
  std::size_t law = kNoLaw;  ///< the run's controller's index in the registry
  static constexpr std::size_t kNoLaw = static_cast<std::size_t>(-1);
  [[nodiscard]] constexpr bool has(const TimeseriesColumn& c) const noexcept {
    switch (c.group) {
      case ColumnGroup::every_plant: return true;
      case ColumnGroup::spool: return spool;
      case ColumnGroup::chambers: return chambers;
      case ColumnGroup::law: return c.law == law;
    }
    return false;
  }
};

namespace detail {
// A getter as a template argument: a call the compiler sees through and inlines. Read through
// the table's pointer at run time, each column was an indirect call (g++ 12 -O2): 28 more
// instructions a row of the CSV writer under callgrind.
template <double (*Get)(const Sample&) noexcept>
[[nodiscard]] inline double column_value(const Sample& s) noexcept {
  return Get(s);
}
}  // namespace detail

/// The columns that are not a law's own signals, which come first in kTimeseriesColumns.
inline constexpr std::size_t kNumFixedColumns = detail::kFixedColumns.size();
/// The values a row is made of: the fixed columns', then ControlSignals::own (a law's signal
/// k, whichever the law).
inline constexpr std::size_t kNumRowValues = kNumFixedColumns + kMaxLawSignals;

/// Where the value of column i of kTimeseriesColumns sits in timeseries_values().
[[nodiscard]] constexpr std::size_t row_value_index(std::size_t column) noexcept {
  return kTimeseriesColumns[column].group == ColumnGroup::law ? kNumFixedColumns + kTimeseriesColumns[column].signal
                                                               : column;
}

/// The values of a row for `s` (row_value_index says whose is where), as fast as writing the
/// fields out by hand: the laws' signals are read once, not once per law.
[[nodiscard]] inline std::array<double, kNumRowValues> timeseries_values(const Sample& s) noexcept {
  std::array<double, kNumRowValues> v = [&]<std::size_t... I>(std::index_sequence<I...>) {
    return std::array<double, kNumRowValues>{detail::column_value<kTimeseriesColumns[I].value>(s)...};
  }(std::make_index_sequence<kNumFixedColumns>{});
  for (std::size_t k = 0; k < kMaxLawSignals; ++k) v[kNumFixedColumns + k] = s.signals.own[k];
  return v;
}

}  // namespace ehs
