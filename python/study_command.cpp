// ehsctl.reproduce(): the paper's study as `ehsctl reproduce` writes it, returned as both
// cases' metrics, the error table and the paths of the figures.
#include <filesystem>
#include <string>

#include "bindings.hpp"
#include "ehs/io/reproduce.hpp"
#include "ehs/io/summary.hpp"

namespace ehs::bindings {

ReproductionResult reproduce(const std::string& out_dir, py::handle scenario_obj, py::handle overrides, bool figures,
                             unsigned threads) {
  namespace fs = std::filesystem;
  if (out_dir.empty()) raise(PyExc_ValueError, "out_dir must name a directory, got an empty string");
  if (threads < 1 || threads > 2) raise(PyExc_ValueError, "threads must be 1 or 2, got " + std::to_string(threads));
  const Scenario base = to_scenario(scenario_obj, overrides).scenario();
  const fs::path dir(out_dir);
  // As `ehsctl reproduce` does: refuse before running anything.
  check_output_dir(dir.string(), figures);
  io::Reproduction rep;
  {
    const py::gil_scoped_release no_gil;
    rep = io::reproduce(base, {dir, figures, threads});
  }
  ReproductionResult out;
  out.out_dir = dir.string();
  bool all_ok = true;
  for (const auto& c : rep.cases) {
    py::dict d;
    d["controller"] = c.controller;
    d["status"] = std::string(io::to_string(c.outcome.sim.status));
    d["t_end_s"] = c.outcome.sim.t_end_s;
    d["steps"] = c.outcome.sim.steps;
    d["wall_time_s"] = c.wall_time_s;
    d["metrics"] = metrics_dict(c.outcome.metrics);
    out.cases[py::str(c.name)] = d;
    all_ok = all_ok && c.outcome.sim.status == SimStatus::ok;
  }
  out.status = all_ok ? "ok" : "diverged";
  for (const auto& c : rep.cases) {
    if (c.outcome.sim.status == SimStatus::fault) out.status = "fault";
  }
  out.table_markdown = rep.table_markdown;
  for (const auto& f : rep.figures) out.figures.append((dir / f).string());
  out.figure_error = rep.figure_error;
  if (!out.figure_error.empty()) {
    raise(PyExc_RuntimeError, "ehsctl.reproduce: nothing is written (out_dir keeps what it had): the figures "
                              "failed: " + out.figure_error);
  }
  return out;
}

}  // namespace ehs::bindings
