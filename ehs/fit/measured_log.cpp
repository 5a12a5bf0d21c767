#include "ehs/fit/measured_log.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

namespace ehs::fit {

namespace {

// A log larger than this is refused before it is read: 100 million rows of five numbers.
constexpr std::uintmax_t kMaxLogBytes = std::uintmax_t{8} << 30;

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A cell for a message: at most 40 characters.
std::string shown(std::string_view cell) {
  std::string out(cell.substr(0, 40));
  if (cell.size() > 40) out.append("...");
  return out;
}

struct Cell {
  std::string_view text;
  std::size_t column = 1;  // 1-based character column of its first character
};

std::vector<Cell> split(std::string_view line) {
  std::vector<Cell> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    const std::string_view raw = line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
    std::size_t lead = 0;
    while (lead < raw.size() && (raw[lead] == ' ' || raw[lead] == '\t')) ++lead;
    cells.push_back({trimmed(raw), start + lead + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::optional<double> number(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double v = 0.0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size() || text.empty()) return std::nullopt;
  return v;
}

}  // namespace

void LogColumns::apply(std::string_view mapping) {
  std::size_t start = 0;
  while (start <= mapping.size()) {
    const std::size_t comma = mapping.find(',', start);
    const std::string_view item =
        trimmed(mapping.substr(start, comma == std::string_view::npos ? mapping.npos : comma - start));
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos || trimmed(item.substr(eq + 1)).empty()) {
      throw std::invalid_argument(fmt::format("--columns item \"{}\" must be SIGNAL=NAME (e.g. t=time); the "
                                              "signals are t, u_sat, y, p_L, y_dot",
                                              shown(item)));
    }
    const std::string_view signal = trimmed(item.substr(0, eq));
    const std::string name(trimmed(item.substr(eq + 1)));
    if (signal == "t") t = name;
    else if (signal == "u_sat") u_sat = name;
    else if (signal == "y") y = name;
    else if (signal == "p_L") p_L = name;
    else if (signal == "y_dot") y_dot = name;
    else {
      throw std::invalid_argument(fmt::format("--columns item \"{}\": \"{}\" is not a signal of a log; the "
                                              "signals are t, u_sat, y, p_L, y_dot",
                                              shown(item), shown(signal)));
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

LogError::LogError(std::string file, std::size_t line, std::size_t column, const std::string& text)
    : std::invalid_argument(line == 0 ? fmt::format("{}: {}", file, text)
                                      : fmt::format("{}:{}:{}: {}", file, line, column, text)),
      line_(line),
      column_(column) {}

MeasuredLog parse_log(std::string_view text, const std::string& source, const LogColumns& columns,
                      const SpoolLimits& spool) {
  MeasuredLog log;
  log.file = source;
  // The signals in a fixed order: t, u_sat, y (required), p_L, y_dot (optional).
  const std::array<const std::string*, 5> names{&columns.t, &columns.u_sat, &columns.y, &columns.p_L,
                                                &columns.y_dot};
  const std::array<const char*, 5> signal{"t", "u_sat", "y", "p_L", "y_dot"};
  std::array<std::optional<std::size_t>, 5> index{};  // each signal's cell index
  std::size_t header_cells = 0;
  std::size_t header_line = 0;
  std::size_t line_no = 0;
  std::size_t last_line = 0;
  std::array<std::vector<double>*, 5> dest{&log.t_s, &log.u_sat_m, &log.y_m, &log.p_L_pa, &log.y_dot_m_s};

  while (!text.empty()) {
    ++line_no;
    const std::size_t nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    if (line.ends_with('\r')) line.remove_suffix(1);
    for (std::size_t i = 0; i < line.size(); ++i) {
      const auto c = static_cast<unsigned char>(line[i]);
      if (c == 0 || (c < 0x20 && c != '\t')) {
        throw LogError(source, line_no, i + 1,
                       fmt::format("holds the control byte 0x{:02X}: a log is CSV text", static_cast<unsigned>(c)));
      }
    }
    const std::string_view content = trimmed(line);
    if (content.empty() || content.front() == '#') continue;
    const std::vector<Cell> cells = split(line);
    if (header_line == 0) {
      header_line = line_no;
      header_cells = cells.size();
      if (number(cells.front().text)) {
        throw LogError(source, line_no, cells.front().column,
                       fmt::format("the first line is data (\"{}\"), not a header; a log starts with a header "
                                   "row naming its columns, e.g. t,u_sat,y,p_L",
                                   shown(cells.front().text)));
      }
      for (std::size_t c = 0; c < cells.size(); ++c) {
        for (std::size_t s = 0; s < names.size(); ++s) {
          if (cells[c].text != *names[s]) continue;
          if (index[s]) {
            throw LogError(source, line_no, cells[c].column,
                           fmt::format("the header names \"{}\" twice (columns {} and {})", shown(cells[c].text),
                                       *index[s] + 1, c + 1));
          }
          index[s] = c;
        }
      }
      std::string have;
      for (const auto& cell : cells) have.append(have.empty() ? "" : ", ").append(shown(cell.text));
      for (std::size_t s = 0; s < 3; ++s) {
        if (!index[s]) {
          throw LogError(source, line_no, 1,
                         fmt::format("the header has no column \"{}\" ({}; the header has: {}); name it with "
                                     "--columns {}=NAME",
                                     *names[s], signal[s], have, signal[s]));
        }
      }
      continue;
    }
    if (cells.size() != header_cells) {
      const std::size_t col = cells.size() > header_cells ? cells[header_cells].column : line.size() + 1;
      throw LogError(source, line_no, col,
                     fmt::format("the row has {} cells, the header {}; every row needs one cell per column",
                                 cells.size(), header_cells));
    }
    for (std::size_t s = 0; s < names.size(); ++s) {
      if (!index[s]) continue;
      const Cell& cell = cells[*index[s]];
      const std::optional<double> v = number(cell.text);
      if (!v) {
        throw LogError(source, line_no, cell.column,
                       fmt::format("{} = \"{}\" (column {}) is not a number; cells are decimal numbers in SI units",
                                   *names[s], shown(cell.text), *index[s] + 1));
      }
      if (!std::isfinite(*v)) {
        throw LogError(source, line_no, cell.column,
                       fmt::format("{} = {} (column {}) must be a finite number", *names[s], shown(cell.text),
                                   *index[s] + 1));
      }
      if (s == 0 && !log.t_s.empty() && !(*v > log.t_s.back())) {
        throw LogError(source, line_no, cell.column,
                       fmt::format("{} = {} is not after the previous row's {} = {} (line {}); t must strictly "
                                   "increase",
                                   *names[s], shown(cell.text), *names[s], log.t_s.back(), last_line));
      }
      if (s == 1 && (*v < spool.lower_m || *v > spool.upper_m)) {
        throw LogError(source, line_no, cell.column,
                       fmt::format("{} = {} m lies beyond the scenario's spool limits [{}, {}] m "
                                   "(valve.spool_lower_m, valve.spool_upper_m); u_sat is the spool position the "
                                   "valve got, so it cannot",
                                   *names[s], shown(cell.text), spool.lower_m, spool.upper_m));
      }
      dest[s]->push_back(*v);
    }
    log.lines.push_back(line_no);
    last_line = line_no;
  }
  if (header_line == 0) {
    throw LogError(source, 0, 0, "holds no header and no rows; a log is a header row, then rows of t, u_sat, y");
  }
  if (log.rows() < kMinLogRows) {
    throw LogError(source, last_line == 0 ? header_line : last_line, 1,
                   fmt::format("holds {} rows of data; identification needs at least {}", log.rows(), kMinLogRows));
  }
  return log;
}

MeasuredLog read_log(const std::filesystem::path& file, const LogColumns& columns, const SpoolLimits& spool) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string name = file.string();
  if (fs::is_directory(file, ec)) throw LogError(name, 0, 0, "is a directory, not a log file");
  const auto size = fs::file_size(file, ec);
  if (ec) throw LogError(name, 0, 0, fmt::format("cannot be read: {}", ec.message()));
  if (size > kMaxLogBytes) throw LogError(name, 0, 0, fmt::format("is {} bytes; a log may hold at most 8 GiB", size));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw LogError(name, 0, 0, "cannot be opened for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_log(ss.str(), name, columns, spool);
}

}  // namespace ehs::fit
