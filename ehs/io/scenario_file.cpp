#include "ehs/io/scenario_file.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include <fmt/core.h>
#include <toml++/toml.h>

#include "ehs/core/validation.hpp"
#include "ehs/io/scenario_schema.hpp"

namespace ehs::io {

namespace {

constexpr std::uintmax_t kMaxFileBytes = 1u << 20;  // a scenario is a small text file

std::string join_lines(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const auto& d : diagnostics) {
    if (!out.empty()) out += '\n';
    out += d.message();
  }
  return out;
}

std::string kind_text(const FieldSpec& f) {
  switch (f.kind) {
    case ValueKind::number:
      return f.unit == "-" ? "must be a number" : fmt::format("must be a number in {}", f.unit);
    case ValueKind::boolean: return "must be true or false";
    case ValueKind::text: return "must be a string";
    case ValueKind::choice: {
      std::string s = "must be one of";
      for (std::size_t i = 0; i < f.choices.size(); ++i) {
        s += (i == 0 ? " \"" : ", \"");
        s.append(f.choices[i]).append("\"");
      }
      return s;
    }
    case ValueKind::windows: return "must be an array of [t0, t1] pairs in s, e.g. [[22.0, 23.0]]";
    case ValueKind::spread: return "must be a string such as \"uniform 20%\" or \"normal 5%\"";
    case ValueKind::numbers:
      return f.unit == "-" ? "must be an array of numbers, e.g. [1.0, 2.0]"
                           : fmt::format("must be an array of numbers in {}, e.g. [0.01, 0.02]", f.unit);
    case ValueKind::integer: return fmt::format("must be {}", f.allowed);
  }
  return "has the wrong type";
}

// A node's value as the user wrote it, for messages.
std::string node_text(const toml::node& n) {
  std::ostringstream os;
  if (n.is_table()) {
    os << "{...}";
  } else if (const auto* a = n.as_array()) {
    // Element by element: toml++'s own array formatter converts a negative log10 to an
    // unsigned for floats below 1 (undefined behaviour, found by fuzz_scenario).
    os << '[';
    for (std::size_t i = 0; i < a->size(); ++i) os << (i == 0 ? "" : ", ") << node_text(*a->get(i));
    os << ']';
  } else if (const auto* s = n.as_string()) {
    os << toml_text(FieldValue(std::string(s->get())));
  } else if (const auto* d = n.as_floating_point()) {
    os << check::format_value(d->get());
  } else {
    n.visit([&os](const auto& v) { os << v; });
  }
  std::string text = os.str();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

bool number_of(const toml::node* n, double& out) {
  if (n == nullptr) return false;
  if (const auto* d = n->as_floating_point()) {
    out = d->get();
    return true;
  }
  if (const auto* i = n->as_integer()) {
    out = static_cast<double>(i->get());
    return true;
  }
  return false;
}

// The node converted to the field's kind; false if it has the wrong type.
bool convert(const FieldSpec& f, const toml::node& n, FieldValue& out) {
  switch (f.kind) {
    case ValueKind::number: {
      double d = 0.0;
      if (!number_of(&n, d)) return false;
      out = d;
      return true;
    }
    case ValueKind::integer: {
      double d = 0.0;
      if (!number_of(&n, d) || !(d >= f.min_value && d <= f.max_value && d == std::floor(d))) return false;
      out = d;
      return true;
    }
    case ValueKind::boolean:
      if (const auto* b = n.as_boolean()) {
        out = b->get();
        return true;
      }
      return false;
    case ValueKind::text:
    case ValueKind::choice:
    case ValueKind::spread:
      if (const auto* s = n.as_string()) {
        out = std::string(s->get());
        return true;
      }
      return false;
    case ValueKind::windows: {
      const auto* arr = n.as_array();
      if (arr == nullptr) return false;
      std::vector<TimeWindow> windows;
      for (const auto& item : *arr) {
        const auto* pair = item.as_array();
        if (pair == nullptr || pair->size() != 2) return false;
        TimeWindow w;
        if (!number_of(pair->get(0), w.t0_s) || !number_of(pair->get(1), w.t1_s)) return false;
        windows.push_back(w);
      }
      out = std::move(windows);
      return true;
    }
    case ValueKind::numbers: {
      const auto* arr = n.as_array();
      if (arr == nullptr || arr->size() > 1024) return false;
      std::vector<double> values;
      for (const auto& item : *arr) {
        double d = 0.0;
        if (!number_of(&item, d)) return false;
        values.push_back(d);
      }
      out = std::move(values);
      return true;
    }
  }
  return false;
}

// toml++ 3.3.0 (Debian 12) reaches __builtin_unreachable() when it tests some non-ASCII code
// points for whitespace (U+00A1-U+0499, U+2C8E-U+3087, U+FB06-U+FEFE; marzer/tomlplusplus
// issues #190 and #295, fixed upstream after 3.3.0). It does so while scanning ahead over a
// value's characters, even past a quote that does not open a string, so the only safe place
// for such text is a comment, which toml++ skips without classifying. Keys and values of a
// scenario are ASCII anyway. Returns the 1-based line and column of the first non-ASCII byte
// outside a comment (strings are tracked only so that a '#' inside one is not taken for a
// comment), or {0, 0}.
std::pair<std::size_t, std::size_t> non_ascii_outside_comments(std::string_view t, std::uint32_t& code_point) {
  enum class In { code, comment, basic, literal, multi_basic, multi_literal } in = In::code;
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto c = static_cast<unsigned char>(t[i]);
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      if (in == In::comment || in == In::basic || in == In::literal) in = In::code;
      continue;
    }
    const bool triple = i + 2 < t.size() && t[i + 1] == t[i] && t[i + 2] == t[i];
    if (in == In::comment) continue;
    switch (in) {
      case In::comment: break;
      case In::basic:
        if (c == '\\' && i + 1 < t.size() && (t[i + 1] == '"' || t[i + 1] == '\\')) ++i;  // \" and \\ do not end it
        else if (c == '"') in = In::code;
        break;
      case In::literal:
        if (c == '\'') in = In::code;
        break;
      case In::multi_basic:
      case In::multi_literal:
        if (in == In::multi_basic && c == '\\' && i + 1 < t.size() && (t[i + 1] == '"' || t[i + 1] == '\\')) {
          ++i;
          continue;
        }
        if (triple && c == (in == In::multi_basic ? '"' : '\'')) {
          in = In::code;
          i += 2;
          continue;
        }
        break;
      case In::code:
        if (c == '#') in = In::comment;
        else if (c == '"') in = triple ? In::multi_basic : In::basic;
        else if (c == '\'') in = triple ? In::multi_literal : In::literal;
        if (triple && (in == In::multi_basic || in == In::multi_literal)) i += 2;
        break;
    }
    if (c >= 0x80 && in != In::comment) {
      // Decode the code point for the message; an invalid sequence reports its first byte.
      code_point = c;
      const int extra = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : 0;
      if (extra > 0 && i + static_cast<std::size_t>(extra) < t.size()) {
        std::uint32_t cp = c & (0x3Fu >> extra);
        bool ok = true;
        for (int k = 1; k <= extra; ++k) {
          const auto b = static_cast<unsigned char>(t[i + static_cast<std::size_t>(k)]);
          ok = ok && (b & 0xC0) == 0x80;
          cp = (cp << 6) | (b & 0x3Fu);
        }
        if (ok) code_point = cp;
      }
      return {line, i - line_start + 1};
    }
  }
  return {0, 0};
}

