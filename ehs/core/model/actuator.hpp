#pragma once
/// \file The third-order electro-hydraulic actuator of the paper, eqs. (1)-(10).
///
///   m ÿ = −b ẏ − k y + A_p p_L − F_L                                          (1)
///   ṗ_L = (4β_e/V_t) (−A_p ẏ − C_tl p_L + Q(sat u, p_L))                       (2)
/// with Q the valve law of valve.hpp. The description (ActuatorParams, validated and then
/// immutable) is kept apart from the state (State), and the right-hand side is a pure function.

#include <array>
#include <cstddef>

#include "ehs/core/model/actuator_rates.hpp"
#include "ehs/core/model/plant_components.hpp"
#include "ehs/core/model/load.hpp"
#include "ehs/core/model/measurement.hpp"
#include "ehs/core/model/valve.hpp"
#include "ehs/core/parameters.hpp"
#include "ehs/core/state_info.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

/// Plant description: Table I with the values of Section V, in SI units; and the rig's
/// physics beyond eqs. (1)-(2) (rig_actuator.hpp), each off by default, whose parameters each
/// component declares (the base ComponentParameters).
struct ActuatorParams : ComponentParameters {
  double mass_kg = 3.0;                  ///< Load mass m [kg], > 0.
  double damping_n_s_m = 2200.0;         ///< Viscous damping b [N·s/m], ≥ 0.
  double stiffness_n_m = 0.0;            ///< Load spring constant k [N/m], ≥ 0.
  double piston_area_m2 = 2.01e-4;       ///< Annulus area of the symmetric chamber A_p [m²], > 0.
  double load_force_n = 0.0;             ///< External load F_L [N], finite.
  double bulk_modulus_pa = 7e8;          ///< Effective bulk modulus β_e [Pa], > 0.
  double half_volume_m3 = 1.74e-5;       ///< Half-volume of the cylinder V_t [m³], > 0.
  double leakage_m3_s_pa = 2.5e-11;      ///< Total leakage coefficient C_tl [m³/(s·Pa)], ≥ 0.
  double discharge_coeff = 0.62;         ///< Discharge coefficient C_d [–], > 0.
  double area_gradient_m = 2.04e-5;      ///< Area gradient of the spool ω [m], > 0.
  double oil_density_kg_m3 = 850.0;      ///< Oil density ρ [kg/m³], > 0.
  double supply_pressure_pa = 40e5;      ///< Supply pressure p_s [Pa], > 0 (40 bar).
  SpoolLimits spool{};                   ///< Spool travel u_l < 0 < u_u [m] (±7.9 mm).
  ValveLaw valve_law = ValveLaw::signed_load_pressure;  ///< docs/design.md §1.
  /// Piston stroke L [m], > 0: y_d must stay in [0, L]; the end stops and the two-chamber
  /// volumes use it (58 mm: the paper's reference spans 3.5-52.5 mm).
  double stroke_m = 0.058;

  // ---- The rig's physics (rig_actuator.hpp): which component fills each slot. Every
  // component's own parameters are fields of the base ComponentParameters (plant_components.hpp),
  // declared in the component's header; defaults: off, with typical values for when on.
  ValveDynamics valve_dynamics{};  ///< [valve] dynamics (plant_components.hpp)
  CylinderModel cylinder{};        ///< [plant] model (plant_components.hpp)
  FrictionModel friction{};        ///< [friction] model (plant_components.hpp)

  /// True when every option of the rig is off: the plant is eqs. (1)-(2) (Actuator), byte for
  /// byte the paper's.
  [[nodiscard]] bool is_paper_plant() const noexcept {
    return valve_dynamics == ValveDynamics{} && cylinder == CylinderModel{} &&
           friction == FrictionModel{} && !end_stops && !pressure_limits;
  }

  /// The scenario keys ([plant] and [valve]) with their tags, parameters.hpp. constexpr, so
  /// that the lists derived from the tags (the fit's quantities, the Monte Carlo draws) are
  /// constants.
  template <class V>
  static constexpr void describe(V& v);

  /// Records every problem (field, value, allowed range) in `problems`.
  void validate(check::Problems& problems) const;
  /// Throws ValidationError (a std::invalid_argument) listing every problem.
  void validate() const;
};

/// Whether the plant's components add the timeseries columns `c` (plant_components.hpp).
[[nodiscard]] constexpr bool plant_records(const ActuatorParams& p, ComponentColumns c) noexcept {
  return p.valve_dynamics.info().columns == c || p.cylinder.info().columns == c;
}

