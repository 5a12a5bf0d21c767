#include "ehs/io/table.hpp"

#include <sstream>

#include <fmt/format.h>

namespace ehs::io {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string q = "\"";
  for (const char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_line(const TableRow& row) {
  std::string line;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i > 0) line += ',';
    const TableCell& c = row[i];
    if (const auto* d = std::get_if<double>(&c)) {
      line += fmt::format("{}", *d);
    } else if (const auto* n = std::get_if<std::uint64_t>(&c)) {
      line += fmt::format("{}", *n);
    } else if (const auto* s = std::get_if<std::string>(&c)) {
      line += csv_field(*s);
    }
  }
  return line + "\n";
}

std::string csv_header(const std::vector<std::string>& names) {
  std::string line;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) line += ',';
    line += csv_field(names[i]);
  }
  return line + "\n";
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace ehs::io