// An override's origin as messages quote it: a long value is cut, so that a 100 KB --set is
// not echoed back whole.
std::string shortened(const std::string& origin) {
  constexpr std::size_t kMax = 120;
  std::string out;
  for (const char c : origin.substr(0, kMax)) {
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else out += c;
  }
  if (origin.size() > kMax) out += fmt::format("... ({} characters)", origin.size());
  return out;
}

// ---- reference.file: the CSV table of a "csv" reference

constexpr std::uintmax_t kMaxTableBytes = 64u << 20;  // 64 MiB: a million rows with room for comments
constexpr std::size_t kMaxTableRows = 1000000;

bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

std::string_view trimmed(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}


// One field of a row: a decimal number ("0.25", "-1e-3", "+2", "1e-320"), with spaces or
// tabs around it. Hexadecimal, inf and nan are refused. Returns what is wrong, or "".
// A table file is named by a scenario, so it may be any file the user can read: its problems
// say where and what kind, never its text (a data line, a cell).
std::string parse_field(std::string_view field, double& out) {
  std::string_view f = trimmed(field);
  if (f.empty()) return "is empty";
  const std::string size = fmt::format("({} bytes)", f.size());
  if (f.size() > 1 && f[0] == '+' && f[1] != '+' && f[1] != '-') f.remove_prefix(1);  // from_chars takes no '+'
  if (const auto bad = f.find_first_not_of("0123456789.eE+-"); bad != std::string_view::npos) {
    return fmt::format("{} is not a decimal number: its byte {} is not a digit, '.', 'e', '+' or '-'", size,
                       bad + 1);
  }
  const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), out, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) return size + " is out of the range of a double";
  if (ec != std::errc() || end != f.data() + f.size()) return size + " is not a decimal number";
  return {};
}

