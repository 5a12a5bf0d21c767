#pragma once
/// \file A log measured on a rig (or written by `ehsctl run` or `ehsctl excite --log`): a
/// header row, then rows of t [s], u_sat [m] (the spool position the valve got), y [m], and
/// optionally p_L [Pa] and y_dot [m/s], SI units. Read with every check identification needs,
/// each failure naming the file, the line, the column, the value and what is allowed.

#include <array>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/core/model/valve.hpp"
#include "ehs/core/validation.hpp"

namespace ehs::fit {

/// The fewest rows a log may hold: below it, five parameters and their spread cannot be told apart.
inline constexpr std::size_t kMinLogRows = 100;

/// A unit a log's column may be in: its name and the factor to SI. u_sat's "%" is a percent
/// of the spool limit on its side (valve.spool_upper_m above 0, −valve.spool_lower_m below).
struct LogUnit {
  std::string_view name;
  double to_si = 1.0;
  [[nodiscard]] bool percent_of_spool() const noexcept { return name == "%"; }
};

/// identify's mapping of a log's columns, as each front-end spells it.
inline constexpr Argument kColumnsArgument{"columns", "--columns"};

/// The signals a log may hold, in LogColumns' order:
///  - t [s], y [m]: required;
///  - the spool, one of: x_v [m] (a measured spool position, as a servo-valve's
///    spool-position output gives it), u_sat [m] (the spool position the valve got) or u [m]
///    (the command, saturated at the spool limits); the first present, in that order, is the
///    fit's input: a measured spool is what the flow sees, past any valve dynamics;
///  - p_L [Pa], or p_A and p_B [Pa] (the chamber pressures; p_L = p_A − p_B where p_L is not
///    logged), y_dot [m/s]: optional.
inline constexpr std::array<const char*, 9> kLogSignals{"t", "u_sat", "y", "p_L", "y_dot", "u", "p_A", "p_B", "x_v"};
/// Each signal's index in kLogSignals and LogColumns::units.
enum LogSignal : std::size_t { kT, kUSat, kY, kPL, kYDot, kU, kPA, kPB, kXv };

/// The header names of the log's signals and their units. `--columns t=time,y=pos_mm:mm`
/// renames some and says their units; `y=:mm` keeps the name.
struct LogColumns {
  std::string t = "t";
  std::string u_sat = "u_sat";
  std::string y = "y";
  std::string p_L = "p_L";
  std::string y_dot = "y_dot";
  std::string u = "u";
  std::string p_A = "p_A";
  std::string p_B = "p_B";
  std::string x_v = "x_v";
  /// The unit of each signal, in kLogSignals' order; SI unless given.
  std::array<LogUnit, 9> units{{{"s", 1.0}, {"m", 1.0}, {"m", 1.0}, {"Pa", 1.0}, {"m/s", 1.0}, {"m", 1.0},
                                {"Pa", 1.0}, {"Pa", 1.0}, {"m", 1.0}}};

  /// The header name of each signal, in kLogSignals' order.
  [[nodiscard]] std::array<const std::string*, 9> names() const noexcept {
    return {&t, &u_sat, &y, &p_L, &y_dot, &u, &p_A, &p_B, &x_v};
  }
  /// Applies "SIGNAL=NAME[:UNIT],..." (the signals of kLogSignals). Throws an ArgumentError
  /// (kColumnsArgument) naming the item and what is allowed (the signals, a signal's units).
  void apply(std::string_view mapping);
  /// The mapping as apply() takes it, for summary.json: "t=t:s,u_sat=u_sat:m,...".
  [[nodiscard]] std::string text() const;
};

/// The units a signal's column may be in (a name of kLogSignals): t in s, ms, us; u_sat, u and
/// x_v in m, mm, um or % (a percent of the spool limit on its side); y in m, mm, um; p_L, p_A,
/// p_B in Pa, kPa, MPa, bar, psi; y_dot in m/s, mm/s.
[[nodiscard]] std::vector<LogUnit> log_units(std::string_view signal);

/// How far a measured spool position x_v may lie beyond the spool limits before the log is
/// refused, as a fraction of the limits' span (sensor noise and offset); within it, x_v is
/// clamped to the limits to give u_sat.
inline constexpr double kSpoolSensorTolerance = 0.05;

/// How far below 0 (gauge: a vacuum) a chamber pressure may be logged [Pa]: 1 bar.
inline constexpr double kChamberPressureSlack_pa = 1e5;

/// The signals of a log, one entry per row.
struct MeasuredLog {
  std::string file;                 ///< As named in messages
  std::vector<double> t_s;          ///< strictly increasing [s]
  std::vector<double> u_sat_m;      ///< the spool position the valve got [m] (logged, or from x_v or u)
  std::vector<double> y_m;          ///< measured position [m]
  std::vector<double> p_L_pa;       ///< measured load pressure [Pa] (logged, or p_A − p_B); empty when neither
  std::vector<double> y_dot_m_s;    ///< measured velocity [m/s]; empty when not logged
  std::vector<double> u_m;          ///< the command [m]; empty when not logged
  std::vector<double> p_A_pa;       ///< chamber pressures [Pa]; each empty when not logged
  std::vector<double> p_B_pa;
  std::vector<double> x_v_m;        ///< measured spool position [m]; empty when not logged
  /// The command the drive gives the spool, saturated: the logged u_sat, or sat(u) [m]; empty
  /// when only x_v is logged. A spool with dynamics is driven by it (x_v is then its output).
  std::vector<double> command_m;
  LogSignal command_from = kUSat;   ///< the signal command_m is: kUSat or kU (saturated)
  std::vector<std::size_t> lines;   ///< the 1-based line of each row in the file
  LogColumns columns;               ///< the names and units it was read with
  LogSignal spool_from = kUSat;     ///< the signal u_sat is: kXv, kUSat or kU (saturated)
  bool p_L_from_chambers = false;   ///< p_L is p_A − p_B

