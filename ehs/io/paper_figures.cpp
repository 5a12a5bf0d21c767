#include "ehs/io/paper_figures.hpp"

#include <algorithm>
#include <array>

#include <fmt/core.h>

#include "ehs/core/sim/timeseries_columns.hpp"

#include "ehs/io/gnuplot.hpp"

namespace ehs::io {

namespace {

// Columns of timeseries.csv (1-based, gnuplot's numbering).
constexpr int kT = gnuplot_column("t"), kY = gnuplot_column("y"), kYd = gnuplot_column("y_d"),
              kE = gnuplot_column("e"), kU = gnuplot_column("u"), kUsat = gnuplot_column("u_sat"),
              kWhat = gnuplot_column("w_hat");

struct Figure {
  const char* name;
  const char* body;  // gnuplot commands; P and W name the proposed and without-NN CSVs
};

}  // namespace

std::vector<std::string> paper_figure_files() {
  std::vector<std::string> files;
  for (int i = 1; i <= 7; ++i) {
    files.push_back(fmt::format("fig{}.png", i));
    files.push_back(fmt::format("fig{}.svg", i));
  }
  return files;
}

std::string paper_figures_script(const PaperFigureInputs& in) {
  const double ul = in.spool.lower_m * 1e3;
  const double uu = in.spool.upper_m * 1e3;
  std::string s;
  s += "# Figures 1-7 of \"Robust Control of Electro-Hydraulic Systems Subject to Input Constraints\",\n";
  s += "# drawn by ehsctl reproduce from the two cases' timeseries.csv (SI units; plotted in s and mm).\n";
  s += "# Run again with: gnuplot figures.gp\n";
  s += "set datafile separator ','\n";
  s += fmt::format("P = {}\nW = {}\n", gnuplot_quote(in.proposed_csv), gnuplot_quote(in.without_nn_csv));
  s += fmt::format("ul = {}\nuu = {}\nT = {}\n", ul, uu, in.duration_s);
  s += "set grid lw 0.5 lc rgb '#d0d0d0'\nset border lw 1\nset key box opaque samplen 2.5\n";
  s += "set xlabel 't [s]'\nset xrange [0:T]\n";
  s += "cN = '#1f77b4'; cW = '#d62728'; cR = '#000000'; cU = '#ff7f0e'; cL = '#7f7f7f'\n";
  s += "mm(x) = 1e3*x\n";

  const std::string limits = fmt::format(
      "ul w l dt 2 lw 1.5 lc rgb cL t 'spool limits u_l = {:.1f} mm, u_u = {:+.1f} mm', uu w l dt 2 lw 1.5 lc rgb cL notitle",
      ul, uu);
  // Figures 1, 2 (proposed: data P, colour cN) and 4, 5 (without NN: W, cW) have one form each.
  auto tracking = [](int number, const char* data, const char* colour, const char* which) {
    return fmt::format("set title 'Figure {0}: position tracking, {1}'\n"
                       "set ylabel 'position [mm]'\nset key bottom right\n"
                       "plot {2} u {4}:(mm(${5})) w l lw 3 dt 2 lc rgb cR t 'y_d (reference)', "
                       "'' u {4}:(mm(${6})) w l lw 1.5 lc rgb {3} t 'y (piston)'\n",
                       number, which, data, colour, kT, kYd, kY);
  };
  auto control = [&limits](int number, const char* data, const char* colour, const char* which) {
    return fmt::format("set title 'Figure {0}: control signal u and sat(u), {1}'\n"
                       "set ylabel 'spool position [mm]'\nset key top right\n"
                       "plot {2} u {4}:(mm(${5})) w l lw 1 lc rgb cU t 'u (commanded)', "
                       "'' u {4}:(mm(${6})) w l lw 2 lc rgb {3} t 'sat(u) (applied)', {7}\n",
                       number, which, data, colour, kT, kU, kUsat, limits);
  };
  std::vector<std::pair<std::string, std::string>> figures;
  figures.emplace_back("fig1", tracking(1, "P", "cN", "proposed controller (with the NN term)"));
  figures.emplace_back("fig2", control(2, "P", "cN", "proposed controller"));
  figures.emplace_back(
      "fig3", fmt::format("set title 'Figure 3: NN weight estimate, proposed controller (eq. 27)'\n"
                          "set ylabel 'weight estimate ŵ [m·√Pa]'\nset key top right\n"
                          "plot P u {0}:{1} w l lw 2 lc rgb cN t 'ŵ(t)'\n",
                          kT, kWhat));
  figures.emplace_back("fig4", tracking(4, "W", "cW", "without the NN term"));
  figures.emplace_back("fig5", control(5, "W", "cW", "without the NN term"));
  std::string paper_lines;
  if (in.paper_proposed_m > 0.0 && in.paper_without_nn_m > 0.0) {
    paper_lines = fmt::format(
        ", {0} w l dt 3 lw 1.5 lc rgb cN t 'paper max |e|, with NN: {0:.2f} mm', -{0} w l dt 3 lw 1.5 lc rgb cN notitle"
        ", {1} w l dt 3 lw 1.5 lc rgb cW t 'paper max |e|, without NN: {1:.2f} mm', -{1} w l dt 3 lw 1.5 lc rgb cW notitle",
        in.paper_proposed_m * 1e3, in.paper_without_nn_m * 1e3);
  }
  // Figure 6: the whole run, and a zoom on the window when there is one (the paper's lines
  // only on the paper's own window).
  const std::string whole = fmt::format("plot P u {0}:(mm(${1})) w l lw 1.5 lc rgb cN t 'with NN (proposed)', "
                                        "W u {0}:(mm(${1})) w l lw 1.5 lc rgb cW t 'without NN'\n",
                                        kT, kE);
  if (in.zoom) {
    const bool paper_window = in.zoom->t0_s == 22.0 && in.zoom->t1_s == 23.0;
    figures.emplace_back(
        "fig6", fmt::format("set multiplot layout 2,1 title 'Figure 6: tracking error e = y_d - y of both cases'\n"
                            "set title 'whole run'\nset ylabel 'e [mm]'\nset key top right\n{0}"
                            "set title 'zoom on {1} [{2}, {3}] s'\nset xrange [{2}:{3}]\n"
                            "set key inside center right\n"
                            "plot P u {4}:(mm(${5})) w l lw 2 lc rgb cN t 'with NN (proposed)', "
                            "W u {4}:(mm(${5})) w l lw 2 lc rgb cW t 'without NN'{6}\n"
                            "unset multiplot\nset xrange [0:T]\n",
                            whole, paper_window ? "the paper''s window" : "the metrics window", in.zoom->t0_s,
                            in.zoom->t1_s, kT, kE, paper_window ? paper_lines : std::string()));
  } else {
    figures.emplace_back("fig6", "set title 'Figure 6: tracking error e = y_d - y of both cases'\n"
                                 "set ylabel 'e [mm]'\nset key top right\n" + whole);
  }
  // Figure 7's lower panel: 2 s either side of the window, or the last quarter of the run.
  const double z0 = in.zoom ? std::max(0.0, in.zoom->t0_s - 2.0) : 0.75 * in.duration_s;
  const double z1 = in.zoom ? std::min(in.duration_s, in.zoom->t1_s + 2.0) : in.duration_s;
  // One legend (in the lower panel's empty half) serves both panels: same styles.
  figures.emplace_back(
      "fig7", fmt::format("set multiplot layout 2,1 title 'Figure 7: control signals of both cases'\n"
                          "set title 'applied spool position sat(u)'\nset ylabel 'sat(u) [mm]'\nunset key\n"
                          "plot P u {0}:(mm(${2})) w l lw 2 lc rgb cN t 'with NN (proposed)', "
                          "W u {0}:(mm(${2})) w l lw 1.5 lc rgb cW t 'without NN', {3}\n"
                          "set title 'commanded u over [{4}, {5}] s'\nset ylabel 'u [mm]'\n"
                          "set xrange [{4}:{5}]\nset key inside bottom right\n"
                          "plot P u {0}:(mm(${1})) w l lw 2 lc rgb cN t 'with NN (proposed)', "
                          "W u {0}:(mm(${1})) w l lw 1.5 lc rgb cW t 'without NN', {3}\n"
                          "unset multiplot\nset xrange [0:T]\nset key inside top right vertical\n",
                          kT, kU, kUsat, limits, z0, z1));

  const std::array<std::pair<const char*, const char*>, 2> terminals = {{
      {"png", "set terminal pngcairo size 1200,720 enhanced font 'DejaVu Sans,12' linewidth 1"},
      {"svg", "set terminal svg size 1200,720 enhanced font 'DejaVu Sans,12' linewidth 1 background '#ffffff'"},
  }};
  for (const auto& [name, body] : figures) {
    for (const auto& [ext, term] : terminals) {
      s += fmt::format("\n{}\nset output {}\n{}", term, gnuplot_quote(pending_name(name + "." + ext)), body);
      s += "set output\n";
    }
  }
  return s;
}

std::vector<std::string> render_paper_figures(const std::filesystem::path& dir, const PaperFigureInputs& in) {
  const auto files = paper_figure_files();
  run_gnuplot(dir, "figures.gp", paper_figures_script(in), files);
  return files;
}

}  // namespace ehs::io
