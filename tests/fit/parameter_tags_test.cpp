// The tags of ActuatorParams::describe (parameters.hpp) and the lists derived from them: the
// Monte Carlo draws, identification's quantities, and the keys only the true plant reads.
// The lists are pinned here by hand as they stood before they were derived (a draw reordered
// changes every seed's plants), and each tag is checked against what the plant does with the
// parameter, not against its own text.

#include <array>
#include <cmath>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/sim/scenario.hpp"
#include "ehs/core/sim/uncertainty.hpp"
#include "ehs/fit/plant_quantities.hpp"
#include "ehs/fit/plant_response.hpp"
#include "ehs/io/scenario_schema.hpp"

namespace ehs {
namespace {

using Sign = UncertainParameter::Sign;
using P = ActuatorParams;

TEST(ParameterTags, TheDrawsAreTheTableTheSeedsWereMadeWith) {
  // The order, keys, units, members and signs of the table written out before the tags.
  struct Row {
    std::string_view key, unit;
    double P::*member;
    Sign sign;
  };
  const std::array<Row, 15> expected{{
      {"mass_kg", "kg", &P::mass_kg, Sign::positive},
      {"damping_n_s_m", "N·s/m", &P::damping_n_s_m, Sign::non_negative},
      {"bulk_modulus_pa", "Pa", &P::bulk_modulus_pa, Sign::positive},
      {"leakage_m3_s_pa", "m³/(s·Pa)", &P::leakage_m3_s_pa, Sign::non_negative},
      {"discharge_coeff", "-", &P::discharge_coeff, Sign::positive},
      {"half_volume_m3", "m³", &P::half_volume_m3, Sign::positive},
      {"supply_pressure_pa", "Pa", &P::supply_pressure_pa, Sign::positive},
      {"load_force_n", "N", &P::load_force_n, Sign::any},
      {"natural_frequency_hz", "Hz", &P::valve_natural_frequency_hz, Sign::positive},
      {"damping_ratio", "-", &P::valve_damping_ratio, Sign::positive},
      {"time_constant_s", "s", &P::valve_time_constant_s, Sign::positive},
      {"coulomb_force_n", "N", &P::coulomb_friction_n, Sign::non_negative},
      {"static_force_n", "N", &P::static_friction_n, Sign::non_negative},
      {"internal_leakage_m3_s_pa", "m³/(s·Pa)", &P::internal_leakage_m3_s_pa, Sign::non_negative},
      {"external_leakage_m3_s_pa", "m³/(s·Pa)", &P::external_leakage_m3_s_pa, Sign::non_negative},
  }};
  ASSERT_EQ(kUncertainParameters.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const UncertainParameter& q = kUncertainParameters[i];
    EXPECT_EQ(q.key, expected[i].key) << i;
    EXPECT_EQ(q.unit, expected[i].unit) << q.key;
    EXPECT_TRUE(q.parameter == expected[i].member) << q.key;
    EXPECT_EQ(q.sign, expected[i].sign) << q.key;
    EXPECT_FALSE(q.doc.empty()) << q.key;
  }
}

TEST(ParameterTags, EverySpreadKeyReachesItsOwnSpread) {
  // [uncertainty] by the schema: setting key i sets spreads[i] and no other.
  for (std::size_t i = 0; i < kNumUncertainParameters; ++i) {
    Scenario s;
    const io::FieldSpec* f = io::find_field("uncertainty", kUncertainParameters[i].key);
    ASSERT_NE(f, nullptr) << kUncertainParameters[i].key;
    f->set(s, io::FieldValue(std::string("uniform 10%")));
    for (std::size_t j = 0; j < kNumUncertainParameters; ++j) {
      EXPECT_EQ(s.uncertainty.spreads[j].kind == Spread::Kind::uniform, i == j) << i << " " << j;
    }
    EXPECT_EQ(&s.uncertainty.at(kUncertainParameters[i].key), &s.uncertainty.spreads[i]);
  }
  UncertaintySpec u;
  EXPECT_THROW((void)u.at("stiffness_n_m"), std::out_of_range);
}

TEST(ParameterTags, TheFitQuantitiesAreTheNumbersOfThePlantsEquations) {
  // Eqs. (1)-(2)'s in the order of the response model's positional array before it was
  // derived, then the rig components' numbers, in describe()'s order.
  const std::array<std::pair<std::string_view, std::string_view>, 24> expected{{
      {"plant.mass_kg", "m"},
      {"plant.damping_n_s_m", "b"},
      {"plant.stiffness_n_m", "k"},
      {"plant.piston_area_m2", "A_p"},
      {"plant.load_force_n", "F_L"},
      {"plant.bulk_modulus_pa", "β_e"},
      {"plant.half_volume_m3", "V_t"},
      {"plant.leakage_m3_s_pa", "C_tl"},
      {"plant.oil_density_kg_m3", "ρ"},
      {"plant.supply_pressure_pa", "p_s"},
      {"plant.area_a_m2", "A_A"},
      {"plant.area_b_m2", "A_B"},
      {"plant.dead_volume_a_m3", "V_A0"},
      {"plant.dead_volume_b_m3", "V_B0"},
      {"plant.internal_leakage_m3_s_pa", "C_i"},
      {"plant.external_leakage_m3_s_pa", "C_e"},
      {"valve.discharge_coeff", "C_d"},
      {"valve.area_gradient_m", "ω"},
      {"valve.time_constant_s", "τ_v"},
      {"valve.natural_frequency_hz", "f_n"},
      {"valve.damping_ratio", "ζ"},
      {"friction.static_force_n", "F_S"},
      {"friction.coulomb_force_n", "F_C"},
      {"friction.stribeck_velocity_m_s", "v_S"},
  }};
  ASSERT_EQ(fit::kNumPlantQuantities, expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& q = fit::kPlantQuantities[i];
    EXPECT_EQ(std::string(q.section) + "." + std::string(q.key), expected[i].first);
    EXPECT_EQ(q.symbol, expected[i].second);
    EXPECT_EQ(fit::quantity_index(q.member), i);
    // A log search for a value that must be > 0 or >= 0 (F_S: >= F_C >= 0); F_L (any sign) is
    // searched linearly.
    const bool non_negative = q.bound == ValueBound::positive || q.bound == ValueBound::non_negative ||
                              q.member == &P::static_friction_n;
    EXPECT_EQ(q.log_scale, non_negative) << q.key;
  }
}

// dx/dt of the paper's plant at a few states, inside and past the spool's limits.
std::vector<double> paper_rates(const ActuatorParams& p) {
  const Actuator plant(p);
  std::vector<double> out;
  for (const double u : {0.003, -0.003, 0.012, -0.012}) {
    for (const State x : {State{0.02, 0.05, 5e5}, State{0.04, -0.03, -2e5}}) {
      StateDerivative d;
      plant.derivatives(x, u, d);
      out.insert(out.end(), {d.dy_m_s, d.dv_m_s2, d.dp_L_pa_s});
    }
  }
  return out;
}

// The numbers of the plant's sections, through the schema (so the tags the readers see).
std::vector<const io::FieldSpec*> plant_fields() {
  std::vector<const io::FieldSpec*> out;
  for (const auto& f : io::scenario_fields()) {
    for (const std::string_view sec : {"plant", "valve", "friction", "end_stops", "pressure_limits"}) {
      if (f.section == sec) out.push_back(&f);
    }
  }
  return out;
}

TEST(ParameterTags, RigOnlyNumbersAreExactlyThoseTheModelOfThePaperDoesNotRead) {
  const std::vector<double> nominal = paper_rates(Scenario{}.plant);
  std::set<std::string> rig_switches;
  for (const io::FieldSpec* f : plant_fields()) {
    if (f->kind != io::ValueKind::number) {
      if (f->tags.rig_only) rig_switches.insert(f->full_key());
      continue;
    }
    Scenario s;
    const double v = std::get<double>(f->get(s));
    // 1.5 times, or a value where it is 0: keeps every bound between keys of the defaults.
    f->set(s, io::FieldValue(v == 0.0 ? 1000.0 * (f->unit == "Pa" ? 1.0 : 1e-12) : 1.5 * v));
    if (f->full_key() == "plant.stiffness_n_m" || f->full_key() == "plant.load_force_n") {
      f->set(s, io::FieldValue(1000.0));
    }
    ASSERT_NO_THROW(s.plant.validate()) << f->full_key();
    const bool unchanged = paper_rates(s.plant) == nominal;
    EXPECT_EQ(unchanged, f->tags.rig_only) << f->full_key();
  }
  // The switches of the rig's physics: each turns the paper's plant into the rig's.
  EXPECT_EQ(rig_switches, (std::set<std::string>{"plant.model", "plant.constant_volumes", "valve.dynamics",
                                                 "friction.model", "end_stops.enabled", "pressure_limits.enabled"}));
}

TEST(ParameterTags, EachFitQuantityMovesTheResponseTheFitCompares) {
  // The paper's plant, and two rigs that between them turn on every component with numbers.
  Scenario paper;
  Scenario first_order = paper;
  first_order.plant.valve_dynamics = parse_valve_dynamics("first_order");
  Scenario rig = paper;
  rig.plant.valve_dynamics = parse_valve_dynamics("second_order");
  rig.plant.cylinder = parse_cylinder_model("two_chamber");
  rig.plant.friction = parse_friction_model("stribeck");
  rig.plant.area_b_m2 = 0.6 * rig.plant.area_a_m2;
  std::vector<double> t, u;
  for (int i = 0; i <= 200; ++i) {
    t.push_back(i * 1e-3);
    u.push_back(2e-3 * std::sin(2.0 * M_PI * 15.0 * t.back()));
  }
  for (std::size_t i = 0; i < fit::kNumPlantQuantities; ++i) {
    bool moves = false;
    for (const Scenario* s : {&paper, &first_order, &rig}) {
      const auto base = fit::simulate_response(s->plant, s->load, State{0.02, 0.0, 0.0}, t, u, fit::InputHold::zero_order);
      ActuatorParams p = s->plant;
      double& v = p.*fit::kPlantQuantities[i].member;
      constexpr std::size_t kLoadForce = fit::quantity_index(&P::load_force_n);
      v = v == 0.0 ? (i == kLoadForce ? 100.0 : 1e-12) : 1.2 * v;
      const auto moved = fit::simulate_response(p, s->load, State{0.02, 0.0, 0.0}, t, u, fit::InputHold::zero_order);
      moves = moves || moved.y_m != base.y_m;
    }
    EXPECT_TRUE(moves) << fit::kPlantQuantities[i].key;
  }
}

}  // namespace
}  // namespace ehs
