#include "ehs/tune/tune_section.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

#include <fmt/core.h>
#include <toml++/toml.h>

#include "ehs/io/scenario_file.hpp"

namespace ehs::tune {

namespace {

std::string where(const std::string& file, const toml::source_region& r) {
  return r.begin.line == 0 ? file : fmt::format("{}:{}:{}", file, r.begin.line, r.begin.column);
}

}  // namespace

TuneSection read_tune_section(const std::filesystem::path& path) {
  const std::string file = path.string();
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error&) {
    return {};  // the scenario parser has reported it
  }
  TuneSection out;
  const toml::node* node = root.get(io::kTuneSection);
  if (node == nullptr) return out;
  std::vector<io::Diagnostic> problems;
  auto fail = [&](const toml::node& n, const std::string& key, const std::string& text) {
    problems.push_back({where(file, n.source()), key, text});
  };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> lines;  // (line, column) of each gain
  const toml::table* tune = node->as_table();
  if (tune == nullptr) return out;  // reported by the scenario parser
  for (auto&& [k, n] : *tune) {
    const std::string key(k.str());
    const std::string full = "tune." + key;
    if (key == "objective") {
      if (const auto* s = n.as_string(); s != nullptr && !s->get().empty()) {
        out.objective = s->get();
      } else {
        fail(n, full, "tune.objective must be a non-empty string, e.g. objective = \"rms_error_m\"");
      }
    } else if (key == "loop_at") {
      if (const auto* s = n.as_string(); s != nullptr && !s->get().empty()) {
        out.loop_at = s->get();
      } else {
        fail(n, full, "tune.loop_at must be a non-empty string, e.g. loop_at = \"y=0.03,v=0\"");
      }
    } else if (key == "constraints") {
      const auto* arr = n.as_array();
      if (arr == nullptr) {
        fail(n, full, "tune.constraints must be an array of strings, e.g. constraints = [\"chattering <= 0.05\"]");
        continue;
      }
      for (const auto& item : *arr) {
        if (const auto* s = item.as_string(); s != nullptr) {
          out.constraints.push_back(s->get());
        } else {
          fail(item, full, "each of tune.constraints must be a string, e.g. \"saturation_time_fraction <= 0.2\"");
        }
      }
    } else if (key == "gains") {
      const auto* gains = n.as_table();
      if (gains == nullptr) {
        fail(n, full, "tune.gains must be a table of KEY = [LOWER, UPPER], e.g. [tune.gains] \"controller.k_e\" = [0.1, 100.0]");
        continue;
      }
      auto one = [&](const std::string& gain, const toml::node& value) {
        const auto* arr = value.as_array();
        const bool pair = arr != nullptr && arr->size() == 2 && (*arr)[0].is_number() && (*arr)[1].is_number();
        if (!pair) {
          fail(value, "tune.gains." + gain, fmt::format("tune.gains: \"{}\" must be [LOWER, UPPER], two numbers", gain));
          return;
        }
        out.gains.push_back({gain, (*arr)[0].value<double>().value_or(0.0), (*arr)[1].value<double>().value_or(0.0),
                             where(file, value.source())});
        lines.emplace_back(value.source().begin.line, value.source().begin.column);
      };
      for (auto&& [gk, gv] : *gains) {
        const std::string g(gk.str());
        if (const auto* sub = gv.as_table(); sub != nullptr) {  // controller.k_e = [...] without quotes
          for (auto&& [k2, v2] : *sub) one(g + "." + std::string(k2.str()), v2);
        } else {
          one(g, gv);
        }
      }
    } else {
      problems.push_back({where(file, k.source()), full,
                          fmt::format("tune.{}: unknown key; [tune] holds objective, constraints, loop_at and [tune.gains]", key)});
    }
  }
  if (!problems.empty()) throw io::ScenarioError(std::move(problems));
  // toml++ keeps a table's keys sorted; the gains are listed as the file lists them.
  std::vector<std::size_t> order(out.gains.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return lines[a] < lines[b]; });
  std::vector<GainRequest> sorted;
  for (const std::size_t i : order) sorted.push_back(out.gains[i]);
  out.gains = std::move(sorted);
  return out;
}

}  // namespace ehs::tune