  [[nodiscard]] std::size_t rows() const noexcept { return t_s.size(); }
  [[nodiscard]] bool has_p_L() const noexcept { return !p_L_pa.empty(); }
  [[nodiscard]] bool has_y_dot() const noexcept { return !y_dot_m_s.empty(); }
  [[nodiscard]] bool has_chambers() const noexcept { return !p_A_pa.empty() && !p_B_pa.empty(); }
  [[nodiscard]] bool has_x_v() const noexcept { return !x_v_m.empty(); }
  /// The header name of the column u_sat was read from.
  [[nodiscard]] const std::string& spool_column() const noexcept { return *columns.names()[spool_from]; }
};

/// A log that cannot be used: the file, the 1-based line and column (0 when the problem is
/// the whole file) and what is wrong.
class LogError : public SpelledError {
 public:
  /// "file:line:column: text" (or "file: text" for line 0); a hint in `text` names --columns or
  /// columns= as the front-end that shows it spells it (SpelledError).
  LogError(std::string file, std::size_t line, std::size_t column, const SpelledText& text);
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  [[nodiscard]] std::size_t column() const noexcept { return column_; }

 private:
  std::size_t line_;
  std::size_t column_;
};

/// Parses CSV text: comma-separated, '\n' or "\r\n" line ends, a UTF-8 byte-order mark
/// before the header ignored, blank lines and lines starting with '#' skipped. The first other
/// line is the header. Each cell is converted to SI by its column's unit. A row must have as many cells as
/// the header; the cells of the signals used must be finite decimal numbers; t must strictly
/// increase; u_sat must lie within `spool`, x_v within it give or take kSpoolSensorTolerance;
/// at least kMinLogRows rows. u_sat is then the first of x_v (clamped to `spool`), u_sat and
/// u (saturated) that the header names, and p_L is p_A − p_B where only the chambers are
/// logged. `source` names the text in messages. Throws LogError at the first problem.
[[nodiscard]] MeasuredLog parse_log(std::string_view text, const std::string& source, const LogColumns& columns,
                                    const SpoolLimits& spool);

/// Reads and parses a file (parse_log); an unreadable file is a LogError too.
[[nodiscard]] MeasuredLog read_log(const std::filesystem::path& file, const LogColumns& columns,
                                   const SpoolLimits& spool);

/// The checks of a log against the plant it is to identify, each a LogError naming the line
/// and, where the numbers fit one, the likely unit slip ("y looks like millimetres: --columns
/// y=NAME:mm"):
///  - rows closer than 1e-7 s apart (a log's t is in seconds);
///  - y outside the stroke [−10 %, 110 %] of plant.stroke_m;
///  - |p_L| above 1.1 p_s (10 % above the supply for sensor noise and pressure peaks), and
///    p_A or p_B outside [−1 bar, 1.1 p_s] (a chamber holds no more than the supply, and no
///    less than a vacuum: gauge pressures);
///  - |ẏ| above 100 m/s;
///  - u_sat or y the same at every row (nothing excites the plant, or nothing is measured).
void check_log_against_plant(const MeasuredLog& log, double stroke_m, double supply_pressure_pa);

/// ẏ at row i: the logged y_dot, or else the slope of y by a least-squares line over ±5 rows.
[[nodiscard]] double y_slope_at(const MeasuredLog& log, std::size_t i);

/// The value `columns` would take ("t=time:ms"), as a message suggests it to each front-end.
[[nodiscard]] ArgumentValue columns_value(const std::string& value);

/// Empty unless t's rows are so far apart (a median step of 0.1 s or more, read in seconds) that
/// t looks like milliseconds; then the hint, for a message.
[[nodiscard]] SpelledText time_unit_hint(const MeasuredLog& log);

}  // namespace ehs::fit
