#include "ehs/io/compare.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/core.h>

#include "ehs/core/sim/timeseries_columns.hpp"
#include <nlohmann/json.hpp>

#include "ehs/io/atomic_file.hpp"
#include "ehs/io/output_dir.hpp"
#include "ehs/io/scenario_file.hpp"
#include "ehs/io/gnuplot.hpp"
#include "ehs/io/study.hpp"

namespace ehs::io {

namespace {

// Columns of timeseries.csv (1-based, gnuplot's numbering).
constexpr int kT = gnuplot_column("t"), kY = gnuplot_column("y"), kYd = gnuplot_column("y_d"),
              kE = gnuplot_column("e"), kUsat = gnuplot_column("u_sat");

std::string figures_script(const std::vector<CaseSummary>& cases, const Scenario& base) {
  static constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                             "#8c564b", "#e377c2", "#17becf"};
  std::string s;
  s += "# Overlay figures of ehsctl compare, drawn from each case's timeseries.csv (SI units;\n";
  s += "# plotted in s and mm). Run again with: gnuplot figures.gp\n";
  s += "set datafile separator ','\nset grid lw 0.5 lc rgb '#d0d0d0'\nset key box opaque samplen 2.5\n";
  s += fmt::format("set xlabel 't [s]'\nset xrange [0:{}]\nmm(x) = 1e3*x\n", base.sim.duration_s);
  auto curves = [&](int column, const char* what) {
    std::string plot;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      // Laws that track alike draw on top of each other: each its own colour and dash, the
      // first widest, so that every one stays visible where they coincide.
      plot += fmt::format("{}{} u {}:(mm(${})) w l lw {} dt {} lc rgb '{}' t {} noenhanced", i == 0 ? "" : ", ",
                          gnuplot_quote(cases[i].timeseries), kT, column,
                          std::max(1.0, 2.6 - 0.4 * static_cast<double>(i)), i % 5 + 1, kColours[i % 8],
                          gnuplot_quote(what + cases[i].name));
    }
    return plot;
  };
  const char* terms[2][2] = {{"png", "set terminal pngcairo size 1200,700 enhanced font 'DejaVu Sans,12'"},
                             {"svg", "set terminal svg size 1200,700 enhanced font 'DejaVu Sans,12' background '#ffffff'"}};
  const std::string title = fmt::format("{} ({})", base.name, to_string(base.reference.type));
  for (const auto& t : terms) {
    s += fmt::format("{}\n", t[1]);
    s += fmt::format("set output {}\n", gnuplot_quote(pending_name(fmt::format("compare_tracking.{}", t[0]))));
    s += fmt::format("set title {} noenhanced\nset ylabel 'position [mm]'\nset key bottom right\n",
                     gnuplot_quote("Tracking, " + title));
    s += fmt::format("plot {} u {}:(mm(${})) w l lw 3 dt 2 lc rgb '#000000' t 'y_d', {}\nset output\n",
                     gnuplot_quote(cases.front().timeseries), kT, kYd, curves(kY, "y, "));
    s += fmt::format("set output {}\n", gnuplot_quote(pending_name(fmt::format("compare_error.{}", t[0]))));
    s += fmt::format("set title {} noenhanced\nset ylabel 'e = y_d - y [mm]'\nset key top right\n",
                     gnuplot_quote("Tracking error, " + title));
    s += fmt::format("plot {}\nset output\n", curves(kE, ""));
    s += fmt::format("set output {}\n", gnuplot_quote(pending_name(fmt::format("compare_control.{}", t[0]))));
    // The limits with a margin, so that a trace at the limit is not cut by the frame, and the
    // legend right of the plot, off the traces.
    const double lo = base.plant.spool.lower_m * 1e3;
    const double hi = base.plant.spool.upper_m * 1e3;
    const double margin = 0.12 * (hi - lo);
    s += fmt::format("set title {} noenhanced\nset ylabel 'sat(u) [mm]'\nset yrange [{}:{}]\n"
                     "set key outside right top vertical\n",
                     gnuplot_quote("Spool position applied, sat(u), " + title), lo - margin, hi + margin);
    s += fmt::format("plot {}, {} w l dt 2 lc rgb '#7f7f7f' t 'spool limits', {} w l dt 2 lc rgb '#7f7f7f' notitle\n"
                     "set output\nset autoscale y\n",
                     curves(kUsat, ""), lo, hi);
  }
  return s;
}

struct CaseRow {
  std::string name;
  std::string status;
  double max_e, rms_e, iae, e_f, energy, sat, chatter;
  WorstMove moves;  // the step-response metrics, worst over the moves (NaN: none)
};

