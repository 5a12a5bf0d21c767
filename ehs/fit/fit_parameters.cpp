#include "ehs/fit/fit_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>

#include "ehs/core/model/rig_model.hpp"
#include "ehs/core/parameters.hpp"

namespace ehs::fit {

namespace {

// A number key of ActuatorParams::describe.
struct DescribedKey {
  std::string key;
  std::optional<std::size_t> quantity;  // in kPlantQuantities; none: not estimable
  bool spool_limit = false;             // reached through ActuatorParams::spool
};

// Collects the number keys of ActuatorParams::describe (parameters.hpp).
struct KeyCollector : NullFieldVisitor<ActuatorParams> {
  std::vector<DescribedKey> keys;
  std::string_view section_name;
  void section(std::string_view name) { section_name = name; }
  template <class... Path>
  void number(std::string_view key, std::string_view unit, std::string_view allowed, std::string_view doc,
              Path... path) {
    number(key, unit, allowed, doc, ParameterTags{}, path...);
  }
  template <class First, class... Path>
  void number(std::string_view key, std::string_view, std::string_view, std::string_view, ParameterTags tags,
              First first, Path...) {
    DescribedKey k{fmt::format("{}.{}", section_name, key), std::nullopt, false};
    if constexpr (std::is_same_v<First, SpoolLimits ActuatorParams::*>) {
      k.spool_limit = first == &ActuatorParams::spool;
    } else if constexpr (sizeof...(Path) == 0) {
      if (tags.estimable) k.quantity = quantity_index(first);
    }
    keys.push_back(std::move(k));
  }
};

const std::vector<DescribedKey>& described_keys() {
  static const std::vector<DescribedKey> keys = [] {
    KeyCollector c;
    ActuatorParams::describe(c);
    return c.keys;
  }();
  return keys;
}

// The component whose parameters declare a key: its slot's key, its name, and whether the
// prior's plant has it.
struct KeyOwner {
  std::string slot;       // "valve.dynamics"
  std::string component;  // "first_order"
  bool in_plant = false;
};

// Collects the full keys a component's Parameters declare.
struct ComponentKeyCollector : NullFieldVisitor<ActuatorParams> {
  std::vector<std::string> keys;
  std::string_view section_name;
  template <class... Path>
  void number(std::string_view key, std::string_view, std::string_view, std::string_view, Path...) {
    keys.push_back(fmt::format("{}.{}", section_name, key));
  }
  template <class... Path>
  void number(std::string_view key, std::string_view, std::string_view, std::string_view, ParameterTags, Path...) {
    keys.push_back(fmt::format("{}.{}", section_name, key));
  }
};

// Which component of the slots declares `key` (none: the paper's plant or a part's).
std::optional<KeyOwner> owner_of(std::string_view key, const ActuatorParams& plant) {
  std::optional<KeyOwner> out;
  const auto slot = [&]<class... Cs, class Registry>(std::string_view slot_key, TypeList<Cs...>, Registry current) {
    const auto one = [&]<class C>(C* /*tag*/, std::size_t index) {
      ComponentKeyCollector c;
      for (const std::string_view section : {"plant", "valve", "friction"}) {
        c.section_name = section;
        ParametersOf<C>::template describe<ActuatorParams>(c, section);
      }
      if (std::find(c.keys.begin(), c.keys.end(), key) != c.keys.end()) {
        out = KeyOwner{std::string(slot_key), std::string(C::kName), current.index() == index};
      }
    };
    std::size_t i = 0;
    (one(static_cast<Cs*>(nullptr), i++), ...);
  };
  slot("valve.dynamics", SpoolRegistry{}, plant.valve_dynamics);
  slot("plant.model", CylinderRegistry{}, plant.cylinder);
  slot("friction.model", FrictionRegistry{}, plant.friction);
  return out;
}

// dx/dt of the prior's plant (rig_model.hpp) at a few states where every term is live: the
// piston mid-stroke moving both ways, fast and as slow as the Stribeck dip; the spool open
// both ways and moving; the chambers loaded.
std::vector<double> plant_rates_sample(const ActuatorParams& plant) {
  const RigModel<double> m(plant);
  std::vector<double> out;
  for (const double u : {0.6 * plant.spool.upper_m, 0.6 * plant.spool.lower_m}) {
    for (const double v : {0.03, -0.02, 0.003, -0.001}) {
      std::array<double, RigPlaces::kNumStates> x{}, d{};
      x[0] = 0.4 * plant.stroke_m;
      x[1] = v;
      visit_component(m.cylinder, [&](const auto& c) { c.initial(0.2 * plant.supply_pressure_pa, &x[RigPlaces::kCylinderAt]); });
      x[RigPlaces::kSpoolAt] = 0.5 * u;
      x[RigPlaces::kSpoolAt + 1] = 0.05;
      m.rates(x.data(), u, plant.load_force_n + 10.0, d.data());
      out.insert(out.end(), d.begin(), d.end());
    }
  }
  return out;
}

// Whether the plant's number `index` enters its equations (the paper's cylinder reads A_p,
// V_t and C_tl; two chambers read A_A, A_B, V_A0, V_B0, C_i and C_e instead).
bool enters_plant(const ActuatorParams& plant, std::size_t index) {
  const double v = plant_quantity(plant, index);
  const std::vector<double> base = plant_rates_sample(plant);
  // 10 % more, or, from 0, values of a leakage's, a force's and a spring's size.
  for (const double moved_value : v == 0.0 ? std::vector<double>{1e-12, 1.0, 1e3} : std::vector<double>{1.1 * v}) {
    ActuatorParams moved = plant;
    set_plant_quantity(moved, index, moved_value);
    if (plant_rates_sample(moved) != base) return true;
  }
  return false;
}

struct StateKey {
  const char* key;
  const char* unit;
  const char* symbol;
  double scale;  // Actuator::kStates' error scale
};
constexpr std::array<StateKey, 3> kStateKeys{{{"initial_state.y_m", "m", "y(0)", 0.01},
                                             {"initial_state.v_m_s", "m/s", "ẏ(0)", 0.01},
                                             {"initial_state.p_L_pa", "Pa", "p_L(0)", 1e5}}};

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string list_of_estimable() {
  std::string out;
  for (const auto& k : estimable_keys()) out.append(out.empty() ? "" : ", ").append(k);
  return out;
}

}  // namespace

std::vector<std::string> estimable_keys() {
  std::vector<std::string> out;
  for (const auto& k : described_keys()) {
    if (k.quantity) out.push_back(k.key);
  }
  for (const auto& s : kStateKeys) out.emplace_back(s.key);
  for (const auto& q : kLogQuantities) out.emplace_back(q.key);
  return out;
}

std::vector<std::string> component_estimable_keys(std::string_view slot, const ActuatorParams& plant) {
  std::vector<std::string> out;
  for (const auto& d : described_keys()) {
    if (!d.quantity) continue;
    const auto owner = owner_of(d.key, plant);
    if (owner && owner->slot == slot && owner->in_plant) out.push_back(d.key);
  }
  return out;
}

std::vector<FitParameter> for_log_rows(std::vector<FitParameter> parameters, double mean_dt_s) {
  for (auto& p : parameters) {
    if (!p.log_effect || p.index != kInputDelay) continue;
    p.scale = mean_dt_s;
    p.lower = kMinDelaySamples * mean_dt_s;
    p.upper = kMaxDelaySamples * mean_dt_s;
  }
  return parameters;
}

double plant_quantity(const ActuatorParams& p, std::size_t index) noexcept {
  return p.*(kPlantQuantities[index].member);
}

void set_plant_quantity(ActuatorParams& p, std::size_t index, double value) noexcept {
  p.*(kPlantQuantities[index].member) = value;
}

std::string_view plant_quantity_key(std::size_t index) noexcept {
  for (const auto& k : described_keys()) {
    if (k.quantity == index) return k.key;
  }
  return "";
}

std::vector<FitParameter> parse_estimate_keys(std::string_view keys, const Scenario& prior) {
  std::vector<FitParameter> out;
  const double inf = std::numeric_limits<double>::infinity();
  std::size_t start = 0;
  if (trimmed(keys).empty()) {
    throw ArgumentError(kEstimateArgument, fmt::format("\"{}\"", std::string(keys)),
                        fmt::format("names no key; give at least one of: {}", list_of_estimable()));
  }
  while (start <= keys.size()) {
    const std::size_t comma = keys.find(',', start);
    const std::string key(trimmed(keys.substr(start, comma == std::string_view::npos ? keys.npos : comma - start)));
    start = comma == std::string_view::npos ? keys.size() + 1 : comma + 1;
    if (key.empty()) {
      throw ArgumentError(kEstimateArgument, fmt::format("\"{}\"", std::string(keys)),
                          "holds an empty item; list keys separated by commas, e.g. "
                          "plant.mass_kg,valve.discharge_coeff");
    }
    for (const auto& p : out) {
      if (p.key == key) {
        throw ArgumentError(kEstimateArgument, fmt::format("\"{}\"", std::string(keys)),
                            fmt::format("names {} twice", key));
      }
    }
    FitParameter p;
    p.key = key;
    bool found = false;
    for (std::size_t i = 0; i < kStateKeys.size(); ++i) {
      if (key != kStateKeys[i].key) continue;
      found = true;
      p.unit = kStateKeys[i].unit;
      p.symbol = kStateKeys[i].symbol;
      p.initial_state = true;
      p.index = i;
      const State& x0 = prior.sim.initial_state;
      p.prior = i == 0 ? x0.y_m : (i == 1 ? x0.v_m_s : x0.p_L_pa);
      p.transform = Transform::linear;
      p.scale = kStateKeys[i].scale;
      p.lower = -inf;
      p.upper = inf;
    }
    for (std::size_t i = 0; i < kLogQuantities.size(); ++i) {
      const LogQuantityInfo& q = kLogQuantities[i];
      if (key != q.key) continue;
      found = true;
      p.unit = q.unit;
      p.symbol = q.symbol;
      p.log_effect = true;
      p.index = i;
      p.prior = 0.0;
      p.transform = Transform::linear;
      // The delay's search is set from the log's rows (for_log_rows); an offset's spans half
      // the signal's range: the stroke, the supply, the spool's travel.
      const ActuatorParams& a = prior.plant;
      const double range = q.channel == "y"     ? a.stroke_m
                           : q.channel == "x_v" ? a.spool.upper_m + a.spool.lower_m
                           : q.channel.empty()  ? 1.0
                                                : a.supply_pressure_pa;
      p.scale = q.channel.empty() ? 1e-3 : (q.channel == "y" ? 1e-3 : (q.channel == "x_v" ? 1e-4 : 1e5));
      p.lower = q.channel.empty() ? kMinDelaySamples * 1e-3 : -0.5 * range;
      p.upper = q.channel.empty() ? kMaxDelaySamples * 1e-3 : 0.5 * range;
    }
    for (const auto& d : described_keys()) {
      if (found || d.key != key) continue;
      found = true;
      if (!d.quantity) {
        throw ArgumentError(
            kEstimateArgument, key,
            d.spool_limit ? std::string("the spool limits cannot be estimated from a log: its u_sat is the spool "
                                        "position the valve got, after saturation, so the limits never enter the "
                                        "model it is fitted to")
                          : fmt::format("does not enter the model identify fits, so a log cannot tell "
                                        "its value; the keys that can be estimated are: {}",
                                        list_of_estimable()));
      }
      if (const auto owner = owner_of(key, prior.plant); owner && !owner->in_plant) {
        // A number of a component the prior's plant does not have: the fit could not see it.
        throw ArgumentError(kEstimateArgument, key,
                            fmt::format("belongs to {} = \"{}\", and the prior's {} is \"{}\": its plant has no such "
                                        "number; set {} = \"{}\" in the prior (--set {}={}) or drop the key",
                                        owner->slot, owner->component, owner->slot, [&] {
                                          if (owner->slot == "valve.dynamics") return prior.plant.valve_dynamics.name();
                                          if (owner->slot == "plant.model") return prior.plant.cylinder.name();
                                          return prior.plant.friction.name();
                                        }(),
                                        owner->slot, owner->component, owner->slot, owner->component));
      }
      if (!enters_plant(prior.plant, *d.quantity)) {
        const bool chambers = prior.plant.cylinder.info().columns == ComponentColumns::chambers;
        throw ArgumentError(
            kEstimateArgument, key,
            fmt::format("does not enter the prior's plant{}, so a log cannot tell its value{}", chambers ? " (plant.model = \"two_chamber\")" : "",
                        chambers ? "; two chambers read plant.area_a_m2, plant.area_b_m2, plant.dead_volume_a_m3, "
                                   "plant.dead_volume_b_m3, plant.internal_leakage_m3_s_pa and "
                                   "plant.external_leakage_m3_s_pa in place of A_p, V_t and C_tl"
                                 : ""));
      }
      const PlantQuantityInfo& q = kPlantQuantities[*d.quantity];
      p.unit = q.unit;
      p.symbol = q.symbol;
      p.index = *d.quantity;
      p.prior = plant_quantity(prior.plant, p.index);
      const bool positive = q.bound == ValueBound::positive;
      const bool non_negative = q.bound == ValueBound::non_negative;
      if (q.log_scale && p.prior > 0.0) {
        p.transform = Transform::log;
        p.lower = p.prior / kLogSearchFactor;
        p.upper = p.prior * kLogSearchFactor;
      } else {
        p.transform = Transform::linear;
        p.lower = (positive || non_negative) ? 0.0 : -inf;
        p.upper = inf;
        constexpr std::size_t kLoadForce = quantity_index(&ActuatorParams::load_force_n);
        if (*d.quantity == kLoadForce) {
          // 1 % of the largest force the supply can make on the piston
          p.scale = std::max(std::abs(p.prior), 0.01 * prior.plant.piston_area_m2 * prior.plant.supply_pressure_pa);
        } else {
          p.scale = std::abs(p.prior) > 0.0 ? std::abs(p.prior) : 1.0;
        }
      }
    }
    if (!found) {
      const bool scenario_key = key.find('.') != std::string::npos &&
                                (key.rfind("controller.", 0) == 0 || key.rfind("simulation.", 0) == 0 ||
                                 key.rfind("reference.", 0) == 0 || key.rfind("load.", 0) == 0 ||
                                 key.rfind("sensor.", 0) == 0 || key.rfind("uncertainty.", 0) == 0 ||
                                 key.rfind("metrics.", 0) == 0 || key.rfind("pid.", 0) == 0);
      throw ArgumentError(kEstimateArgument, key,
                          fmt::format("{}; the keys that can be estimated are: {}",
                                              scenario_key ? "is not a plant parameter (identification fits the "
                                                             "prior's plant and its initial state)"
                                                           : "is not a plant parameter of the scenario",
                                              list_of_estimable()));
    }
    out.push_back(std::move(p));
  }
  if (std::none_of(out.begin(), out.end(), [](const FitParameter& fp) { return !fp.initial_state && !fp.log_effect; })) {
    throw ArgumentError(kEstimateArgument, fmt::format("\"{}\"", std::string(keys)),
                        std::string(kInitialStateAloneProblem));
  }
  return out;
}

void require_plant_parameter(const std::vector<FitParameter>& parameters) {
  if (std::all_of(parameters.begin(), parameters.end(),
                  [](const FitParameter& fp) { return fp.initial_state || fp.log_effect; })) {
    throw std::invalid_argument(std::string(kInitialStateAloneProblem));
  }
}

}  // namespace ehs::fit