// A header: the first field starts with a letter (t, t_s, time), possibly inside double quotes
// as spreadsheets write it, and is not a word for a number a parser might take (inf, nan).
bool is_header(std::string_view row) {
  std::string_view first = trimmed(row.substr(0, row.find(',')));
  if (!first.empty() && first.front() == '"') first.remove_prefix(1);
  if (first.empty() || !is_letter(first.front())) return false;
  std::string word;
  for (const char c : first) word += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return word != "inf" && word != "infinity" && word != "nan";
}

// Reads the rows "t, VALUE" (s, UNIT) of a table file into `table`: a reference's t, y_d [m]
// or a load's t, F_L [N]. The rules:
//  - text: UTF-8 or ASCII, a UTF-8 byte-order mark at the start skipped; no NUL or other
//    control byte but tabs; lines end in \n or \r\n;
//  - '#' starts a comment to the end of the line; blank lines are skipped;
//  - the first line that is neither may be a header, if its first field starts with a letter;
//  - every other line is a row of exactly two decimal numbers separated by a comma;
//  - at most kMaxTableRows rows.
// Returns what is wrong, naming the 1-based line, or "".
std::string read_table(std::string_view text, TableParams& table, std::string_view value, std::string_view unit) {
  if (text.starts_with("\xEF\xBB\xBF")) {
    text.remove_prefix(3);
  } else if (text.starts_with("\xFF\xFE") || text.starts_with("\xFE\xFF")) {
    return "is UTF-16 text (it starts with a UTF-16 byte-order mark); save it as UTF-8 or ASCII";
  }
  std::size_t line_no = 0;
  bool first = true;  // no row nor header yet
  while (!text.empty()) {
    ++line_no;
    const auto nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    if (line.ends_with('\r')) line.remove_suffix(1);
    for (std::size_t i = 0; i < line.size(); ++i) {
      const auto c = static_cast<unsigned char>(line[i]);
      if (c == 0) return fmt::format("line {}: holds a NUL byte (column {}): not a text file", line_no, i + 1);
      if (c == '\r') {
        return fmt::format("line {}: holds a carriage return inside the line (column {}); lines end in \\n or \\r\\n",
                           line_no, i + 1);
      }
      if ((c < 0x20 && c != '\t') || c == 0x7F) {
        return fmt::format("line {}: holds the control byte 0x{:02X} (column {}): not a text file", line_no, c, i + 1);
      }
    }
    const std::string_view row = line.substr(0, line.find('#'));
    if (trimmed(row).empty()) continue;
    if (first) {
      first = false;
      if (is_header(row)) continue;
    }
    const std::string what = fmt::format("line {} ({} bytes)", line_no, trimmed(line).size());
    const std::string semicolon =
        row.find(';') != std::string_view::npos
            ? fmt::format(" (it holds a ';': write t and {} with a '.' and separate them by ',')", value)
            : std::string();
    const auto comma = row.find(',');
    if (comma == std::string_view::npos) {
      return fmt::format("{} is not a row of two numbers t [s], {} [{}] separated by a comma{}", what, value, unit,
                         semicolon);
    }
    if (const auto fields = 1 + static_cast<std::size_t>(std::count(row.begin(), row.end(), ',')); fields != 2) {
      return fmt::format("{} has {} fields; a row is exactly two numbers t [s], {} [{}]{}", what, fields, value, unit,
                         semicolon);
    }
    double t = 0.0;
    double y = 0.0;
    std::string bad = parse_field(row.substr(0, comma), t);
    if (!bad.empty()) bad = "t (field 1) " + bad;
    if (bad.empty()) {
      bad = parse_field(row.substr(comma + 1), y);
      if (!bad.empty()) bad = fmt::format("{} (field 2) {}", value, bad);
    }
    if (!bad.empty()) {
      return fmt::format("{} is not a row of two numbers t [s], {} [{}]: {}{}", what, value, unit, bad, semicolon);
    }
    if (table.t_s.size() >= kMaxTableRows) return fmt::format("line {}: more than {} rows", line_no, kMaxTableRows);
    table.t_s.push_back(t);
    table.y_m.push_back(y);
    table.lines.push_back(line_no);
  }
  return {};
}