/// Plant state x = [y, ẏ, p_L]: the plant's own (Actuator::StateVector), and the outputs the
/// controllers read (Measurement).
struct State {
  double y_m = 0.0;       ///< Piston displacement y [m].
  double v_m_s = 0.0;     ///< Piston velocity ẏ [m/s].
  double p_L_pa = 0.0;    ///< Load pressure p_L [Pa].
};

/// The sensors' reading of a state: all three states (Section III).
[[nodiscard]] inline Measurement measure(const State& x) noexcept { return {x.y_m, x.v_m_s, x.p_L_pa}; }

/// Time derivative of State: [ẏ, ÿ, ṗ_L] in [m/s, m/s², Pa/s].
struct StateDerivative {
  double dy_m_s = 0.0;
  double dv_m_s2 = 0.0;
  double dp_L_pa_s = 0.0;
};

/// The actuator: validated parameters plus the right-hand side of eqs. (1)-(2).
///
/// What the simulation loops ask of a plant (and what a richer plant, with valve dynamics or
/// two chambers, provides in the same names): kNumStates, kStates (name, unit, error scale),
/// StateVector, initial(), derivatives(t, x, u, dx/dt), measure() (y, ẏ, p_L as the
/// controllers read them), outputs() (y, ẏ, p_L as the recorder reports them), sat()
/// (the spool limits the recorder reports against), and used_states() and state(i) (which
/// places of x it fills, with what) for linearize, the C API and the FMUs.
class Actuator {
 public:
  static constexpr std::size_t kNumStates = 3;
  using StateVector = std::array<double, kNumStates>;
  /// u enters p_L's rate alone, affinely in sat(u) on each side of u = 0 (eq. 2), and ÿ does
  /// not depend on it: what the sliding-mode integration of a relay law rests on
  /// (sim/sliding_system.hpp).
  static constexpr bool kSpoolDrivesLoadPressureOnly = true;
  /// y, ẏ, p_L with the scales of their error control: 1 cm, 1 cm/s, 1 bar.
  static constexpr std::array<StateInfo, kNumStates> kStates{
      {{"y", "m", 0.01}, {"y_dot", "m/s", 0.01}, {"p_L", "Pa", 1e5}}};

  /// Validates `params` and `load` (throws std::invalid_argument) and precomputes constant
  /// groups. F_L(t) = load.force_n(t, params.load_force_n).
  explicit Actuator(const ActuatorParams& params, const LoadProfile& load = {});

  [[nodiscard]] const ActuatorParams& params() const noexcept { return p_; }
  [[nodiscard]] const LoadProfile& load() const noexcept { return load_; }
  [[nodiscard]] const ValveModel& valve() const noexcept { return valve_; }

  /// Every place of x is used.
  [[nodiscard]] static constexpr UsedStates used_states() noexcept {
    UsedStates u;
    for (std::size_t i = 0; i < kNumStates; ++i) u.push_back(i);
    return u;
  }
  [[nodiscard]] static constexpr StateInfo state(std::size_t i) noexcept {
    return i < kNumStates ? kStates[i] : StateInfo{};
  }

  /// The state vector that starts from y, ẏ, p_L = x0.
  [[nodiscard]] static StateVector initial(const State& x0) noexcept { return {x0.y_m, x0.v_m_s, x0.p_L_pa}; }
  /// y, ẏ, p_L of a state vector.
  [[nodiscard]] static State outputs(const StateVector& x) noexcept { return {x[0], x[1], x[2]}; }
  /// What the sensors read of it.
  [[nodiscard]] static Measurement measure(const StateVector& x) noexcept { return {x[0], x[1], x[2]}; }

  /// dx/dt at time t for a commanded spool u [m] (eqs. 1-2, with the load profile's F_L(t)).
  void derivatives(double t_s, const StateVector& x, double u_m, StateVector& dxdt) const noexcept {
    StateDerivative d;
    derivatives(t_s, outputs(x), u_m, d);
    dxdt[0] = d.dy_m_s;
    dxdt[1] = d.dv_m_s2;
    dxdt[2] = d.dp_L_pa_s;
  }

  // The right-hand side is defined inline (below): the closed loop calls it at every
  // integrator stage, and across a translation unit the call and its spills were a tenth of
  // a run's time.

