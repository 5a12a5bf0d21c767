#include "ehs/core/model/load.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace ehs {

namespace {
constexpr LoadType kLoadTypes[] = {LoadType::constant, LoadType::step, LoadType::sinusoid, LoadType::csv};
}

std::string_view to_string(LoadType type) noexcept {
  switch (type) {
    case LoadType::constant: return "constant";
    case LoadType::step: return "step";
    case LoadType::sinusoid: return "sinusoid";
    case LoadType::csv: return "csv";
  }
  return "constant";
}

LoadType parse_load_type(std::string_view name) {
  for (const auto t : kLoadTypes) {
    if (to_string(t) == name) return t;
  }
  std::string text("load \"");
  text.append(name).append("\": must be \"constant\", \"step\", \"sinusoid\" or \"csv\"");
  throw std::invalid_argument(text);
}

void LoadProfile::set_table(std::vector<double> t_s, std::vector<double> force_n, std::vector<std::size_t> lines) {
  check::Problems problems;
  validate_samples(problems, kLoadTableRole, file, t_s, force_n, lines);
  problems.throw_if_any();
  table = std::make_shared<const Table>(
      Table{SampledCurve(std::move(t_s), std::move(force_n), interpolation, kLoadTableRole), std::move(lines)});
  type = LoadType::csv;
}

void LoadProfile::validate(check::Problems& problems) const {
  problems.finite("load.step_n", step_n);
  problems.non_negative("load.step_time_s", step_time_s);
  problems.finite("load.amplitude_n", amplitude_n);
  problems.non_negative("load.frequency_hz", frequency_hz);
  if (type != LoadType::csv) return;
  if (!table) {
    if (file.empty()) {  // "load.type = "csv" needs the CSV file of t, F_L"
      validate_samples(problems, kLoadTableRole, file, {}, {}, {});
    } else {
      std::string shown(1, '"');
      shown.append(file).append(1, '"');
      problems.add_text("load.file", shown, "its samples were not read (ehs::io reads them with the scenario)");
    }
    return;
  }
  if (table->curve.interpolation() != interpolation) {
    std::string text("the samples were interpolated as \"");
    text.append(to_string(table->curve.interpolation())).append("\"; set the table again after changing it");
    problems.add_text("load.interpolation", std::string(1, '"').append(to_string(interpolation)).append(1, '"'),
                      text);
  }
}

void LoadProfile::validate() const { check::throw_if_invalid(*this); }

void LoadProfile::validate_horizon(check::Problems& problems, double duration_s) const {
  if (type == LoadType::csv && table) {
    validate_samples_horizon(problems, kLoadTableRole, file, table->curve.times(), table->lines, duration_s);
  }
}

}  // namespace ehs