std::string location_of(std::string_view source, const toml::source_region& r) {
  if (r.begin.line == 0) return std::string(source);
  return fmt::format("{}:{}:{}", source, r.begin.line, r.begin.column);
}

// Gathers the scenario, what set each key, and every problem.
class Builder {
 public:
  Builder(std::string_view source, std::filesystem::path base_dir)
      : source_(source), base_dir_(std::move(base_dir)), scenario_(paper_scenario(true)) {
    scenario_.name = "paper";
  }

  void add_table(const toml::table& root) {
    for (auto&& [k, node] : root) {
      const std::string key(k.str());
      const std::string where = location_of(source_, k.source());
      if (key == kTuneSection) {
        // `ehsctl tune`'s own table (its gains, objective and constraints): read by
        // ehs/tune/tune_section.hpp, ignored by every other command.
        if (node.as_table() == nullptr) {
          error(where, key, fmt::format("[{}] must be a table (a section), got {}", key, node_text(node)));
        }
        continue;
      }
      if (const auto* section = node.as_table(); section != nullptr && is_section(key)) {
        for (auto&& [k2, node2] : *section) {
          apply(key, std::string(k2.str()), node2, location_of(source_, k2.source()));
        }
      } else if (is_section(key)) {
        error(where, key, fmt::format("[{}] must be a table (a section), got {}", key, node_text(node)));
      } else {
        apply("", key, node, where);
      }
    }
  }

