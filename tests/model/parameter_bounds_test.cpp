// Each number of ActuatorParams::describe carries its own bound in its `allowed` text, and
// validate() checks it from there (check::check_value_bounds): one declaration per parameter.
// The bounds are written out by hand here, key by key, from Table I and the rig's physics; a
// parameter added to describe() without a line here fails the first test.

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "ehs/core/control/aux_backstepping.hpp"
#include "ehs/core/control/backstepping.hpp"
#include "ehs/core/control/pid.hpp"
#include "ehs/core/control/robust_nn_backstepping.hpp"
#include "ehs/core/model/actuator.hpp"
#include "ehs/core/sim/sensor.hpp"
#include "ehs/core/parameters.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {
namespace {

// key → the bound its value alone must keep (relational: a bound on another key only).
const std::map<std::string, ValueBound> kBounds{
    {"plant.mass_kg", ValueBound::positive},
    {"plant.damping_n_s_m", ValueBound::non_negative},
    {"plant.stiffness_n_m", ValueBound::non_negative},
    {"plant.piston_area_m2", ValueBound::positive},
    {"plant.load_force_n", ValueBound::finite},
    {"plant.bulk_modulus_pa", ValueBound::positive},
    {"plant.half_volume_m3", ValueBound::positive},
    {"plant.leakage_m3_s_pa", ValueBound::non_negative},
    {"plant.oil_density_kg_m3", ValueBound::positive},
    {"plant.supply_pressure_pa", ValueBound::positive},
    {"plant.stroke_m", ValueBound::positive},
    {"plant.area_a_m2", ValueBound::positive},
    {"plant.area_b_m2", ValueBound::positive},
    {"plant.dead_volume_a_m3", ValueBound::positive},
    {"plant.dead_volume_b_m3", ValueBound::positive},
    {"plant.internal_leakage_m3_s_pa", ValueBound::non_negative},
    {"plant.external_leakage_m3_s_pa", ValueBound::non_negative},
    {"plant.tank_pressure_pa", ValueBound::non_negative},
    {"valve.discharge_coeff", ValueBound::positive},
    {"valve.area_gradient_m", ValueBound::positive},
    {"valve.spool_lower_m", ValueBound::negative},
    {"valve.spool_upper_m", ValueBound::positive},
    {"valve.time_constant_s", ValueBound::positive},
    {"valve.natural_frequency_hz", ValueBound::positive},
    {"valve.damping_ratio", ValueBound::positive},
    {"valve.transition_pressure_pa", ValueBound::non_negative},
    {"friction.static_force_n", ValueBound::relational},
    {"friction.coulomb_force_n", ValueBound::non_negative},
    {"friction.stribeck_velocity_m_s", ValueBound::positive},
    {"friction.regularisation_velocity_m_s", ValueBound::positive},
    {"end_stops.contact_stiffness_n_m", ValueBound::positive},
    {"end_stops.contact_damping_n_s_m", ValueBound::non_negative},
    {"pressure_limits.cavitation_pressure_pa", ValueBound::finite},
    {"pressure_limits.relief_pressure_pa", ValueBound::relational},
    {"pressure_limits.relief_gradient_m3_s_pa", ValueBound::positive},
    {"pressure_limits.band_pa", ValueBound::positive},
};

// Sets the number `key` of `p` (a test's own walk of describe(), by the member paths).
struct Setter : NullFieldVisitor<ActuatorParams> {
  std::string_view want;
  double value = 0.0;
  std::string_view section_name;
  bool found = false;
  ActuatorParams* p = nullptr;
  std::map<std::string, ValueBound> seen;
  void section(std::string_view name) { section_name = name; }
  template <class M, class... Rest>
  void number(std::string_view key, std::string_view unit, std::string_view allowed, std::string_view doc,
              M ActuatorParams::*first, Rest... rest) {
    number(key, unit, allowed, doc, ParameterTags{}, first, rest...);
  }
  template <class M, class... Rest>
  void number(std::string_view key, std::string_view, std::string_view allowed, std::string_view, ParameterTags,
              M ActuatorParams::*first, Rest... rest) {
    const std::string full = std::string(section_name) + "." + std::string(key);
    seen[full] = value_bound(allowed);
    if (full != want) return;
    found = true;
    if constexpr (sizeof...(Rest) == 0) {
      p->*first = value;
    } else {
      ((p->*first) .* ... .* rest) = value;
    }
  }
};

ActuatorParams with(std::string_view key, double value) {
  ActuatorParams p;
  Setter s;
  s.want = key;
  s.value = value;
  s.p = &p;
  ActuatorParams::describe(s);
  EXPECT_TRUE(s.found) << key;
  return p;
}

std::string problems_of(const ActuatorParams& p) {
  check::Problems problems;
  p.validate(problems);
  std::string text;
  for (const auto& q : problems.items()) text += q.message() + "\n";
  return text;
}

TEST(ParameterBounds, EveryNumberOfTheSchemaHasTheBoundWrittenHere) {
  Setter s;
  ActuatorParams p;
  s.p = &p;
  ActuatorParams::describe(s);
  EXPECT_EQ(s.seen, kBounds);
}

TEST(ParameterBounds, ValidateRefusesAValueJustOutsideEachBoundAndNamesItsKey) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ASSERT_EQ(problems_of(ActuatorParams{}), "");
  for (const auto& [key, bound] : kBounds) {
    if (bound == ValueBound::relational) continue;
    // Just outside, and NaN: each must be refused with the key named.
    const double outside = bound == ValueBound::positive       ? 0.0
                           : bound == ValueBound::non_negative ? -1e-300
                           : bound == ValueBound::negative     ? 0.0
                                                               : std::numeric_limits<double>::infinity();
    for (const double bad : {outside, nan}) {
      const std::string text = problems_of(with(key, bad));
      EXPECT_NE(text.find(key + " = "), std::string::npos) << key << " = " << bad << ":\n" << text;
    }
  }
}