  /// Right-hand side of eqs. (1)-(2) for a commanded spool u [m] and the constant load
  /// plant.load_force_n; sat(u) is applied here.
  void derivatives(const State& x, double u_m, StateDerivative& dxdt) const noexcept {
    derivatives_with_load(x, u_m, p_.load_force_n, dxdt);
  }
  /// The same at time t, with the load F_L(t) of the profile.
  void derivatives(double t_s, const State& x, double u_m, StateDerivative& dxdt) const noexcept {
    derivatives_with_load(x, u_m, load_.force_n(t_s, p_.load_force_n), dxdt);
  }
  /// Eqs. (1)-(2) with the external load given [N].
  void derivatives_with_load(const State& x, double u_m, double load_force_n,
                             StateDerivative& dxdt) const noexcept;

  /// Eqs. (1)-(2) as affine in the spool: `at_closed` is dx/dt at sat(u) = 0, and ṗ_L grows
  /// by gain_open·sat(u), with the gain 4β_e/V_t · C_d ω/√ρ · √(p_s ∓ p_L) of a spool opened
  /// positive (gain_pos) or negative (gain_neg) [Pa/(s·m)].
  void spool_affine_rates(double t_s, const StateVector& x, StateVector& at_closed, double& gain_pos,
                          double& gain_neg) const noexcept {
    derivatives(t_s, x, 0.0, at_closed);
    const double k = c_.pressure_gain_pa_m3 * c_.flow_gain;
    gain_pos = k * pressure_drop_root(c_.supply_pressure_pa, x[2], 1.0, c_.law);
    gain_neg = k * pressure_drop_root(c_.supply_pressure_pa, x[2], -1.0, c_.law);
  }

  /// Valve load flow Q(sat u, p_L) [m³/s] (docs/design.md §1).
  [[nodiscard]] double valve_flow(double u_m, double p_L_pa) const noexcept {
    return valve_.flow(sat(u_m), p_L_pa);
  }

  [[nodiscard]] double sat(double u_m) const noexcept { return ehs::sat(u_m, p_.spool); }

 private:
  ActuatorParams p_;
  LoadProfile load_;
  ValveModel valve_;
  PlantCoefficients<double> c_;  // 1/m, 4 β_e/V_t, C_d ω/√ρ, ... (actuator_rates.hpp)
};

/// The constant groups of eqs. (1)-(2) for a plant's parameters (actuator_rates.hpp): the
/// one place both plants (Actuator, RigActuator) take them from.
[[nodiscard]] inline PlantCoefficients<double> plant_coefficients(const ActuatorParams& p) {
  return plant_coefficients(p.mass_kg, p.damping_n_s_m, p.stiffness_n_m, p.piston_area_m2, p.bulk_modulus_pa,
                            p.half_volume_m3, p.leakage_m3_s_pa, p.discharge_coeff, p.area_gradient_m,
                            p.oil_density_kg_m3, p.supply_pressure_pa, p.valve_law);
}

template <class T, class Params>
PlantCoefficients<T> plant_coefficients_in(const Params& p) {
  using P = ActuatorParams;
  const auto read = [&p](double P::*member) { return read_number<T>(p, member); };
  return plant_coefficients(read(&P::mass_kg), read(&P::damping_n_s_m), read(&P::stiffness_n_m),
                            read(&P::piston_area_m2), read(&P::bulk_modulus_pa), read(&P::half_volume_m3),
                            read(&P::leakage_m3_s_pa), read(&P::discharge_coeff), read(&P::area_gradient_m),
                            read(&P::oil_density_kg_m3), read(&P::supply_pressure_pa), p.valve_law);
}

/// The valve law of the plant's parameters (the true plant's, or the nominal one a
/// controller assumes).
[[nodiscard]] inline ValveModel valve_model(const ActuatorParams& p) noexcept {
  return ValveModel(p.discharge_coeff, p.area_gradient_m, p.oil_density_kg_m3, p.supply_pressure_pa, p.valve_law,
                    p.spool);
}

inline void Actuator::derivatives_with_load(const State& x, double u_m, double load_force_n,
                                            StateDerivative& dxdt) const noexcept {
  // Eqs. (1)-(2), in the one law that identification differentiates (actuator_rates.hpp).
  plant_rates(c_, x.y_m, x.v_m_s, x.p_L_pa, sat(u_m), load_force_n, dxdt.dy_m_s, dxdt.dv_m_s2, dxdt.dp_L_pa_s);
}