  void add_override(const Override& o) {
    const std::string& text = o.assignment;
    const std::string where = shortened(o.origin);
    override_order_.emplace(where, static_cast<long>(override_order_.size()));
    if (text.find_first_of("\n\r") != std::string::npos) {
      error(where, "", "an override is one key and one value on one line; this one holds a line break "
                       "(give each key its own --set)");
      return;
    }
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0) {
      error(where, "", "an override must read section.key=value, e.g. plant.mass_kg=3.5");
      return;
    }
    // Spaces around the key and the '=' are allowed, as in a file ("plant.mass_kg = 3").
    const std::string path(trimmed(std::string_view(text).substr(0, eq)));
    const std::string value(trimmed(std::string_view(text).substr(eq + 1)));
    if (path.empty() || path.find_first_of(" \t") != std::string::npos) {
      error(where, "", "an override must read section.key=value, e.g. plant.mass_kg=3.5");
      return;
    }
    if (value.empty()) {
      error(where, path, fmt::format("{}: the value is empty; give one TOML value, e.g. {}=3.5", path, path));
      return;
    }
    const auto dot = path.find('.');
    const std::string section = dot == std::string::npos ? "" : path.substr(0, dot);
    const std::string key = dot == std::string::npos ? path : path.substr(dot + 1);
    if (!section.empty() && !is_section(section)) {
      unknown_section(where, section);
      return;
    }
    // The value is read as a TOML value (3.5, true, "x", [[22, 23]]); a bare word that is
    // not TOML (sampled, signed) is taken as a string.
    // Non-ASCII outside a string is never TOML, and toml++ must not see it (see
    // non_ascii_outside_text), so such a value is a bare word too.
    toml::table holder;
    const std::string doc = "v = " + value;
    std::uint32_t code_point = 0;
    bool parsed = false;
    if (non_ascii_outside_comments(doc, code_point).first == 0) {
      try {
        holder = toml::parse(doc);
        parsed = true;
      } catch (const toml::parse_error&) {
      }
    }
    if (parsed && holder.size() != 1) {  // "3 x = 4" cannot parse, but be sure: one value
      error(where, path, fmt::format("{}: the value must be one TOML value", path));
      return;
    }
    if (!parsed) {
      holder = toml::table{};
      holder.insert_or_assign("v", value);
    }
    if (const toml::node* n = holder.get("v"); n != nullptr) apply(section, key, *n, where);
  }

  Scenario finish() {
    if (scenario_.reference.type.is<TableTrajectory>() &&
        !scenario_.reference.params_of<TableTrajectory>().file.empty()) {
      load_reference_table();
    }
    if (scenario_.load.type == LoadType::csv && !scenario_.load.file.empty()) load_load_table();
    // The [22, 23] s window belongs to the paper's reference (its Table): a scenario that moves
    // another reference, or ends before 23 s, gets no window unless it sets one.
    if (!where_set_.contains("metrics.windows_s")) {
      static constexpr std::array<std::string_view, 1> kReference = {"reference"};
      const Scenario paper = paper_scenario(true);
      const bool paper_reference = same_values(scenario_, paper, kReference, {});
      if (!paper_reference || scenario_.sim.duration_s < paper.windows.front().t1_s) scenario_.windows.clear();
    }
    {
      // Values are checked even when some keys were rejected above (those keep their
      // defaults), so that one pass reports every problem of the file.
      check::Problems problems;
      scenario_.validate(problems);
      for (const auto& p : problems.items()) {
        std::string key = p.field.substr(0, p.field.find_first_of("[:"));
        if (is_section(key)) {  // a problem of a whole section (the stroke, the sensor's mode)
          error(std::string(source_), key, p.message());
          continue;
        }
        if (key == "reference.file" && table_failed_) continue;  // reading it already failed, and said why
        if (key == "load.file" && load_table_failed_) continue;
        const auto it = where_set_.find(key);
        const bool user_set = it != where_set_.end();
        error(user_set ? it->second : std::string(source_), key,
              user_set ? p.message() : p.message() + " (the default value)");
      }
    }
    if (!diagnostics_.empty()) {
      // toml++ iterates keys in name order; report in the order of the file.
      std::stable_sort(diagnostics_.begin(), diagnostics_.end(), [this](const Diagnostic& a, const Diagnostic& b) {
        return position(a.location) < position(b.location);
      });
      throw ScenarioError(diagnostics_);
    }
    return scenario_;
  }

  void error(std::string location, std::string key, std::string text) {
    diagnostics_.push_back({std::move(location), std::move(key), std::move(text)});
  }

 private:
  // reference.type = "csv": reads reference.file (relative to the scenario's directory) into
  // the table, and stores the path as resolved so that to_toml() round-trips. The format is
  // read_table()'s; every problem names the path.
  void load_reference_table() {
    auto& ref = scenario_.reference.params_of<TableTrajectory>();
    TableParams table;
    table_failed_ = !read_samples("reference.file", "y_d", "m", ref.file, table);
    if (table_failed_) return;
    ref.t_s = std::move(table.t_s);
    ref.y_m = std::move(table.y_m);
    ref.lines = std::move(table.lines);
  }

  // load.type = "csv": reads load.file as the reference's file is read, and builds the load's
  // table; the samples' problems (order, finiteness) are reported here, under load.file.
  void load_load_table() {
    LoadProfile& load = scenario_.load;
    TableParams table;
    load_table_failed_ = !read_samples("load.file", "F_L", "N", load.file, table);
    if (load_table_failed_) return;
    check::Problems problems;
    validate_samples(problems, kLoadTableRole, load.file, table.t_s, table.y_m, table.lines);
    if (!problems.items().empty()) {
      for (const auto& p : problems.items()) error(where_of("load.file"), "load.file", p.message());
      load_table_failed_ = true;
      return;
    }
    load.set_table(std::move(table.t_s), std::move(table.y_m), std::move(table.lines));
  }

  std::string where_of(const std::string& key) const {
    const auto it = where_set_.find(key);
    return it != where_set_.end() ? it->second : std::string(source_);
  }

  // Reads the CSV file `file` of KEY (relative to the scenario's directory; `file` is set to
  // the resolved path) into `table`. False, with the problem reported, if it cannot.
  bool read_samples(const std::string& key, std::string_view value, std::string_view unit, std::string& file,
                    TableParams& table) {
    namespace fs = std::filesystem;
    const std::string where = where_of(key);
    fs::path path(file);
    if (path.is_relative()) path = base_dir_ / path;
    path = path.lexically_normal();
    file = path.string();
    const std::string rows = fmt::format("a CSV file of t, {} rows", value);
    auto fail = [&](std::string_view text) {
      error(where, key, fmt::format("{} = \"{}\": {}", key, file, text));
      return false;
    };
    std::error_code ec;
    const auto status = fs::status(path, ec);
    if (status.type() == fs::file_type::not_found) return fail("cannot read it: no such file");
    if (ec) return fail(fmt::format("cannot read it: {}", ec.message()));
    if (fs::is_directory(status)) return fail(fmt::format("is a directory, not {}", rows));
    if (!fs::is_regular_file(status)) {
      return fail(fmt::format("is not a regular file (a device, a pipe or a socket); give {}", rows));
    }
    if (const auto size = fs::file_size(path, ec); !ec && size > kMaxTableBytes) {
      return fail(fmt::format("is {} bytes; a table file may be at most {} bytes (64 MiB)", size, kMaxTableBytes));
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail(fmt::format("cannot read it: {}", std::strerror(errno)));
    std::string text;
    char buf[65536];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
      text.append(buf, static_cast<std::size_t>(in.gcount()));
      if (text.size() > kMaxTableBytes) {
        return fail(fmt::format("holds more than {} bytes; a table file may be at most that (64 MiB)",
                                kMaxTableBytes));
      }
    }
    if (in.bad()) return fail(fmt::format("cannot read it: {}", std::strerror(errno)));
    if (const std::string problem = read_table(text, table, value, unit); !problem.empty()) return fail(problem);
    return true;
  }

  // (line, column) of a "file:line:column" location; file-level problems (no position) come
  // after the file's lines, and overrides after those, in the order they were given.
  std::pair<long, long> position(const std::string& location) const {
    if (const auto it = override_order_.find(location); it != override_order_.end()) {
      return {(1L << 41), it->second};
    }
    const auto last = location.rfind(':');
    if (last == std::string::npos) return {1L << 40, 0};
    const auto prev = location.rfind(':', last - 1);
    if (prev == std::string::npos) return {1L << 40, 0};
    try {
      return {std::stol(location.substr(prev + 1, last - prev - 1)), std::stol(location.substr(last + 1))};
    } catch (const std::exception&) {
      return {1L << 40, 0};
    }
  }

  static bool is_section(std::string_view name) {
    for (const auto s : scenario_sections()) {
      if (s == name) return true;
    }
    return false;
  }

  // A name for a message: a key or section of a megabyte is shown by its start and its length.
  static std::string shown_name(const std::string& name) {
    if (name.size() <= 60) return name;
    return fmt::format("{}... ({} characters)", name.substr(0, 40), name.size());
  }

  void unknown_section(const std::string& where, const std::string& section_name) {
    const std::string section = shown_name(section_name);
    const auto& sections = scenario_sections();
    const std::string guess = closest_match(section_name, sections);
    std::string list;
    for (const auto s : sections) list.append(list.empty() ? "" : ", ").append(s);
    error(where, section,
          fmt::format("[{}]: unknown section{}; the sections are: {}", section,
                      guess.empty() ? "" : fmt::format(" (did you mean [{}]?)", guess), list));
  }

  void unknown_key(const std::string& where, const std::string& section, const std::string& key) {
    const std::string full = shown_name(section.empty() ? key : section + "." + key);
    if (section.empty()) {
      // A section name used as a key, or a key put outside its section.
      for (const auto& f : scenario_fields()) {
        if (f.key == key && !f.section.empty()) {
          error(where, full, fmt::format("{}: unknown top-level key; did you mean {} (key '{}' in [{}])?",
                                         key, f.full_key(), key, f.section));
          return;
        }
      }
      unknown_section(where, key);
      return;
    }
    // Keys that were renamed, with why: the old name is refused, and the message says the new one.
    static constexpr std::pair<std::string_view, std::string_view> kRenamed[] = {
        {"uncertainty.valve_gain",
         "uncertainty.discharge_coeff (renamed: the spread was always drawn on valve.discharge_coeff)"}};
    for (const auto& [old_key, now] : kRenamed) {
      if (full == old_key) {
        error(where, full, fmt::format("{}: unknown key; it is now {}", full, now));
        return;
      }
    }
    std::vector<std::string_view> keys;
    for (const auto& f : scenario_fields()) {
      if (f.section == section) keys.push_back(f.key);
    }
    std::string hint;
    for (const auto& f : scenario_fields()) {
      if (f.key == key && f.section != section) {
        hint = fmt::format(" (did you mean {}? '{}' belongs in [{}])", f.full_key(), key, f.section);
        break;
      }
    }
    if (hint.empty()) {
      const std::string guess = closest_match(key, keys);
      if (!guess.empty()) hint = fmt::format(" (did you mean {}.{}?)", section, guess);
    }
    if (!hint.empty()) {
      error(where, full, fmt::format("{}: unknown key{}", full, hint));
      return;
    }
    std::string list;
    for (const auto k : keys) list.append(list.empty() ? "" : ", ").append(k);
    error(where, full, fmt::format("{}: unknown key; the keys of [{}] are: {}", full, section, list));
  }

  void apply(const std::string& section, const std::string& key, const toml::node& node,
             const std::string& where) {
    const FieldSpec* f = find_field(section, key);
    if (f == nullptr) {
      unknown_key(where, section, key);
      return;
    }
    const std::string full = f->full_key();
    if (const auto* i = node.as_integer(); i != nullptr && (f->kind == ValueKind::number || f->kind == ValueKind::integer)) {
      constexpr std::int64_t kExact = std::int64_t{1} << 53;
      if (i->get() > kExact || i->get() < -kExact) {
        error(where, full, fmt::format("{} = {}: an integer beyond 2^53 = 9007199254740992 cannot be held "
                                       "exactly; give at most 2^53 in magnitude",
                                       full, i->get()));
        return;
      }
    }
    FieldValue value;
    if (!convert(*f, node, value)) {
      error(where, full, fmt::format("{} = {}: {}", full, node_text(node), kind_text(*f)));
      return;
    }
    if (f->kind == ValueKind::choice) {
      const auto& text = std::get<std::string>(value);
      bool known = false;
      for (const auto c : f->choices) known = known || c == text;
      if (!known) {
        const std::string guess = closest_match(text, f->choices);
        error(where, full, fmt::format("{} = \"{}\": {}{}", full, text, kind_text(*f),
                                       guess.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", guess)));
        return;
      }
    }
    if (f->kind == ValueKind::spread) {
      try {
        (void)parse_spread(std::get<std::string>(value));
      } catch (const std::invalid_argument& e) {
        error(where, full, fmt::format("{} = {}", full, e.what()));
        return;
      }
    }
    f->set(scenario_, value);
    where_set_[full] = where;
  }

  std::string source_;
  std::filesystem::path base_dir_;
  bool table_failed_ = false;
  bool load_table_failed_ = false;
  Scenario scenario_;
  std::map<std::string, std::string> where_set_;
  std::map<std::string, long> override_order_;
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace

Override::Override(std::string assignment_text)
    : assignment(std::move(assignment_text)), origin("--set " + assignment) {}

Override::Override(std::string assignment_text, std::string origin_text)
    : assignment(std::move(assignment_text)), origin(std::move(origin_text)) {}

std::string Diagnostic::message() const { return location + ": " + text; }

ScenarioError::ScenarioError(std::vector<Diagnostic> diagnostics)
    : std::invalid_argument(join_lines(diagnostics)), diagnostics_(std::move(diagnostics)) {}

namespace {
Scenario parse_in(std::string_view toml, std::string_view source, std::span<const Override> overrides,
                  bool allow_empty, const std::filesystem::path& base_dir) {
  Builder b(source, base_dir);
  std::uint32_t code_point = 0;
  if (const auto [line, column] = non_ascii_outside_comments(toml, code_point); line != 0) {
    throw ScenarioError({{fmt::format("{}:{}:{}", source, line, column), "",
                          fmt::format("character U+{:04X} outside a comment; the keys and values of a "
                                      "scenario are ASCII (units are spelt in key names: _kg, _pa)",
                                      code_point)}});
  }
  toml::table root;
  try {
    root = toml::parse(toml, source);
  } catch (const toml::parse_error& e) {
    throw ScenarioError({{location_of(source, e.source()), "",
                          fmt::format("not a valid TOML file: {}", e.description())}});
  }
  if (root.empty() && !allow_empty) {
    throw ScenarioError({{std::string(source), "",
                          "the file holds no settings; a scenario needs at least one section such "
                          "as [plant] (see scenarios/paper.toml)"}});
  }
  b.add_table(root);
  for (const auto& o : overrides) b.add_override(o);
  return b.finish();
}
}  // namespace

Scenario parse_scenario(std::string_view toml, std::string_view source, std::span<const Override> overrides,
                        bool allow_empty) {
  return parse_in(toml, source, overrides, allow_empty, std::filesystem::path());
}

Scenario builtin_scenario(std::span<const Override> overrides) {
  return parse_scenario("", "built-in scenario", overrides, /*allow_empty=*/true);
}

Scenario load_scenario(const std::filesystem::path& file, std::span<const Override> overrides) {
  namespace fs = std::filesystem;
  const std::string name = file.string();
  std::error_code ec;
  const auto status = fs::status(file, ec);
  if (ec || !fs::exists(status)) {
    throw ScenarioError({{name, "", "cannot read the scenario file: no such file"}});
  }
  if (fs::is_directory(status)) {
    throw ScenarioError({{name, "", "is a directory, not a scenario file"}});
  }
  if (fs::is_regular_file(status)) {
    const auto size = fs::file_size(file, ec);
    if (!ec && size > kMaxFileBytes) {
      throw ScenarioError({{name, "", fmt::format("is {} bytes; a scenario file must be at most {} bytes",
                                                  size, kMaxFileBytes)}});
    }
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw ScenarioError({{name, "", fmt::format("cannot read the scenario file: {}", std::strerror(errno))}});
  }
  std::string text;
  char buf[4096];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxFileBytes) {
      throw ScenarioError({{name, "", fmt::format("a scenario file must be at most {} bytes", kMaxFileBytes)}});
    }
  }
  return parse_in(text, name, overrides, /*allow_empty=*/false, file.parent_path());
}

