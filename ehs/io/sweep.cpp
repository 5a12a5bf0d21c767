#include "ehs/io/sweep.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <cstdint>
#include <map>
#include <stdexcept>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "ehs/io/gnuplot.hpp"
#include "ehs/io/study.hpp"

namespace ehs::io {

namespace {

std::string trim(std::string s) {
  s.erase(0, s.find_first_not_of(" \t"));
  s.erase(s.find_last_not_of(" \t") + 1);
  return s;
}

// Splits at commas outside [...], {...} and "..." (a window or an array is one value).
std::vector<std::string> split_top_level(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  bool quoted = false;
  for (const char c : s) {
    if (c == '"') quoted = !quoted;
    if (!quoted && (c == '[' || c == '{')) ++depth;
    if (!quoted && (c == ']' || c == '}')) --depth;
    if (c == ',' && depth == 0 && !quoted) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

std::optional<double> parsed_number(const std::string& s) {
  double v = 0.0;
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\n') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

double parsed(const std::string& s) { return s.empty() ? std::nan("") : std::stod(s); }
std::string mm_cell(double v_m) { return std::isfinite(v_m) ? fmt::format("{:.4f}", v_m * 1e3) : std::string("-"); }

// The whole-run metric columns after key..., case, controller, status.
constexpr std::array<const char*, 9> kRunColumns{
    "t_end_s",           "max_abs_error_m",     "rms_error_m",        "iae_m_s",         "final_cycle_max_abs_error_m",
    "saturation_time_fraction", "saturation_entries", "control_energy_m2_s", "chattering_index"};
constexpr std::size_t kRunColumnCount = kRunColumns.size();
constexpr std::array<const char*, 4> kMoveColumns{"rise_time_s", "overshoot_percent", "settling_time_s",
                                                  "abs_steady_state_error_m"};

// A number, or an empty cell when it is not finite.
TableCell finite_or_empty(double v) { return std::isfinite(v) ? TableCell(v) : TableCell(); }

std::string shown(const SweepRow& r, const SweepMetric& metric) {
  if (r.status != "ok") return fmt::format("{} at {:.4g} s", r.status, r.t_end_s);
  return metric.shown(r.value(metric));
}

// A label in a Markdown table cell.
std::string md_escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

// How each whole-run and step-response metric column reads (the windows' are made from their
// times), the unit it is shown in and the factor from SI to that unit.
struct MetricWords {
  const char* column;
  const char* label;
  const char* unit;
  double scale;
};
constexpr std::array<MetricWords, 12> kMetricWords{{
    {"max_abs_error_m", "max |e|", "mm", 1e3},
    {"rms_error_m", "RMS e", "mm", 1e3},
    {"iae_m_s", "IAE, the integral of |e|", "mm s", 1e3},
    {"final_cycle_max_abs_error_m", "max |e| over the final cycle", "mm", 1e3},
    {"saturation_time_fraction", "time saturated", "%", 100.0},
    {"saturation_entries", "entries into saturation", "", 1.0},
    {"control_energy_m2_s", "control energy, the integral of sat(u)^2", "m^2 s", 1.0},
    {"chattering_index", "chattering index", "", 1.0},
    {"rise_time_s", "rise time, worst move", "s", 1.0},
    {"overshoot_percent", "overshoot, worst move", "%", 1.0},
    {"settling_time_s", "settling time, worst move", "s", 1.0},
    {"abs_steady_state_error_m", "|steady-state error|, worst move", "mm", 1e3},
}};

}  // namespace

SweepAxis parse_sweep_axis(const std::string& text) {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument(fmt::format("--vary {}: {}", text, why));
  };
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 >= text.size()) {
    fail("must read KEY=V1,V2,..., KEY=linspace(A,B,N) or KEY=logspace(A,B,N), e.g. --vary controller.k_e=1,5,20");
  }
  SweepAxis axis;
  axis.key = trim(text.substr(0, eq));
  const std::string rest = trim(text.substr(eq + 1));
  for (const std::string fn : {"linspace", "logspace"}) {
    if (rest.rfind(fn + "(", 0) != 0) continue;
    if (rest.back() != ')') fail(fn + "(A,B,N) must end with ')'");
    const auto args = split_top_level(rest.substr(fn.size() + 1, rest.size() - fn.size() - 2));
    if (args.size() != 3) fail(fmt::format("{}(A,B,N) takes 3 arguments, got {}", fn, args.size()));
    const auto a = parsed_number(args[0]);
    const auto b = parsed_number(args[1]);
    const auto n = parsed_number(args[2]);
    if (!a || !b) fail(fmt::format("{}: A and B must be finite numbers, got {} and {}", fn, args[0], args[1]));
    if (!n || *n != std::floor(*n) || *n < 1 || *n > 1000) {
      fail(fmt::format("{}: N must be a whole number from 1 to 1000, got {}", fn, args[2]));
    }
    const bool log = fn == "logspace";
    if (log && !(*a > 0.0 && *b > 0.0)) {
      fail(fmt::format("logspace: A and B must be > 0 (they are the end values, not exponents), got {} and {}",
                       args[0], args[1]));
    }
    const auto count = static_cast<std::size_t>(*n);
    for (std::size_t i = 0; i < count; ++i) {
      // The end points are the values written, exactly.
      const double f = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
      double v = log ? std::pow(10.0, std::log10(*a) + f * (std::log10(*b) - std::log10(*a))) : *a + f * (*b - *a);
      if (i == 0) v = *a;
      if (i + 1 == count && count > 1) v = *b;
      axis.values.push_back(fmt::format("{}", v));
    }
    axis.log_spaced = log;
    return axis;
  }
  axis.values = split_top_level(rest);
  for (const auto& v : axis.values) {
    if (v.empty()) fail("a value is empty (two commas, or a comma at an end)");
  }
  if (axis.values.size() > 1000) fail(fmt::format("give 1 to 1000 values, got {}", axis.values.size()));
  return axis;
}

std::vector<std::vector<std::size_t>> sweep_points(const std::vector<SweepAxis>& axes, std::size_t max_points) {
  std::size_t n = 1;
  for (const auto& a : axes) {
    n *= a.values.size();
    if (n > max_points) {
      throw std::invalid_argument(fmt::format("the grid has more than {} points; sweep fewer values", max_points));
    }
  }
  std::vector<std::vector<std::size_t>> out;
  out.reserve(n);
  std::vector<std::size_t> idx(axes.size(), 0);
  for (std::size_t p = 0; p < n; ++p) {
    out.push_back(idx);
    for (std::size_t k = axes.size(); k-- > 0;) {  // the last axis turns fastest
      if (++idx[k] < axes[k].values.size()) break;
      idx[k] = 0;
    }
  }
  return out;
}

SweepCases parse_sweep_cases(const std::string& text) {
  if (text == "scenario") return SweepCases::scenario;
  if (text == "paper") return SweepCases::paper;
  throw ArgumentError(kCasesArgument, text,
                      "must be \"scenario\" (the scenario as it is, one case per point) or \"paper\" (the paper's "
                      "law with and without its NN term)");
}

std::vector<std::string> SweepColumns::names() const {
  std::vector<std::string> n(keys);
  n.insert(n.end(), {"case", "controller", "status"});
  n.insert(n.end(), kRunColumns.begin(), kRunColumns.end());
  for (std::size_t k = 0; k < windows.size(); ++k) {
    n.push_back(fmt::format("window_{}_max_abs_error_m", k));
    n.push_back(fmt::format("window_{}_rms_error_m", k));
  }
  if (moves) n.insert(n.end(), kMoveColumns.begin(), kMoveColumns.end());
  return n;
}

std::vector<std::string> SweepColumns::field_names() const {
  const auto n = names();
  return {n.begin() + static_cast<std::ptrdiff_t>(keys.size() + 3), n.end()};
}

std::string SweepColumns::header() const { return csv_header(names()); }

std::string SweepMetric::axis_label() const { return unit.empty() ? label : label + " [" + unit + "]"; }

std::string SweepMetric::shown(double si) const {
  if (!std::isfinite(si)) return "-";
  return unit == "mm" ? fmt::format("{:.4f}", si * scale) : fmt::format("{:.4g}", si * scale);
}

SweepMetric sweep_metric(const SweepColumns& columns, const std::string& column) {
  const std::string name =
      !column.empty() ? column : columns.windows.empty() ? "max_abs_error_m" : "window_0_max_abs_error_m";
  const auto fields = columns.field_names();
  // Field 0 is t_end_s, how long the run lasted: not a metric.
  const auto it = std::find(fields.begin() + 1, fields.end(), name);
  if (it == fields.end()) {
    std::string list;
    for (auto f = fields.begin() + 1; f != fields.end(); ++f) list += (list.empty() ? "" : ", ") + *f;
    std::string why = "is not a metric column of this sweep's sweep.csv; it has " + list;
    if (name.rfind("window_", 0) == 0) {
      why += fmt::format(" (the scenario has {} metrics window{}: metrics.windows_s)", columns.windows.size(),
                         columns.windows.size() == 1 ? "" : "s");
    } else if (!columns.moves && std::any_of(kMetricWords.begin() + 8, kMetricWords.end(),
                                             [&](const MetricWords& w) { return name == w.column; })) {
      why += " (the step-response columns come with a reference made of moves: step or S-curve)";
    }
    throw ArgumentError(kMetricArgument, name, why);
  }
  SweepMetric m;
  m.column = name;
  m.field = static_cast<std::size_t>(it - fields.begin());
  for (const auto& w : kMetricWords) {
    if (name == w.column) {
      m.label = w.label;
      m.unit = w.unit;
      m.scale = w.scale;
    }
  }
  for (std::size_t k = 0; m.label.empty() && k < columns.windows.size(); ++k) {
    const auto over = fmt::format(" over [{}, {}] s", columns.windows[k].t0_s, columns.windows[k].t1_s);
    if (name == fmt::format("window_{}_max_abs_error_m", k)) m.label = "max |e|" + over;
    if (name == fmt::format("window_{}_rms_error_m", k)) m.label = "RMS e" + over;
    if (m.label.empty()) continue;
    m.unit = "mm";
    m.scale = 1e3;
    break;
  }
  return m;
}

TableRow SweepColumns::cells(const std::vector<std::string>& values, const CaseSummary& c) const {
  const auto& m = c.outcome.metrics;
  TableRow r(values.begin(), values.end());
  r.insert(r.end(), {c.name, c.controller, std::string(to_string(c.outcome.sim.status)), c.outcome.sim.t_end_s,
                     m.max_abs_error_m, m.rms_error_m, m.iae_m_s,
                     m.final_cycle.samples > 0 ? finite_or_empty(m.final_cycle.max_abs_error_m) : TableCell(),
                     m.saturation_time_fraction, std::uint64_t{m.saturation_entries}, m.control_energy_m2_s,
                     m.chattering_index});
  for (std::size_t k = 0; k < windows.size(); ++k) {
    const bool reached = k < m.windows.size() && m.windows[k].samples > 0;
    r.push_back(reached ? TableCell(m.windows[k].max_abs_error_m) : TableCell());
    r.push_back(reached ? TableCell(m.windows[k].rms_error_m) : TableCell());
  }
  if (moves) {
    const WorstMove w = worst_move(m.moves);
    r.insert(r.end(), {finite_or_empty(w.rise_time_s), finite_or_empty(w.overshoot_percent),
                       finite_or_empty(w.settling_time_s), finite_or_empty(w.abs_steady_state_error_m)});
  }
  return r;
}

std::string SweepColumns::row(const std::vector<std::string>& values, const CaseSummary& c) const {
  return csv_line(cells(values, c));
}

SweepPlan plan_sweep(const std::vector<SweepAxis>& axes, SweepCases cases,
                     const std::function<Scenario(const std::vector<Override>&)>& resolve, const std::string& origin) {
  SweepPlan plan;
  plan.cases_per_point = cases == SweepCases::paper ? 2 : 1;
  for (const auto& a : axes) plan.columns.keys.push_back(a.key);
  for (const auto& p : sweep_points(axes)) {
    std::vector<Override> set;
    std::vector<std::string> values;
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const std::string& v = axes[k].values[p[k]];
      set.emplace_back(axes[k].key + "=" + v, origin + " " + axes[k].key + "=" + v);
      values.push_back(v);
    }
    const Scenario s = resolve(set);
    if (cases == SweepCases::paper) {
      // The pair is the paper's law with and without its NN term: another law has no such pair.
      if (!s.controller_type.is<RobustNnBackstepping>()) {
        throw std::invalid_argument(fmt::format(
            "cases = paper runs the paper's law (robust_nn_backstepping) with and without its NN term, but "
            "controller.type = \"{}\"; cases = scenario (the default) sweeps that controller",
            to_string(s.controller_type)));
      }
      for (const auto& c : paper_cases(s)) {
        plan.scenarios.push_back(c);
        plan.case_names.push_back(c.name);
      }
    } else {
      plan.scenarios.push_back(s);
      plan.case_names.emplace_back(to_string(s.controller_type));
    }
    plan.point_values.push_back(std::move(values));
  }
  for (const auto& s : plan.scenarios) {
    if (s.windows.size() > plan.columns.windows.size()) plan.columns.windows = s.windows;
    plan.columns.moves = plan.columns.moves || !Reference(s.reference).moves().empty();
  }
  return plan;
}

TableRow SweepPlan::cells(std::size_t i, const RunOutcome& outcome) const {
  CaseSummary c;
  c.name = case_names[i];
  c.controller = std::string(to_string(scenarios[i].controller_type));
  c.scenario = scenarios[i];
  c.outcome = outcome;
  return columns.cells(point_values[i / cases_per_point], c);
}

std::string SweepPlan::row(std::size_t i, const RunOutcome& outcome) const { return csv_line(cells(i, outcome)); }

double SweepRow::value(const SweepMetric& metric) const {
  if (status != "ok" || metric.field >= fields.size()) return std::nan("");
  return fields[metric.field];
}

SweepRow parse_sweep_row(const SweepColumns& columns, const std::string& line) {
  const auto f = csv_fields(line);
  const std::size_t nk = columns.keys.size();
  const std::size_t want = nk + 3 + kRunColumnCount + 2 * columns.windows.size() + (columns.moves ? 4 : 0);
  if (f.size() != want) {
    throw std::invalid_argument(fmt::format("a sweep.csv row has {} fields, not {}: {}", f.size(), want, line));
  }
  SweepRow r;
  r.values.assign(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(nk));
  r.case_name = f[nk];
  r.controller = f[nk + 1];
  r.status = f[nk + 2];
  for (std::size_t i = nk + 3; i < f.size(); ++i) r.fields.push_back(parsed(f[i]));
  r.t_end_s = parsed(f[nk + 3]);
  r.max_abs_error_m = parsed(f[nk + 4]);
  r.rms_error_m = parsed(f[nk + 5]);
  r.saturation_time_fraction = parsed(f[nk + 8]);
  std::size_t i = nk + 3 + kRunColumnCount;
  i += 2 * columns.windows.size();
  if (columns.moves) {
    r.moves.rise_time_s = parsed(f[i]);
    r.moves.overshoot_percent = parsed(f[i + 1]);
    r.moves.settling_time_s = parsed(f[i + 2]);
    r.moves.abs_steady_state_error_m = parsed(f[i + 3]);
  }
  return r;
}

std::string sweep_markdown(const SweepColumns& columns, const SweepMetric& metric, const std::vector<SweepRow>& rows,
                           SweepCases cases) {
  std::string head;
  std::string rule;
  for (const auto& k : columns.keys) {
    head += "| " + k + " ";
    rule += "|---";
  }
  std::string md;
  if (cases == SweepCases::paper) {
    md = head + fmt::format("| {}, with NN | without NN | improvement | time saturated, with NN | without NN |\n",
                            md_escaped(metric.axis_label())) +
         rule + "|---|---|---|---|---|\n";
    for (std::size_t i = 0; i + 1 < rows.size(); i += 2) {
      const SweepRow& with = rows[i];
      const SweepRow& without = rows[i + 1];
      const double a = with.value(metric);
      const double b = without.value(metric);
      for (const auto& v : with.values) md += "| " + v + " ";
      md += fmt::format("| {} | {} | {} | {:.2f} % | {:.2f} % |\n", shown(with, metric), shown(without, metric),
                        std::isfinite(a) && std::isfinite(b) && b != 0.0 ? fmt::format("{:.2f} %", (b - a) / b * 100.0)
                                                                          : "-",
                        with.saturation_time_fraction * 100.0, without.saturation_time_fraction * 100.0);
    }
    return md;
  }
  md = head + fmt::format("| case | {} | max \\|e\\| [mm] | RMS e [mm] | saturated [%]", md_escaped(metric.axis_label()));
  std::string r2 = rule + "|---|---|---|---|---";
  if (columns.moves) {
    md += " | rise [s] | overshoot [%] | settling [s]";
    r2 += "|---|---|---";
  }
  md += " |\n" + r2 + "|\n";
  for (const auto& r : rows) {
    for (const auto& v : r.values) md += "| " + v + " ";
    md += fmt::format("| {} | {} | {} | {} | {:.2f}", r.case_name, shown(r, metric), mm_cell(r.max_abs_error_m), mm_cell(r.rms_error_m),
                      r.saturation_time_fraction * 100.0);
    if (columns.moves) {
      md += fmt::format(" | {} | {} | {}", seconds_or_dash(r.moves.rise_time_s),
                        std::isfinite(r.moves.overshoot_percent) ? fmt::format("{:.2f}", r.moves.overshoot_percent) : "-",
                        seconds_or_dash(r.moves.settling_time_s));
    }
    md += " |\n";
  }
  return md;
}

std::vector<const SweepRow*> best_rows(const SweepMetric& metric, const std::vector<SweepRow>& rows) {
  std::vector<const SweepRow*> best;
  for (const auto& r : rows) {
    const double v = r.value(metric);
    if (!std::isfinite(v)) continue;
    const auto b = std::find_if(best.begin(), best.end(), [&](const SweepRow* x) { return x->case_name == r.case_name; });
    if (b == best.end()) {
      best.push_back(&r);
    } else if (v < (*b)->value(metric)) {  // the first of equal ones: grid order
      *b = &r;
    }
  }
  return best;
}

std::string sweep_summary_json(const SweepColumns& columns, const SweepMetric& metric,
                               const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows,
                               SweepCases cases) {
  using nlohmann::json;
  json out;
  out["ehsctl_version"] = EHS_VERSION;
  out["command"] = "sweep";
  json ax = json::array();
  for (const auto& a : axes) ax.push_back({{"key", a.key}, {"values", a.values}, {"log_spaced", a.log_spaced}});
  out["axes"] = ax;
  out["cases"] = cases == SweepCases::paper ? "paper" : "scenario";
  json w = json::array();
  for (const auto& x : columns.windows) w.push_back({x.t0_s, x.t1_s});
  out["windows"] = w;
  out["metric"] = metric.column;
  out["metric_label"] = metric.label;
  out["rows"] = rows.size();
  std::map<std::string, std::size_t> by_status;
  for (const auto& r : rows) ++by_status[r.status];
  out["status"] = by_status;
  // Each case's smallest value of the metric, in the metric column's own (SI) unit.
  json best = json::object();
  for (const SweepRow* r : best_rows(metric, rows)) {
    json values = json::object();
    for (std::size_t k = 0; k < columns.keys.size(); ++k) values[columns.keys[k]] = r->values[k];
    best[r->case_name] = {{"values", values}, {"value", r->value(metric)}};
  }
  out["best"] = best;
  return out.dump(2) + "\n";
}

// A heat map whose metric spreads less than this fraction of itself over the grid is flat.
constexpr double kFlatSpread = 0.01;

std::vector<std::string> write_sweep_figures(const std::filesystem::path& dir, const SweepMetric& metric,
                                             const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows) {
  static constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  if (axes.empty() || axes.size() > 2 || rows.empty()) return {};
  const std::string ylabel = metric.axis_label();
  const auto shown_value = [&](const SweepRow& r) { return r.value(metric) * metric.scale; };
  std::vector<std::string> case_names;
  for (const auto& r : rows) {
    if (std::find(case_names.begin(), case_names.end(), r.case_name) == case_names.end()) case_names.push_back(r.case_name);
  }
  // Each axis as numbers when every value is one, else as its index with the values as tics.
  const auto numeric = [](const SweepAxis& a) {
    return std::all_of(a.values.begin(), a.values.end(), [](const std::string& v) { return parsed_number(v).has_value(); });
  };
  const auto tics = [](const SweepAxis& a, const char* axis) {
    std::string t = fmt::format("set {}tics (", axis);
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      t += fmt::format("{}{} {}", i ? ", " : "", gnuplot_quote(a.values[i]), i);
    }
    return t + ")\n";
  };
  const auto index_of = [](const SweepAxis& a, const std::string& v) {
    return static_cast<std::size_t>(std::find(a.values.begin(), a.values.end(), v) - a.values.begin());
  };
  std::string s = "# Figures of ehsctl sweep: " + ylabel + ". Run again with: gnuplot figures.gp\n";
  s += "set grid lw 0.5 lc rgb '#d0d0d0'\nset key box opaque\n";
  std::vector<std::string> figures;
  const char* terms[2][2] = {{"png", "set terminal pngcairo size 1000,650 noenhanced font 'DejaVu Sans,12'"},
                             {"svg", "set terminal svg size 1000,650 noenhanced font 'DejaVu Sans,12' background '#ffffff'"}};
  if (axes.size() == 1) {
    const SweepAxis& a = axes.front();
    const bool num_x = numeric(a);
    for (std::size_t c = 0; c < case_names.size(); ++c) {
      s += fmt::format("$case{} << EOD\n", c);
      for (const auto& r : rows) {
        if (r.case_name != case_names[c]) continue;
        const double y = shown_value(r);
        s += fmt::format("{} {}\n", num_x ? r.values[0] : std::to_string(index_of(a, r.values[0])),
                         std::isfinite(y) ? fmt::format("{}", y) : "NaN");
      }
      s += "EOD\n";
    }
    s += fmt::format("set xlabel {}\nset ylabel {}\n", gnuplot_quote(a.key), gnuplot_quote(ylabel));
    if (num_x && a.log_spaced) s += "set logscale x\nset format x '%.0e'\n";
    if (num_x) s += "set autoscale xfix\nset offsets graph 0.03, graph 0.03, 0, 0\n";
    if (!num_x) s += tics(a, "x") + "set xrange [-0.5:" + std::to_string(a.values.size()) + "-0.5]\n";
    std::string plot;
    for (std::size_t c = 0; c < case_names.size(); ++c) {
      plot += fmt::format("{}$case{} u 1:2 w lp lw 1.5 pt 7 ps 0.8 lc rgb '{}' t {}", c ? ", " : "", c, kColours[c % 6],
                          gnuplot_quote(case_names[c]));
    }
    for (const auto& t : terms) {
      const std::string f = fmt::format("sweep.{}", t[0]);
      s += fmt::format("{}\nset output {}\nset title {}\nplot {}\nset output\n", t[1], gnuplot_quote(pending_name(f)),
                       gnuplot_quote("ehsctl sweep: " + ylabel + " against " + a.key), plot);
      figures.push_back(f);
    }
  } else {
    const SweepAxis& ax = axes[0];
    const SweepAxis& ay = axes[1];
    s += fmt::format("set xlabel {}\nset ylabel {}\nset cblabel {}\n", gnuplot_quote(ax.key), gnuplot_quote(ay.key),
                     gnuplot_quote(ylabel));
    s += tics(ax, "x") + tics(ay, "y");
    s += fmt::format("set xrange [-0.5:{}-0.5]\nset yrange [-0.5:{}-0.5]\n", ax.values.size(), ay.values.size());
    s += "set palette defined (0 '#fff5eb', 0.5 '#fd8d3c', 1 '#7f2704')\nunset key\n";
    const bool labels = ax.values.size() * ay.values.size() <= 150;
    for (std::size_t c = 0; c < case_names.size(); ++c) {
      // A metric that barely varies over the grid (60 nm of noise on 2 mm, say) would fill the
      // whole colour range: then the range is ±5 % around it and the title says so.
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const auto& r : rows) {
        if (r.case_name != case_names[c] || !std::isfinite(shown_value(r))) continue;
        lo = std::min(lo, shown_value(r));
        hi = std::max(hi, shown_value(r));
      }
      const bool flat = hi >= lo && hi - lo <= kFlatSpread * std::max(std::abs(hi), std::abs(lo));
      std::string note;
      if (flat) {
        const double mid = 0.5 * (lo + hi);
        s += fmt::format("set cbrange [{}:{}]\n", mid - 0.05 * std::abs(mid) - 1e-12, mid + 0.05 * std::abs(mid) + 1e-12);
        note = fmt::format(" (flat: {:.4g} to {:.4g}{}{} over the grid, {:.2g} % of it; the colours span +-5 %)", lo,
                           hi, metric.unit.empty() ? "" : " ", metric.unit,
                           100.0 * (hi - lo) / std::max(std::abs(hi), 1e-300));
      } else {
        s += "set cbrange [*:*]\n";
      }
      s += fmt::format("$case{} << EOD\n", c);
      for (const auto& r : rows) {
        if (r.case_name != case_names[c]) continue;
        const double y = shown_value(r);
        s += fmt::format("{} {} {} {}\n", index_of(ax, r.values[0]), index_of(ay, r.values[1]),
                         std::isfinite(y) ? fmt::format("{}", y) : "NaN",
                         std::isfinite(y) ? fmt::format("{:.4g}", y) : r.status == "ok" ? "-" : r.status);
      }
      s += "EOD\n";
      for (const auto& t : terms) {
        const std::string f = fmt::format("sweep_heatmap_{}.{}", case_names[c], t[0]);
        s += fmt::format("{}\nset output {}\nset title {}\nplot $case{} u 1:2:3 w image{}\nset output\n", t[1],
                         gnuplot_quote(pending_name(f)),
                         gnuplot_quote(fmt::format("ehsctl sweep, {}: {}{}", case_names[c], ylabel, note)),
                         c, labels ? fmt::format(", $case{} u 1:2:4 w labels font ',9'", c) : "");
        figures.push_back(f);
      }
    }
  }
  run_gnuplot(dir, "figures.gp", s, figures);
  return figures;
}

}  // namespace ehs::io
