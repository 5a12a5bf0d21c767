#include "ehs/io/paper_study.hpp"

#include <array>
#include <string_view>

#include "ehs/io/scenario_schema.hpp"

namespace ehs::io {

std::optional<double> paper_window_error_m(const Scenario& scenario) {
  static constexpr std::array<std::string_view, 7> kStudy = {"plant", "valve", "controller", "reference",
                                                            "initial_state", "load", "sensor"};
  static constexpr std::array<std::string_view, 1> kCase = {"controller.nn_enabled"};
  if (!same_values(scenario, paper_scenario(true), kStudy, kCase)) return std::nullopt;
  return scenario.config<RobustNnConfig>().nn_enabled ? kPaperWindowErrorProposedM : kPaperWindowErrorWithoutNnM;
}

}  // namespace ehs::io
