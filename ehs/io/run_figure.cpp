#include "ehs/io/run_figure.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/core.h>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/io/gnuplot.hpp"

namespace ehs::io {

std::string run_figure_script(const Scenario& scenario, const std::string& csv, const std::string& header) {
  std::vector<std::string> names;
  std::stringstream ss(header);
  for (std::string n; std::getline(ss, n, ',');) names.push_back(n);
  // gnuplot's column of a name, 1-based; 0 when absent.
  const auto column = [&](std::string_view name) {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? std::size_t{0} : static_cast<std::size_t>(it - names.begin()) + 1;
  };
  for (const auto name : kRunFigureColumns) {
    if (column(name) == 0) {
      throw std::invalid_argument(fmt::format(
          "--plot draws t, y, y_d, e, u_sat and p_L, but the CSV has no column '{}'; add it to --columns", name));
    }
  }
  const double lo = scenario.plant.spool.lower_m * 1e3;
  const double hi = scenario.plant.spool.upper_m * 1e3;
  const double margin = 0.2 * (hi - lo);  // room for the legend above the upper limit
  const std::string data = gnuplot_quote(csv);
  std::string body;
  body += fmt::format("set multiplot layout 4,1 title {} noenhanced\n",
                      gnuplot_quote(fmt::format("ehsctl run: {} ({})", scenario.name, to_string(scenario.controller_type))));
  body += "set lmargin 12\nset rmargin 4\nset format x ''\nunset xlabel\n";
  body += fmt::format("set ylabel 'position [mm]'\nset key bottom right\n"
                      "plot {0} u {1}:(mm(${2})) w l lw 2.5 dt 2 lc rgb '#000000' t 'y_d', "
                      "'' u {1}:(mm(${3})) w l lw 1.5 lc rgb '#1f77b4' t 'y'\n",
                      data, column("t"), column("y_d"), column("y"));
  body += fmt::format("set ylabel 'e = y_d - y [mm]'\nunset key\nplot {0} u {1}:(mm(${2})) w l lw 1.5 lc rgb '#d62728'\n",
                      data, column("t"), column("e"));
  std::string spool = fmt::format("plot {0} u {1}:(mm(${2})) w l lw 1.5 lc rgb '#ff7f0e' t 'sat(u)'", data,
                                  column("t"), column("u_sat"));
  if (column("x_v") != 0) {
    spool += fmt::format(", '' u {}:(mm(${})) w l lw 1 lc rgb '#2ca02c' t 'x_v (metering spool)'", column("t"),
                         column("x_v"));
  }
  body += fmt::format("set ylabel 'spool [mm]'\nset key inside top right horizontal samplen 1.5\nset yrange [{}:{}]\n"
                      "{}, {} w l dt 2 lc rgb '#7f7f7f' t 'limits', {} w l dt 2 lc rgb '#7f7f7f' notitle\n"
                      "set autoscale y\nunset key\n",
                      lo - margin, hi + margin, spool, lo, hi);
  body += fmt::format("set format x '%g'\nset xlabel 't [s]'\nset ylabel 'p_L [bar]'\n"
                      "plot {0} u {1}:(${2}/1e5) w l lw 1.5 lc rgb '#9467bd'\nunset multiplot\n",
                      data, column("t"), column("p_L"));
  std::string s = "# The quick look of ehsctl run --plot (SI units in the CSV; plotted in s, mm and bar).\n"
                  "# Run again with: gnuplot run.gp\n";
  s += "set datafile separator ','\nset grid lw 0.5 lc rgb '#d0d0d0'\nset key box opaque samplen 2.5\nmm(x) = 1e3*x\n";
  s += fmt::format("set xrange [0:{}]\n", scenario.sim.duration_s);
  const char* terms[2][2] = {{"png", "set terminal pngcairo size 1100,1000 enhanced font 'DejaVu Sans,11'"},
                             {"svg", "set terminal svg size 1100,1000 enhanced font 'DejaVu Sans,11' background '#ffffff'"}};
  for (const auto& t : terms) {
    s += fmt::format("{}\nset output {}\n{}set output\n", t[1], gnuplot_quote(pending_name(fmt::format("run.{}", t[0]))),
                     body);
  }
  return s;
}

std::vector<std::string> write_run_figure(const std::filesystem::path& dir, const Scenario& scenario) {
  std::ifstream in(dir / "timeseries.csv");
  std::string header;
  if (!std::getline(in, header)) throw std::runtime_error("--plot: " + (dir / "timeseries.csv").string() + " is empty");
  const std::vector<std::string> figures = {"run.png", "run.svg"};
  run_gnuplot(dir, "run.gp", run_figure_script(scenario, "timeseries.csv", header), figures);
  return figures;
}

}  // namespace ehs::io