std::string to_toml(const Scenario& scenario) {
  std::string out;
  std::string_view section = "\x01";
  for (const auto& f : scenario_fields()) {
    if (f.section != section) {
      section = f.section;
      if (!section.empty()) out.append("\n[").append(section).append("]\n");
    }
    std::string line = fmt::format("{} = {}", f.key, toml_text(f.get(scenario)));
    std::string comment = f.unit == "-" ? std::string() : fmt::format("[{}]", f.unit);
    if (!f.allowed.empty()) comment.append(comment.empty() ? "" : " ").append(f.allowed);
    if (!comment.empty()) line = fmt::format("{:<44}# {}", line + " ", comment);
    out.append(line).append("\n");
  }
  return out;
}

}  // namespace ehs::io

namespace ehs::io {

std::string keys_markdown() {
  const Scenario defaults = builtin_scenario();
  std::string out = "| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n";
  for (const auto& f : scenario_fields()) {
    std::string allowed(f.allowed);
    if (f.kind == ValueKind::choice) {
      for (std::size_t i = 0; i < f.choices.size(); ++i) {
        allowed.append(i == 0 ? "" : ", ").append("`\"").append(f.choices[i]).append("\"`");
      }
    }
    std::string doc(f.doc);
    for (std::size_t pos = 0; (pos = doc.find('|', pos)) != std::string::npos; pos += 2) doc.replace(pos, 1, "\\|");
    out += fmt::format("| `{}` | {} | `{}` | {} | {} |\n", f.full_key(), f.unit, toml_text(f.get(defaults)),
                       allowed, doc);
  }
  return out;
}

}  // namespace ehs::io
