#include "ehs/io/reproduce.hpp"

#include <stdexcept>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "ehs/io/atomic_file.hpp"
#include "ehs/io/output_dir.hpp"
#include "ehs/io/paper_figures.hpp"
#include "ehs/io/paper_study.hpp"
#include "ehs/io/study.hpp"

namespace ehs::io {

namespace {

std::string mm_or_not_reached(std::optional<double> v) { return v ? fmt::format("{:.4f} mm", *v * 1e3) : "not reached"; }

// The error table, as Markdown (printed, and written to table.md).
std::string error_table(const std::vector<CaseRun>& runs, const ehs::Scenario& base) {
  const auto ours_with = paper_window_error(runs[0].summary);
  const auto ours_without = paper_window_error(runs[1].summary);
  const bool paper = paper_window_error_m(base).has_value();
  auto rel = [](std::optional<double> ours, double theirs) {
    return ours ? fmt::format("{:+.1f} %", (*ours - theirs) / theirs * 100.0) : std::string("-");
  };
  std::string t;
  t += "| case | max \\|e\\| over [22, 23] s, ehsctl | paper | ehsctl vs paper |\n";
  t += "|---|---|---|---|\n";
  if (paper) {
    t += fmt::format("| proposed (with the NN term) | {} | {:.2f} mm | {} |\n", mm_or_not_reached(ours_with),
                     kPaperWindowErrorProposedM * 1e3, rel(ours_with, kPaperWindowErrorProposedM));
    t += fmt::format("| without the NN term | {} | {:.2f} mm | {} |\n", mm_or_not_reached(ours_without),
                     kPaperWindowErrorWithoutNnM * 1e3,
                     rel(ours_without, kPaperWindowErrorWithoutNnM));
  } else {
    t += fmt::format("| proposed (with the NN term) | {} | n/a | - |\n", mm_or_not_reached(ours_with));
    t += fmt::format("| without the NN term | {} | n/a | - |\n", mm_or_not_reached(ours_without));
  }
  const std::string ours_imp =
      ours_with && ours_without ? fmt::format("{:.2f} %", improvement(*ours_with, *ours_without) * 100.0)
                                : std::string("-");
  const std::string diff =
      ours_with && ours_without && paper
          ? fmt::format("{:+.2f} points",
                        (improvement(*ours_with, *ours_without) - kPaperImprovement) * 100.0)
          : std::string("-");
  t += fmt::format("| improvement from the NN term | {} | {} | {} |\n", ours_imp,
                   paper ? fmt::format("{:.2f} %", kPaperImprovement * 100.0) : "n/a", diff);
  if (!paper) t += "\nThe scenario's plant, valve, gains or reference differ from the paper's, so its numbers are not shown.\n";
  return t;
}

std::string comparison_json(const std::vector<CaseRun>& runs, const ehs::Scenario& base) {
  using nlohmann::json;
  json cases = json::array();
  const double paper_values[2] = {kPaperWindowErrorProposedM, kPaperWindowErrorWithoutNnM};
  const bool paper = paper_window_error_m(base).has_value();
  std::optional<double> ours[2];
  for (int i = 0; i < 2; ++i) {
    ours[i] = paper_window_error(runs[static_cast<std::size_t>(i)].summary);
    json c = {{"name", runs[static_cast<std::size_t>(i)].summary.name}};
    c["max_abs_error_m"] = ours[i] ? json(*ours[i]) : json(nullptr);
    c["paper_max_abs_error_m"] = paper ? json(paper_values[i]) : json(nullptr);
    c["relative_difference"] =
        ours[i] && paper ? json((*ours[i] - paper_values[i]) / paper_values[i]) : json(nullptr);
    cases.push_back(c);
  }
  json imp = {{"ours", ours[0] && ours[1] ? json(improvement(*ours[0], *ours[1])) : json(nullptr)},
              {"paper", paper ? json(kPaperImprovement) : json(nullptr)}};
  return json{{"paper_comparison",
               {{"window_s", {kPaperWindow.t0_s, kPaperWindow.t1_s}},
                {"comparable", paper},
                {"cases", cases},
                {"improvement", imp}}}}
      .dump();
}

}  // namespace

Reproduction reproduce(const Scenario& base, const ReproduceOptions& o) {
  namespace fs = std::filesystem;
  OutputDir output(o.out_dir);
  const fs::path& dir = output.stage();  // everything is written here, then moved in as one set
  ensure_writable_directory(dir / "proposed");
  ensure_writable_directory(dir / "without_nn");
  std::vector<CaseSpec> specs;
  for (const auto& s : paper_cases(base)) {
    specs.push_back({s.name, s, dir / s.name / "timeseries.csv", s.name + "/" + table_file("timeseries", o.format), {}, {}});
  }
  auto runs = run_cases(specs, o.threads);
  commit_cases(runs, dir / "summary.json", comparison_json(runs, base));
  Reproduction out;
  out.table_markdown = error_table(runs, base);
  write_file_atomically(dir / "table.md", out.table_markdown);
  for (const auto& r : runs) out.cases.push_back(r.summary);
  if (o.figures) {
    PaperFigureInputs in;
    in.spool = base.plant.spool;
    in.duration_s = base.sim.duration_s;
    in.zoom = base.windows.empty() ? std::nullopt : std::optional<TimeWindow>(base.windows.front());
    if (paper_window_error_m(base)) {
      in.paper_proposed_m = kPaperWindowErrorProposedM;
      in.paper_without_nn_m = kPaperWindowErrorWithoutNnM;
    }
    try {
      out.figures = render_paper_figures(dir, in);
    } catch (const std::runtime_error& e) {
      // All or nothing: without its figures the study is not written, and the directory keeps
      // its previous contents.
      out.figure_error = e.what();
      return out;
    }
  }
  apply_table_format(dir, o.format);
  output.commit();
  out.written = true;
  return out;
}

}  // namespace ehs::io