bool any_moves(const std::vector<CaseSummary>& cases) {
  return std::any_of(cases.begin(), cases.end(), [](const CaseSummary& c) { return !c.outcome.metrics.moves.empty(); });
}

std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : ""; }

CaseRow row_of(const CaseSummary& c) {
  const auto& m = c.outcome.metrics;
  return {c.name,
          std::string(to_string(c.outcome.sim.status)),
          m.max_abs_error_m,
          m.rms_error_m,
          m.iae_m_s,
          m.final_cycle.max_abs_error_m,
          m.control_energy_m2_s,
          m.saturation_time_fraction,
          m.chattering_index,
          worst_move(m.moves)};
}

}  // namespace

std::vector<std::string> scenario_labels(const std::vector<std::filesystem::path>& files) {
  std::vector<std::string> labels;
  for (const auto& f : files) labels.push_back(f.stem().string());
  const auto count = [&](const std::string& l) { return std::count(labels.begin(), labels.end(), l); };
  std::vector<std::string> out = labels;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (count(labels[i]) > 1) {
      const std::string parent = std::filesystem::absolute(files[i]).parent_path().filename().string();
      out[i] = parent.empty() ? labels[i] : parent + "_" + labels[i];
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::size_t same = 0;
    for (std::size_t j = 0; j < i; ++j) same += out[j] == out[i] ? 1U : 0U;
    if (same > 0) out[i] += "_" + std::to_string(i + 1);
  }
  return out;
}

std::vector<std::string> experiment_differences(const Scenario& a, const Scenario& b) {
  // Each as its file without the laws' sections and the spreads, split at its [section]s.
  const auto sections = [](Scenario s) {
    s.name.clear();
    s.controller_type = {};
    s.controllers = {};
    s.uncertainty = {};
    std::vector<std::pair<std::string, std::string>> out;
    const std::string text = to_toml(s);
    std::size_t at = 0;
    while (at < text.size()) {
      std::size_t end = text.find("\n[", at);
      end = end == std::string::npos ? text.size() : end + 1;
      const std::string part = text.substr(at, end - at);
      const std::string head = part.rfind('[', 0) == 0 ? part.substr(1, part.find(']') - 1) : std::string();
      out.emplace_back(head, part);
      at = end;
    }
    return out;
  };
  const auto sa = sections(a);
  const auto sb = sections(b);
  std::vector<std::string> differ;
  for (const auto& [head, text] : sa) {
    const auto it = std::find_if(sb.begin(), sb.end(), [&](const auto& p) { return p.first == head; });
    if (it == sb.end() || it->second != text) differ.push_back(head.empty() ? "(top level)" : head);
  }
  for (const auto& [head, text] : sb) {
    const auto it = std::find_if(sa.begin(), sa.end(), [&](const auto& p) { return p.first == head; });
    if (it == sa.end()) differ.push_back(head.empty() ? "(top level)" : head);
  }
  return differ;
}

std::vector<ControllerType> parse_controller_list(const std::string& list) {
  std::vector<ControllerType> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    std::string name = list.substr(start, comma - start);
    name.erase(0, name.find_first_not_of(' '));
    name.erase(name.find_last_not_of(' ') + 1);
    const ControllerType t = parse_controller_type(name);  // throws with the list of names
    if (std::find(out.begin(), out.end(), t) != out.end()) {
      throw std::invalid_argument("controller \"" + name + "\" is listed twice");
    }
    out.push_back(t);
    start = comma + 1;
  }
  return out;
}

