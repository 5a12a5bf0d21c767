#pragma once
/// \file A result table's cells (sweep.csv's rows): what a command computes once, and what
/// the CSV writer and the Python module's dict each convert, so that no result crosses a
/// front-end as CSV text.

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace ehs::io {

/// One cell: empty (a metric the run does not have), a number, a count, or a text.
using TableCell = std::variant<std::monostate, double, std::uint64_t, std::string>;

/// A row of cells.
using TableRow = std::vector<TableCell>;

/// A text field of a CSV line: as it is, or quoted (its quotes doubled) when it holds a comma,
/// a quote or a newline.
[[nodiscard]] std::string csv_field(const std::string& text);

/// The row as a line of CSV, with its newline: a number in its shortest round-trip text ("nan"
/// for NaN), a count in decimal, a text by csv_field, an empty cell as nothing.
[[nodiscard]] std::string csv_line(const TableRow& row);

/// The cells of one line of a CSV file without quoted fields, split at each comma (a trailing
/// comma gives a last empty cell).
[[nodiscard]] std::vector<std::string> split_csv_line(const std::string& line);

/// The header line of `names`, with its newline.
[[nodiscard]] std::string csv_header(const std::vector<std::string>& names);

}  // namespace ehs::io
