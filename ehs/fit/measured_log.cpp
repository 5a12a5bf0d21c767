#include "ehs/fit/measured_log.hpp"

#include <algorithm>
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

constexpr const auto& kSignals = kLogSignals;

// "t, u_sat, y, p_L, y_dot, u, p_A, p_B, x_v", for messages.
std::string signal_list() {
  std::string out;
  for (const char* s : kSignals) out.append(out.empty() ? "" : ", ").append(s);
  return out;
}

std::vector<LogUnit> log_units(std::string_view signal) {
  if (signal == "t") return {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"µs", 1e-6}};
  if (signal == "u_sat" || signal == "u" || signal == "x_v") {
    return {{"m", 1.0}, {"mm", 1e-3}, {"um", 1e-6}, {"µm", 1e-6}, {"%", 1.0}};
  }
  if (signal == "y") return {{"m", 1.0}, {"mm", 1e-3}, {"um", 1e-6}, {"µm", 1e-6}};
  if (signal == "p_L" || signal == "p_A" || signal == "p_B") {
    return {{"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"bar", 1e5}, {"psi", 6894.757293168361}};
  }
  if (signal == "y_dot") return {{"m/s", 1.0}, {"mm/s", 1e-3}};
  return {};
}

void LogColumns::apply(std::string_view mapping) {
  std::array<std::string*, 9> names{&t, &u_sat, &y, &p_L, &y_dot, &u, &p_A, &p_B, &x_v};
  std::size_t start = 0;
  while (start <= mapping.size()) {
    const std::size_t comma = mapping.find(',', start);
    const std::string_view item =
        trimmed(mapping.substr(start, comma == std::string_view::npos ? mapping.npos : comma - start));
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos || trimmed(item.substr(eq + 1)).empty()) {
      throw ArgumentError(kColumnsArgument, fmt::format("\"{}\"", shown(item)),
                          "must be SIGNAL=NAME or SIGNAL=NAME:UNIT (e.g. t=time, y=pos:mm); the signals are " +
                              signal_list());
    }
    const std::string_view signal = trimmed(item.substr(0, eq));
    std::string_view name = trimmed(item.substr(eq + 1));
    std::size_t s = 0;
    while (s < kSignals.size() && signal != kSignals[s]) ++s;
    if (s == kSignals.size()) {
      throw ArgumentError(kColumnsArgument, fmt::format("\"{}\"", shown(item)),
                          fmt::format("\"{}\" is not a signal of a log; the signals are {}", shown(signal),
                                      signal_list()));
    }
    if (const std::size_t colon = name.rfind(':'); colon != std::string_view::npos) {
      const std::string_view unit = trimmed(name.substr(colon + 1));
      const auto allowed = log_units(signal);
      const auto it = std::find_if(allowed.begin(), allowed.end(), [&](const LogUnit& lu) { return lu.name == unit; });
      if (it == allowed.end()) {
        std::string list;
        for (const auto& lu : allowed) list.append(list.empty() ? "" : ", ").append(lu.name);
        throw ArgumentError(kColumnsArgument, fmt::format("\"{}\"", shown(item)),
                            fmt::format("\"{}\" is not a unit of {}; allowed: {}", shown(unit), signal, list));
      }
      units[s] = *it;
      name = trimmed(name.substr(0, colon));
    }
    if (!name.empty()) *names[s] = std::string(name);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

std::string LogColumns::text() const {
  const auto names = this->names();
  std::string out;
  for (std::size_t s = 0; s < names.size(); ++s) {
    out.append(out.empty() ? "" : ",").append(kSignals[s]).append("=").append(*names[s]).append(":");
    out.append(units[s].name);
  }
  return out;
}

LogError::LogError(std::string file, std::size_t line, std::size_t column, const SpelledText& text)
    : SpelledError(SpelledText(line == 0 ? fmt::format("{}: ", file) : fmt::format("{}:{}:{}: ", file, line, column))
                       .append(text)),
      line_(line),
      column_(column) {}

ArgumentValue columns_value(const std::string& value) { return {kColumnsArgument, value, '"' + value + '"'}; }

MeasuredLog parse_log(std::string_view text, const std::string& source, const LogColumns& columns,
                      const SpoolLimits& spool) {
  MeasuredLog log;
  log.file = source;
  log.columns = columns;
  // The signals in kLogSignals' order: t, y and a spool signal required, the others optional.
  const auto names = columns.names();
  const auto& signal = kSignals;
  std::array<std::optional<std::size_t>, kSignals.size()> index{};  // each signal's cell index
  std::size_t header_cells = 0;
  std::size_t header_line = 0;
  std::size_t line_no = 0;
  std::size_t last_line = 0;
  std::array<std::vector<double>*, kSignals.size()> dest{&log.t_s,  &log.u_sat_m, &log.y_m,    &log.p_L_pa, &log.y_dot_m_s,
                                                         &log.u_m,  &log.p_A_pa,   &log.p_B_pa, &log.x_v_m};
  const double spool_slack = kSpoolSensorTolerance * (spool.upper_m - spool.lower_m);

  // A byte-order mark before the header (spreadsheets write one) is not part of its first name.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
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
      if (!index[kUSat] && !index[kXv] && !index[kU]) {
        throw LogError(source, line_no, 1,
                       SpelledText(fmt::format("the header has no spool signal: no column \"{}\" (u_sat, the spool "
                                               "position the valve got), \"{}\" (x_v, a measured spool position) or "
                                               "\"{}\" (u, the command); the header has: {}; name one with ",
                                               columns.u_sat, columns.x_v, columns.u, have))
                           .append(columns_value("u_sat=NAME")));
      }
      log.spool_from = index[kXv] ? kXv : (index[kUSat] ? kUSat : kU);
      for (const std::size_t s : {kT, kY}) {
        if (!index[s]) {
          throw LogError(source, line_no, 1,
                         SpelledText(fmt::format("the header has no column \"{}\" ({}; the header has: {}); name it "
                                                 "with ",
                                                 *names[s], signal[s], have))
                             .append(columns_value(fmt::format("{}=NAME", signal[s]))));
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
      const LogUnit& unit = columns.units[s];
      const double si = unit.percent_of_spool() ? *v / 100.0 * (*v >= 0.0 ? spool.upper_m : -spool.lower_m)
                                                : *v * unit.to_si;
      const std::string as_read =
          unit.to_si == 1.0 && !unit.percent_of_spool() ? std::string() : fmt::format(" {} (= {} SI)", unit.name, si);
      if (s == 0 && !log.t_s.empty() && !(si > log.t_s.back())) {
        throw LogError(source, line_no, cell.column,
                       fmt::format("{} = {}{} is not after the previous row's {} = {} (line {}); t must strictly "
                                   "increase",
                                   *names[s], shown(cell.text), as_read, *names[s], log.t_s.back(), last_line));
      }
      if (s == kXv && (si < spool.lower_m - spool_slack || si > spool.upper_m + spool_slack)) {
        throw LogError(source, line_no, cell.column,
                       fmt::format("{} = {}{} m lies beyond the scenario's spool limits [{}, {}] m "
                                   "(valve.spool_lower_m, valve.spool_upper_m) by more than {:.0f} % of their span; "
                                   "x_v is the spool's measured position, and the sleeve stops it there",
                                   *names[s], shown(cell.text), as_read, spool.lower_m, spool.upper_m,
                                   100.0 * kSpoolSensorTolerance));
      }
      if (s == kUSat && (si < spool.lower_m || si > spool.upper_m)) {
        throw LogError(source, line_no, cell.column,
                       fmt::format("{} = {}{} m lies beyond the scenario's spool limits [{}, {}] m "
                                   "(valve.spool_lower_m, valve.spool_upper_m); u_sat is the spool position the "
                                   "valve got, so it cannot",
                                   *names[s], shown(cell.text), as_read.empty() ? "" : as_read, spool.lower_m,
                                   spool.upper_m));
      }
      dest[s]->push_back(si);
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
  // The command, saturated (eq. 2): the logged u_sat, or sat(u).
  if (!log.u_sat_m.empty()) {
    log.command_m = log.u_sat_m;
  } else if (!log.u_m.empty()) {
    log.command_from = kU;
    log.command_m.resize(log.u_m.size());
    for (std::size_t i = 0; i < log.u_m.size(); ++i) log.command_m[i] = ehs::sat(log.u_m[i], spool);
  }
  // The spool the plant got: a measured x_v within the sleeve, or the command saturated (eq. 2).
  if (log.spool_from != kUSat) {
    const std::vector<double>& from = log.spool_from == kXv ? log.x_v_m : log.u_m;
    log.u_sat_m.resize(from.size());
    for (std::size_t i = 0; i < from.size(); ++i) log.u_sat_m[i] = ehs::sat(from[i], spool);
  }
  if (!log.has_p_L() && !log.p_A_pa.empty() && !log.p_B_pa.empty()) {
    log.p_L_from_chambers = true;
    log.p_L_pa.resize(log.rows());
    for (std::size_t i = 0; i < log.rows(); ++i) log.p_L_pa[i] = log.p_A_pa[i] - log.p_B_pa[i];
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

namespace {

double median_step(const std::vector<double>& t) {
  std::vector<double> d;
  d.reserve(t.size());
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return 0.0;
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

// A unit the values may have been logged in by mistake.
struct Slip {
  const char* unit;   // as --columns names it
  double to_si;
  const char* words;  // "millimetres"
};

// "; y looks like millimetres: --columns y=NAME:mm" when every value of `x` (read as SI) would
// lie in [lo, hi] in one of the units `slips` and still vary by `min_span` there (an offset
// read in a smaller unit fits too, but is left with next to no motion); "" otherwise, or when
// the column has a unit.
SpelledText unit_hint(const MeasuredLog& log, std::size_t signal, const std::string& name, const std::vector<double>& x,
                      double lo, double hi, double min_span, std::initializer_list<Slip> slips) {
  if (log.columns.units[signal].to_si != 1.0 || log.columns.units[signal].percent_of_spool()) return {};
  const auto [mn, mx] = std::minmax_element(x.begin(), x.end());
  for (const Slip& slip : slips) {
    if (*mn * slip.to_si >= lo && *mx * slip.to_si <= hi && (*mx - *mn) * slip.to_si >= min_span) {
      return SpelledText(fmt::format("; {} looks like {}: ", kSignals[signal], slip.words))
          .append(columns_value(fmt::format("{}={}:{}", kSignals[signal], name, slip.unit)));
    }
  }
  return {};
}

}  // namespace

void check_log_against_plant(const MeasuredLog& log, double stroke_m, double supply_pressure_pa) {
  if (log.rows() < 2) return;
  const std::string& file = log.file;
  const double dt = median_step(log.t_s);
  if (dt < 1e-7) {
    throw LogError(file, 0, 0,
                   SpelledText(fmt::format("its rows are {:.3g} s apart (the median step of {}): a rig's log is "
                                           "sampled at 10 MHz at most, so t is not in seconds; give it in s, ms or us (",
                                           dt, log.columns.t))
                       .append(columns_value("t=NAME:ms"))
                       .append(")"));
  }
  const auto first_outside = [&](const std::vector<double>& x, double lo, double hi) -> std::size_t {
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!(x[i] >= lo && x[i] <= hi)) return i;
    }
    return x.size();
  };
  const double y_lo = -0.1 * stroke_m;
  const double y_hi = 1.1 * stroke_m;
  if (const std::size_t i = first_outside(log.y_m, y_lo, y_hi); i < log.rows()) {
    throw LogError(file, log.lines[i], 1,
                   SpelledText(fmt::format("{} = {:.6g} m lies outside the stroke [0, {}] m (plant.stroke_m, give or "
                                           "take 10 %): y is the piston's position from its retracted end (remove a "
                                           "sensor's offset)",
                                           log.columns.y, log.y_m[i], stroke_m))
                       .append(unit_hint(log, 2, log.columns.y, log.y_m, y_lo, y_hi, 1e-6,
                                         {{"mm", 1e-3, "millimetres"}, {"um", 1e-6, "micrometres"}})));
  }
  const double p_max = 1.1 * supply_pressure_pa;
  if (log.has_p_L()) {
    if (const std::size_t i = first_outside(log.p_L_pa, -p_max, p_max); i < log.rows()) {
      throw LogError(file, log.lines[i], 1,
                     fmt::format("{} = {:.6g} Pa is beyond the supply pressure p_s = {} Pa (plant.supply_pressure_pa, "
                                 "give or take 10 %): p_L = p_A − p_B lies within ±p_s; if the rig's supply is "
                                 "higher, set it in the prior",
                                 log.p_L_from_chambers ? log.columns.p_A + " − " + log.columns.p_B : log.columns.p_L,
                                 log.p_L_pa[i], supply_pressure_pa));
    }
  }
  for (const std::size_t s : {kPA, kPB}) {
    const std::vector<double>& p = s == kPA ? log.p_A_pa : log.p_B_pa;
    if (const std::size_t i = first_outside(p, -kChamberPressureSlack_pa, p_max); i < p.size()) {
      throw LogError(file, log.lines[i], 1,
                     fmt::format("{} = {:.6g} Pa lies outside [−1 bar, p_s + 10 %] = [-1e5, {:.6g}] Pa "
                                 "(plant.supply_pressure_pa = {} Pa): {} is a chamber's gauge pressure, which the "
                                 "supply bounds above and a vacuum below; if the rig's supply is higher, set it in "
                                 "the prior",
                                 *log.columns.names()[s], p[i], p_max, supply_pressure_pa, kSignals[s]));
    }
  }
  if (log.has_y_dot()) {
    if (const std::size_t i = first_outside(log.y_dot_m_s, -100.0, 100.0); i < log.rows()) {
      throw LogError(file, log.lines[i], 1,
                     SpelledText(fmt::format("{} = {:.6g} m/s: a hydraulic piston moves at 100 m/s at most",
                                             log.columns.y_dot, log.y_dot_m_s[i]))
                         .append(unit_hint(log, 4, log.columns.y_dot, log.y_dot_m_s, -100.0, 100.0, 0.0,
                                           {{"mm/s", 1e-3, "millimetres a second"}})));
    }
  }
  const auto constant = [](const std::vector<double>& x) {
    return std::all_of(x.begin(), x.end(), [&](double v) { return v == x.front(); });
  };
  if (constant(log.u_sat_m)) {
    throw LogError(file, 0, 0,
                   fmt::format("{} is {} m at every row: nothing excites the plant, so the log identifies nothing "
                               "(ehsctl excite writes an experiment)",
                               log.spool_column(), log.u_sat_m.front()));
  }
  if (constant(log.y_m)) {
    throw LogError(file, 0, 0,
                   fmt::format("{} is {} m at every row: the log measures no motion (is the position sensor's "
                               "column the right one?)",
                               log.columns.y, log.y_m.front()));
  }
}

SpelledText time_unit_hint(const MeasuredLog& log) {
  const double dt = median_step(log.t_s);
  if (!(dt >= 0.1) || log.columns.units[0].to_si != 1.0) return {};
  return SpelledText(fmt::format("; the rows are {:.4g} s apart, so {} looks like milliseconds: ", dt, log.columns.t))
      .append(columns_value(fmt::format("t={}:ms", log.columns.t)));
}

double y_slope_at(const MeasuredLog& log, std::size_t i) {
  if (log.has_y_dot()) return log.y_dot_m_s[i];
  const auto& t = log.t_s;
  const auto& y = log.y_m;
  const std::size_t a = i >= 5 ? i - 5 : 0;
  const std::size_t b = std::min(t.size() - 1, i + 5);
  double tm = 0.0, ym = 0.0;
  for (std::size_t k = a; k <= b; ++k) {
    tm += t[k];
    ym += y[k];
  }
  const double n = static_cast<double>(b - a + 1);
  tm /= n;
  ym /= n;
  double num = 0.0, den = 0.0;
  for (std::size_t k = a; k <= b; ++k) {
    num += (t[k] - tm) * (y[k] - ym);
    den += (t[k] - tm) * (t[k] - tm);
  }
  return den > 0.0 ? num / den : 0.0;
}

}  // namespace ehs::fit