/// θ_z0(p_L, u) = √(p_s − sgn(u)·p_L), eq. (3) with the sign inside the root (docs/design.md §2)
/// [√Pa]. Clamped at 0 for |p_L| ≥ p_s.
[[nodiscard]] double theta_z0(const ActuatorParams& p, double p_L_pa, double u_m) noexcept;
/// θ_z1 = V_t √ρ / (4 β_e C_d ω), eq. (4)   [m²·√(kg/m³)/Pa].
[[nodiscard]] double theta_z1(const ActuatorParams& p) noexcept;
/// θ_z2 = A_p √ρ / (C_d ω), eq. (5)   [m·√(kg/m³)].
[[nodiscard]] double theta_z2(const ActuatorParams& p) noexcept;
/// θ_z3 = C_tl √ρ / (C_d ω)   [m²·√(kg/m³)/(s·Pa)]: the leakage group that makes eq. (7) the same equation as (2).
/// Eq. (6) as printed has an extra 1/A_p, C_tl √ρ/(A_p C_d ω); with it, (7) would not follow
/// from (2) (the leakage term would be 1/A_p ≈ 5000 times too large). See theta_z3_as_printed.
[[nodiscard]] double theta_z3(const ActuatorParams& p) noexcept;
/// Eq. (6) exactly as printed, C_tl √ρ / (A_p C_d ω); kept for comparison only.
[[nodiscard]] double theta_z3_as_printed(const ActuatorParams& p) noexcept;

/// Right-hand side of eq. (9), θ_z1 ṗ_L = −θ_z2 ẏ − θ_z3 p_L + θ_z0 u − δ̄, with
/// δ̄ = θ_z0 δ (eq. 10) and δ = u − sat(u) (eq. 8). Returns θ_z1·ṗ_L. It equals θ_z1 times the
/// ṗ_L of eq. (2) wherever the valve root is not clamped (|p_L| < p_s).
[[nodiscard]] double scaled_pressure_rate_eq9(const ActuatorParams& p, const State& x,
                                              double u_m) noexcept;

/// δ̄ = θ_z0(p_L, u)·(u − sat u), eq. (10).
[[nodiscard]] double delta_bar(const ActuatorParams& p, double p_L_pa, double u_m) noexcept;

// The texts around each slot's list of components in its key's doc (kChoiceDoc).
inline constexpr std::string_view kNoText{};
inline constexpr std::string_view kCylinderDocHead = "Cylinder: ";
inline constexpr std::string_view kCylinderDocTail =
    ". With two chambers the controller reads p_L = p_A − (A_B/A_A) p_B.";
inline constexpr std::string_view kSpoolDocHead = "Spool dynamics after sat(u): ";
inline constexpr std::string_view kSpoolDocTail = ". The flow reads x_v clamped to the spool limits.";
inline constexpr std::string_view kFrictionDocTail = ".";