TEST(ParameterBounds, AValueInsideItsOwnBoundIsAccepted) {
  // Values that keep every bound between keys too (the nominal plant's, or near them).
  EXPECT_EQ(problems_of(with("plant.damping_n_s_m", 0.0)), "");
  EXPECT_EQ(problems_of(with("plant.load_force_n", -500.0)), "");
  EXPECT_EQ(problems_of(with("valve.spool_lower_m", -1e-9)), "");
  EXPECT_EQ(problems_of(with("plant.tank_pressure_pa", 0.0)), "");
  EXPECT_EQ(problems_of(with("pressure_limits.cavitation_pressure_pa", -1e5)), "");
}

TEST(ParameterBounds, TheBoundIsReadFromTheTextsFirstClause) {
  static_assert(value_bound("> 0") == ValueBound::positive);
  static_assert(value_bound(">= 0, < plant.supply_pressure_pa") == ValueBound::non_negative);
  static_assert(value_bound("> 0, < stribeck_velocity_m_s") == ValueBound::positive);
  static_assert(value_bound("finite, < relief_pressure_pa") == ValueBound::finite);
  static_assert(value_bound("< 0") == ValueBound::negative);
  static_assert(value_bound(">= coulomb_force_n") == ValueBound::relational);
  static_assert(value_bound("> 0; <= 1/sample_time_s in sampled mode") == ValueBound::positive);
  static_assert(value_bound("> 0, or inf") == ValueBound::positive_or_infinite);
  SUCCEED();
}

// Every number of a controller's configuration and of the sensor, set just outside the bound
// its describe() declares, is refused by its validate() with the key named; the defaults pass.
// The bounds are written out here by hand, per key.
template <class T>
struct ConfigSetter : NullFieldVisitor<T> {
  std::string_view want;
  double value = 0.0;
  std::string_view section_name;
  std::set<std::string> seen;
  T* x = nullptr;
  void section(std::string_view name) { section_name = name; }
  void number(std::string_view key, std::string_view, std::string_view, std::string_view, double T::*m) {
    const std::string full = std::string(section_name) + "." + std::string(key);
    seen.insert(full);
    if (full == want) x->*m = value;
  }
  void number_or_plant(std::string_view key, std::string_view, std::string_view, std::string_view,
                       std::optional<double> T::*m, double ActuatorParams::*) {
    const std::string full = std::string(section_name) + "." + std::string(key);
    seen.insert(full);
    if (full == want) x->*m = value;
  }
};