std::string comparison_markdown(const std::vector<CaseSummary>& cases) {
  std::string t =
      "| controller | max \\|e\\| [mm] | RMS e [mm] | IAE [mm·s] | e_F [mm] | ∫u² dt [mm²·s] | saturated [%] | "
      "chattering L2[Δū]/L2[ū] | status |\n|---|---|---|---|---|---|---|---|---|\n";
  // A case of a scenario file is named by its label, and its law follows.
  const auto shown = [](const CaseSummary& c) {
    return c.name == c.controller ? c.name : fmt::format("{} ({})", c.name, c.controller);
  };
  for (const auto& c : cases) {
    const CaseRow r = row_of(c);
    t += fmt::format("| {} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4g} | {:.2f} | {:.4f} | {} |\n", shown(c),
                     r.max_e * 1e3, r.rms_e * 1e3, r.iae * 1e3, r.e_f * 1e3, r.energy * 1e6, r.sat * 100.0,
                     r.chatter, r.status);
  }
  if (any_moves(cases)) {
    t += fmt::format("\nStep response, worst over the {} moves (settling band {} %; \"-\": a move that never "
                     "rose or settled):\n\n| controller | rise 10-90 % [s] | overshoot [%] | settling [s] | "
                     "\\|e_ss\\| [mm] |\n|---|---|---|---|---|\n",
                     cases.front().outcome.metrics.moves.size(), cases.front().scenario.settling_band * 100.0);
    for (const auto& c : cases) {
      const CaseRow r = row_of(c);
      t += fmt::format("| {} | {} | {} | {} | {} |\n", shown(c), seconds_or_dash(r.moves.rise_time_s),
                       std::isfinite(r.moves.overshoot_percent) ? fmt::format("{:.2f}", r.moves.overshoot_percent) : "-",
                       seconds_or_dash(r.moves.settling_time_s),
                       std::isfinite(r.moves.abs_steady_state_error_m)
                           ? fmt::format("{:.4f}", r.moves.abs_steady_state_error_m * 1e3)
                           : "-");
    }
  }
  if (!cases.empty()) {
    const auto& f = cases.front().outcome.metrics.final_cycle;
    t += fmt::format("\ne_F: max |e| over the final cycle [{}, {}] s. Control energy and chattering are of the "
                     "applied spool sat(u); chattering is L2[Δū]/L2[ū] over the {} s output samples of sat(u) through an "
                     "anti-aliasing filter at their Nyquist rate.\n",
                     f.t0_s, f.t1_s, cases.front().scenario.sim.output_interval_s);
  }
  return t;
}

std::string comparison_csv(const std::vector<CaseSummary>& cases) {
  std::string t =
      "controller,max_abs_error_m,rms_error_m,iae_m_s,final_cycle_max_abs_error_m,control_energy_m2_s,"
      "saturation_time_fraction,chattering_index,status,rise_time_s,overshoot_percent,settling_time_s,"
      "abs_steady_state_error_m\n";
  for (const auto& c : cases) {
    const CaseRow r = row_of(c);
    t += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.name, r.max_e, r.rms_e, r.iae, r.e_f, r.energy,
                     r.sat, r.chatter, r.status, csv_number(r.moves.rise_time_s), csv_number(r.moves.overshoot_percent),
                     csv_number(r.moves.settling_time_s), csv_number(r.moves.abs_steady_state_error_m));
  }
  return t;
}

Comparison compare(const Scenario& base, const CompareOptions& o) {
  namespace fs = std::filesystem;
  OutputDir output(o.out_dir);
  const fs::path& dir = output.stage();  // everything is written here, then moved in as one set
  std::vector<CaseSpec> specs;
  const auto add = [&](const std::string& name, const Scenario& s) {
    ensure_writable_directory(dir / name);
    specs.push_back({name, s, dir / name / "timeseries.csv", name + "/" + table_file("timeseries", o.format), {}, {}});
  };
  if (!o.scenarios.empty()) {
    for (const auto& c : o.scenarios) add(c.label, c.scenario);
  } else {
    for (const auto type : o.controllers) {
      Scenario s = base;
      s.controller_type = type;
      add(std::string(to_string(type)), s);
    }
  }
  auto runs = run_cases(specs, o.threads);
  Comparison out;
  for (const auto& r : runs) out.cases.push_back(r.summary);
  out.table_markdown = comparison_markdown(out.cases);
  nlohmann::json study{{"study", "compare"}, {"scenario", base.name}};
  if (!o.scenarios.empty()) {
    study["scenario"] = nullptr;
    study["scenarios"] = nlohmann::json::array();
    for (const auto& c : o.scenarios) study["scenarios"].push_back({{"label", c.label}, {"name", c.scenario.name}});
  }
  const std::string extra = study.dump();
  commit_cases(runs, dir / "summary.json", extra);
  write_file_atomically(dir / "table.md", out.table_markdown);
  write_file_atomically(dir / "table.csv", comparison_csv(out.cases));
  if (o.figures) {
    std::vector<std::string> files;
    for (const char* f : {"compare_tracking", "compare_error", "compare_control"}) {
      files.push_back(fmt::format("{}.png", f));
      files.push_back(fmt::format("{}.svg", f));
    }
    try {
      run_gnuplot(dir, "figures.gp", figures_script(out.cases, o.scenarios.empty() ? base : o.scenarios.front().scenario),
                  files);
      out.figures = files;
    } catch (const std::runtime_error& e) {
      out.figure_error = e.what();  // all or nothing: the directory keeps what it had
      return out;
    }
  }
  apply_table_format(dir, o.format);
  output.commit();
  out.written = true;
  return out;
}

}  // namespace ehs::io