template <class V>
constexpr void ActuatorParams::describe(V& v) {
  using P = ActuatorParams;
  // Tags (parameters.hpp): fit = estimable by `identify` and searched on a log scale; rig =
  // read by the true plant alone.
  constexpr ParameterTags rig{.rig_only = true};
  v.section("plant");  // eqs. (1)-(2), Table I
  v.number("mass_kg", "kg", "> 0", "Load mass m (eq. 1).",
           {.symbol = "m", .estimable = true, .log_scale = true, .draw = 0,
            .spread_doc = "Spread of the true m around plant.mass_kg (X% of it, or X kg)."},
           &P::mass_kg);
  v.number("damping_n_s_m", "N·s/m", ">= 0", "Viscous damping b (eq. 1).",
           {.symbol = "b", .estimable = true, .log_scale = true, .draw = 1, .spread_doc = "Spread of the true b."},
           &P::damping_n_s_m);
  v.number("stiffness_n_m", "N/m", ">= 0", "Load spring constant k (eq. 1).",
           {.symbol = "k", .estimable = true, .log_scale = true}, &P::stiffness_n_m);
  v.number("piston_area_m2", "m²", "> 0", "Piston area A_p (eqs. 1-2).",
           {.symbol = "A_p", .estimable = true, .log_scale = true}, &P::piston_area_m2);
  v.number("load_force_n", "N", "finite", "Constant external load F_L (eq. 1).",
           {.symbol = "F_L", .estimable = true, .draw = 7,
            .spread_doc = "Spread of the true F_L; the paper's is 0, so give it in N (\"uniform 50\")."},
           &P::load_force_n);
  v.number("bulk_modulus_pa", "Pa", "> 0", "Effective bulk modulus β_e (eq. 2).",
           {.symbol = "β_e", .estimable = true, .log_scale = true, .draw = 2, .spread_doc = "Spread of the true β_e."},
           &P::bulk_modulus_pa);
  v.number("half_volume_m3", "m³", "> 0", "Half-volume of the cylinder V_t (eq. 2).",
           {.symbol = "V_t", .estimable = true, .log_scale = true, .draw = 5, .spread_doc = "Spread of the true V_t."},
           &P::half_volume_m3);
  v.number("leakage_m3_s_pa", "m³/(s·Pa)", ">= 0", "Total leakage coefficient C_tl (eq. 2).",
           {.symbol = "C_tl", .estimable = true, .log_scale = true, .draw = 3, .spread_doc = "Spread of the true C_tl."},
           &P::leakage_m3_s_pa);
  v.number("oil_density_kg_m3", "kg/m³", "> 0", "Oil density ρ (eq. 2).",
           {.symbol = "ρ", .estimable = true, .log_scale = true}, &P::oil_density_kg_m3);
  v.number("supply_pressure_pa", "Pa", "> 0", "Supply pressure p_s (eq. 2); 40e5 = 40 bar.",
           {.symbol = "p_s", .estimable = true, .log_scale = true, .draw = 6,
            .spread_doc = "Spread of the true p_s (the controller keeps its nominal p_s)."},
           &P::supply_pressure_pa);
  // The cylinder beyond eq. (2) (two_chamber.hpp).
  v.choice("model", kChoiceDoc<CylinderRegistry, kCylinderDocHead, kCylinderDocTail>, CylinderModel::kNames,
           &P::cylinder, parse_cylinder_model, rig);
  v.number("stroke_m", "m", "> 0",
           "Piston stroke L: y_d must stay in [0, L] over the horizon, or the scenario is refused; the end stops "
           "and the two-chamber volumes use it.",
           rig, &P::stroke_m);
  ComponentParameters::describe<P>(v, "plant");
  v.section("valve");  // the servo-valve and its saturation, eqs. (2), (8)
  v.choice("law",
           "Load-flow law: \"signed\" = √(p_s − sgn(x_v)·p_L), flow reverses with the spool (docs/design.md §1); "
           "\"unsigned\" = √(p_s − p_L), for the sensitivity study only.",
           {"signed", "unsigned"}, &P::valve_law, parse_valve_law);
  v.number("discharge_coeff", "-", "> 0", "Discharge coefficient C_d (eq. 2).",
           {.symbol = "C_d", .estimable = true, .log_scale = true, .draw = 4,
            .spread_doc = "Spread of the true C_d, and so of the valve gain C_d·ω."},
           &P::discharge_coeff);
  v.number("area_gradient_m", "m", "> 0", "Area gradient of the spool ω (eq. 2).",
           {.symbol = "ω", .estimable = true, .log_scale = true}, &P::area_gradient_m);
  v.number("spool_lower_m", "m", "< 0", "Lower spool limit u_l of sat(u) (eq. 8).", &P::spool, &SpoolLimits::lower_m);
  v.number("spool_upper_m", "m", "> 0", "Upper spool limit u_u of sat(u) (eq. 8).", &P::spool, &SpoolLimits::upper_m);
  // The rig's physics (rig_actuator.hpp, docs/fidelity.md): each off by default.
  v.choice("dynamics", kChoiceDoc<SpoolRegistry, kSpoolDocHead, kSpoolDocTail>, ValveDynamics::kNames,
           &P::valve_dynamics, parse_valve_dynamics, rig);
  ComponentParameters::describe<P>(v, "valve");
  v.section("friction");  // the rig's physics from here on
  v.choice("model", kChoiceDoc<FrictionRegistry, kNoText, kFrictionDocTail>, FrictionModel::kNames, &P::friction,
           parse_friction_model, rig);
  ComponentParameters::describe<P>(v, "friction");
  v.section("end_stops");
  ComponentParameters::describe<P>(v, "end_stops");
  v.section("pressure_limits");
  ComponentParameters::describe<P>(v, "pressure_limits");
}

}  // namespace ehs
