#pragma once
/// \file A log measured on a rig (or written by `ehsctl run` or `ehsctl excite --log`): a
/// header row, then rows of t [s], u_sat [m] (the spool position the valve got), y [m], and
/// optionally p_L [Pa] and y_dot [m/s], SI units. Read with every check identification needs,
/// each failure naming the file, the line, the column, the value and what is allowed.

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/core/model/valve.hpp"

namespace ehs::fit {

/// The fewest rows a log may hold: below it, five parameters and their spread cannot be told apart.
inline constexpr std::size_t kMinLogRows = 100;

/// The signals of a log, one entry per row.
struct MeasuredLog {
  std::string file;                 ///< As named in messages
  std::vector<double> t_s;          ///< strictly increasing [s]
  std::vector<double> u_sat_m;      ///< the spool position the valve got [m]
  std::vector<double> y_m;          ///< measured position [m]
  std::vector<double> p_L_pa;       ///< measured load pressure [Pa]; empty when not logged
  std::vector<double> y_dot_m_s;    ///< measured velocity [m/s]; empty when not logged
  std::vector<std::size_t> lines;   ///< the 1-based line of each row in the file

  [[nodiscard]] std::size_t rows() const noexcept { return t_s.size(); }
  [[nodiscard]] bool has_p_L() const noexcept { return !p_L_pa.empty(); }
  [[nodiscard]] bool has_y_dot() const noexcept { return !y_dot_m_s.empty(); }
};

/// The header names of the log's signals. `--columns t=time,y=pos_m` renames some.
struct LogColumns {
  std::string t = "t";
  std::string u_sat = "u_sat";
  std::string y = "y";
  std::string p_L = "p_L";
  std::string y_dot = "y_dot";

  /// Applies "signal=NAME,signal=NAME" (signals t, u_sat, y, p_L, y_dot). Throws
  /// std::invalid_argument naming the item and the signals allowed.
  void apply(std::string_view mapping);
};

/// A log that cannot be used: the file, the 1-based line and column (0 when the problem is
/// the whole file) and what is wrong.
class LogError : public std::invalid_argument {
 public:
  LogError(std::string file, std::size_t line, std::size_t column, const std::string& text);
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  [[nodiscard]] std::size_t column() const noexcept { return column_; }

 private:
  std::size_t line_;
  std::size_t column_;
};

/// Parses CSV text: comma-separated, '\n' or "\r\n" line ends, blank lines and lines starting
/// with '#' skipped. The first other line is the header. A row must have as many cells as
/// the header; the cells of the signals used must be finite decimal numbers; t must strictly
/// increase; u_sat must lie within `spool`; at least kMinLogRows rows. `source` names the
/// text in messages. Throws LogError at the first problem.
[[nodiscard]] MeasuredLog parse_log(std::string_view text, const std::string& source, const LogColumns& columns,
                                    const SpoolLimits& spool);

/// Reads and parses a file (parse_log); an unreadable file is a LogError too.
[[nodiscard]] MeasuredLog read_log(const std::filesystem::path& file, const LogColumns& columns,
                                   const SpoolLimits& spool);

}  // namespace ehs::fit