template <class T>
void expect_each_refused(const std::map<std::string, double>& outside) {
  T defaults;
  ConfigSetter<T> all;
  all.x = &defaults;
  T::describe(all);
  std::set<std::string> listed;
  for (const auto& [key, bad] : outside) listed.insert(key);
  EXPECT_EQ(all.seen, listed) << "a number of " << all.section_name << " without its bound written here";
  ASSERT_NO_THROW(defaults.validate());
  for (const auto& [key, bad] : outside) {
    for (const double v : {bad, std::numeric_limits<double>::quiet_NaN()}) {
      T x;
      ConfigSetter<T> s;
      s.want = key;
      s.value = v;
      s.x = &x;
      T::describe(s);
      check::Problems problems;
      x.validate(problems);
      std::string text;
      for (const auto& q : problems.items()) text += q.message() + "\n";
      EXPECT_NE(text.find(key + " = "), std::string::npos) << key << " = " << v << ":\n" << text;
    }
  }
}

TEST(ParameterBounds, EachControllerAndTheSensorRefuseAValueOutsideTheBoundTheyDeclare) {
  expect_each_refused<BacksteppingConfig>({{"backstepping.c1_per_s", 0.0},
                                           {"backstepping.c2_per_s", -1.0},
                                           {"backstepping.c3_per_s", 0.0},
                                           {"backstepping.theta_floor_pa", 0.0}});
  expect_each_refused<AuxBacksteppingConfig>({{"aux_backstepping.c_lambda_per_s", 0.0},
                                              {"aux_backstepping.mu_pa", 0.0}});
  expect_each_refused<PidConfig>({{"pid.k_p", -1e-9},
                                  {"pid.k_i", -1e-9},
                                  {"pid.k_d", -1e-9},
                                  {"pid.derivative_filter_rad_s", 0.0},
                                  {"pid.feedforward_s", -1e-9},
                                  {"pid.tracking_time_s", 0.0}});
  expect_each_refused<RobustNnConfig>({{"controller.k_e", 0.0},
                                       {"controller.k_r", 0.0},
                                       {"controller.k_z", 0.0},
                                       {"controller.gamma_w", 0.0},
                                       {"controller.k_w", 0.0},
                                       {"controller.rho_r", 0.0},
                                       {"controller.rho_z", 0.0},
                                       {"controller.eps_r", 0.0},
                                       {"controller.eps_z", 0.0},
                                       {"controller.xi", 0.0},
                                       {"controller.sigma_input_scale_per_pa", 0.0},
                                       {"controller.weight_bound", -1.0},
                                       {"controller.w_hat_initial", std::numeric_limits<double>::infinity()},
                                       {"controller.theta_floor_pa", 0.0},
                                       {"controller.supply_pressure_pa", 0.0}});
  expect_each_refused<SensorSpec>({{"sensor.noise_y_m", -1e-12},
                                   {"sensor.noise_v_m_s", -1e-12},
                                   {"sensor.noise_p_L_pa", -1e-12},
                                   {"sensor.quantum_y_m", -1e-12},
                                   {"sensor.quantum_v_m_s", -1e-12},
                                   {"sensor.quantum_p_L_pa", -1e-12}});
  // inf is allowed where the text says so, and refused elsewhere.
  AuxBacksteppingConfig aux;
  aux.mu_pa = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW(aux.validate());
  RobustNnConfig nn;
  nn.weight_bound = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW(nn.validate());
  nn.k_e = std::numeric_limits<double>::infinity();
  EXPECT_THROW(nn.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace ehs
