#include "ehs/io/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <variant>

#include <fmt/core.h>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/control/single_precision.hpp"
#include "ehs/core/reference/reference.hpp"
#include "ehs/io/table.hpp"

namespace ehs::io {

namespace {

/// A line's cells, without the spaces around them and a Windows line end.
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out = split_csv_line(line);
  for (std::string& cell : out) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
  }
  return out;
}

}  // namespace

std::vector<ReplayRow> read_sensor_trajectory(const std::filesystem::path& file, const Scenario& scenario) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot be read", file.string()));
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(fmt::format("{}: empty; it needs a header row", file.string()));
  const std::vector<std::string> header = split_csv(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col.emplace(header[i], i);
  const auto need = [&](const char* name) {
    const auto it = col.find(name);
    if (it == col.end()) {
      throw std::invalid_argument(fmt::format(
          "{}: no column '{}'; a sensor trajectory has t [s], y [m], y_dot [m/s] and p_L [Pa] (and may have y_d, "
          "dy_d, ddy_d, dddy_d)",
          file.string(), name));
    }
    return it->second;
  };
  const std::size_t ct = need("t"), cy = need("y"), cv = need("y_dot"), cp = need("p_L");
  const char* ref_names[] = {"y_d", "dy_d", "ddy_d", "dddy_d"};
  std::optional<std::size_t> cr[4];
  for (int k = 0; k < 4; ++k) {
    if (const auto it = col.find(ref_names[k]); it != col.end()) cr[k] = it->second;
  }
  const Reference reference(scenario.reference);
  std::vector<ReplayRow> rows;
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split_csv(line);
    const auto number = [&](std::size_t c) {
      const std::string& name = header[c];
      if (c >= cells.size()) {
        throw std::invalid_argument(fmt::format("{}:{}: column '{}' is missing ({} cells, the header has {})",
                                                file.string(), line_no, name, cells.size(), header.size()));
      }
      const std::string& text = cells[c];
      char* end = nullptr;
      const double x = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(x)) {
        throw std::invalid_argument(
            fmt::format("{}:{}: column '{}': '{}' is not a finite number", file.string(), line_no, name, text));
      }
      return x;
    };
    ReplayRow r;
    r.t_s = number(ct);
    if (!rows.empty() && !(r.t_s > rows.back().t_s)) {
      throw std::invalid_argument(fmt::format("{}:{}: column 't': {} does not increase (the row before has {})",
                                              file.string(), line_no, r.t_s, rows.back().t_s));
    }
    r.m = {number(cy), number(cv), number(cp)};
    r.ref = reference.sample(r.t_s);
    double* ref_fields[] = {&r.ref.y_m, &r.ref.dy_m_s, &r.ref.ddy_m_s2, &r.ref.dddy_m_s3};
    for (int k = 0; k < 4; ++k) {
      if (cr[k]) *ref_fields[k] = number(*cr[k]);
    }
    rows.push_back(r);
  }
  if (rows.empty()) throw std::invalid_argument(fmt::format("{}: no rows after the header", file.string()));
  // One update a row advances the law's states by T_s: rows at another rate would give the law
  // another period than the log's, and u that no controller on that rig computed.
  if (rows.size() >= 2) {
    std::vector<double> gaps;
    for (std::size_t i = 1; i < rows.size(); ++i) gaps.push_back(rows[i].t_s - rows[i - 1].t_s);
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
    const double gap = gaps[gaps.size() / 2];
    const double ts = scenario.sim.sample_time_s;
    if (std::abs(gap / ts - 1.0) > 0.01) {
      throw std::invalid_argument(fmt::format(
          "{}: the rows are {:g} s apart (the median), but simulation.sample_time_s = {:g} s: the law updates once a "
          "row with dt = T_s. Give --set simulation.sample_time_s={:g} to replay at the log's rate, or record the "
          "log every T_s",
          file.string(), gap, ts, gap));
    }
    // A dropped sample (or a doubled one) would hide a period from the law, or add one.
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const double d = rows[i].t_s - rows[i - 1].t_s;
      if (std::abs(d / ts - 1.0) > 0.5) {
        throw std::invalid_argument(fmt::format(
            "{}: row {} (t = {:g} s) is {:g} s after the row before, where the rows are every {:g} s: a dropped or "
            "doubled sample, which the law, updated once a row with dt = T_s, would not see; cut the log there, or "
            "fill the gap",
            file.string(), i + 1, rows[i].t_s, d, ts));
      }
    }
  }
  return rows;
}

ReplayResult replay(const Scenario& scenario, const std::vector<ReplayRow>& rows, bool single_precision) {
  ReplayResult out;
  for (const StateInfo& s : scenario.controller_type.info().states) out.state_names.emplace_back(s.name);
  const double dt = scenario.sim.sample_time_s;
  const auto run = [&](auto& c) {
    for (const ReplayRow& r : rows) {
      out.u_m.push_back(c.update(r.m, r.ref, dt));
      out.fault.push_back(c.fault() ? 1 : 0);
      const auto& x = c.states();
      out.states.emplace_back(x.begin(), x.end());
    }
  };
  if (single_precision) {
    with_single_precision_law(scenario.controller_type, scenario.controllers, scenario.nominal(), run);
  } else {
    AnyController law = make_controller(scenario.controller_type, scenario.controllers, scenario.nominal());
    std::visit(run, law);
  }
  return out;
}

std::string replay_csv(const std::vector<ReplayRow>& rows, const ReplayResult& r) {
  std::string s = "t,u,fault";
  for (const std::string& n : r.state_names) s += "," + n;
  s += "\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    s += fmt::format("{:.17g},{:.17g},{}", rows[i].t_s, r.u_m[i], r.fault[i]);
    for (const double x : r.states[i]) s += fmt::format(",{:.17g}", x);
    s += "\n";
  }
  return s;
}

std::string replay_inputs_binary(const std::vector<ReplayRow>& rows) {
  std::string out;
  out.reserve(rows.size() * 7 * sizeof(double));
  for (const ReplayRow& r : rows) {
    const double v[7] = {r.m.y_m, r.m.v_m_s, r.m.p_L_pa, r.ref.y_m, r.ref.dy_m_s, r.ref.ddy_m_s2, r.ref.dddy_m_s3};
    out.append(reinterpret_cast<const char*>(v), sizeof(v));  // x86-64 and Cortex-M are both little-endian
  }
  return out;
}

}  // namespace ehs::io
