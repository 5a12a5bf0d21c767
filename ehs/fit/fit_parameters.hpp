#pragma once
/// \file What identification may estimate, by scenario key: the numbers of [plant] and [valve]
/// that ActuatorParams::describe tags estimable (plant_quantities.hpp) and the initial state
/// ([initial_state]). The spool limits are not: the log gives the spool position the valve
/// got, after saturation, so they never enter the model it is fitted to.
///
/// How each is searched: a parameter tagged log_scale, with a positive prior, as its
/// logarithm, so that it stays positive and a factor of two is the same step at any scale;
/// any other as itself, scaled by its size, within the bounds the schema allows.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/validation.hpp"
#include "ehs/fit/log_effects.hpp"
#include "ehs/fit/plant_quantities.hpp"

namespace ehs::fit {

/// The default of `--estimate`: the numbers of Table I that a datasheet rarely gives (with two
/// chambers, plant.internal_leakage_m3_s_pa in place of plant.leakage_m3_s_pa: plan_identify).
inline constexpr std::string_view kDefaultEstimateKeys =
    "plant.mass_kg,plant.damping_n_s_m,plant.bulk_modulus_pa,plant.leakage_m3_s_pa,valve.discharge_coeff";

enum class Transform { log, linear };

/// One estimated key.
struct FitParameter {
  std::string key;         ///< "plant.mass_kg"
  std::string unit;        ///< "kg"
  std::string symbol;      ///< "m", as the paper writes it (for messages and figures)
  bool initial_state = false;  ///< an initial_state.* key
  bool log_effect = false;     ///< a log.* key (log_effects.hpp); neither: a plant quantity
  std::size_t index = 0;   ///< In kPlantQuantities, 0, 1, 2 for y, ẏ, p_L, or in kLogQuantities
  Transform transform = Transform::linear;
  double prior = 0.0;      ///< the prior scenario's value
  double scale = 1.0;      ///< linear: the size of a unit step of the search
  double lower = 0.0;      ///< physical bounds of the search (−inf / inf: none)
  double upper = 0.0;
};

/// The bound of the logarithmic search: a factor of this either side of the prior.
inline constexpr double kLogSearchFactor = 100.0;

/// identify's list of keys to estimate, as each front-end spells it.
inline constexpr Argument kEstimateArgument{"estimate", "--estimate"};

/// Parses a comma-separated list of keys against the prior scenario. Throws an ArgumentError
/// (kEstimateArgument) naming the first key that cannot be estimated and why (an empty list,
/// an unknown key, a key that is not a plant parameter, a spool limit, a key twice, the
/// initial state alone).
[[nodiscard]] std::vector<FitParameter> parse_estimate_keys(std::string_view keys, const Scenario& prior);

/// The estimable keys of the component `plant` has in `slot` ("valve.dynamics",
/// "friction.model", "plant.model"), in their declared order: empty for the paper's.
[[nodiscard]] std::vector<std::string> component_estimable_keys(std::string_view slot, const ActuatorParams& plant);

/// The parameters with the input delay's search set for a log whose rows are `mean_dt_s` apart:
/// from kMinDelaySamples to kMaxDelaySamples samples, a sample its unit step.
[[nodiscard]] std::vector<FitParameter> for_log_rows(std::vector<FitParameter> parameters, double mean_dt_s);

/// Throws std::invalid_argument unless `parameters` holds at least one plant quantity (the
/// initial state is estimated only beside one). kInitialStateAloneProblem is its problem.
void require_plant_parameter(const std::vector<FitParameter>& parameters);
inline constexpr std::string_view kInitialStateAloneProblem =
    "the initial_state.* and log.* keys are estimated beside the plant's: add at least one [plant] or [valve] key to the "
    "list (e.g. plant.mass_kg)";

/// The keys that can be estimated, for messages and --help.
[[nodiscard]] std::vector<std::string> estimable_keys();

/// The plant quantity of a scenario's plant, by its index in kPlantQuantities.
[[nodiscard]] double plant_quantity(const ActuatorParams& p, std::size_t index) noexcept;
/// Sets it.
void set_plant_quantity(ActuatorParams& p, std::size_t index, double value) noexcept;
/// A plant quantity's scenario key.
[[nodiscard]] std::string_view plant_quantity_key(std::size_t index) noexcept;

}  // namespace ehs::fit
