#pragma once
/// \file The two-chamber cylinder behind a critical-centre four-way valve: the rig's
/// hydraulics where the paper's eq. (2) lumps them into one load pressure. A plant component
/// (plant_components.hpp) with the states p_A and p_B, written once on a scalar T (double to
/// simulate, a dual number to identify).
///
/// Chambers A (cap side, area A_A) and B (rod side, A_B ≤ A_A for a single-rod cylinder),
/// each with its pressure, volume and continuity equation (Merritt, Hydraulic Control
/// Systems, §5.2; Jelali & Kroll, §3.3):
///   V_A(y) = V_A0 + A_A y,          V_B(y) = V_B0 + A_B (L − y)
///   ṗ_A = β_e/V_A ( Q_A − A_A ẏ − C_i (p_A − p_B) − C_e p_A − Q_rA )
///   ṗ_B = β_e/V_B (−Q_B + A_B ẏ + C_i (p_A − p_B) − C_e p_B − Q_rB )
/// with the valve's metering edges, k = C_d ω √(2/ρ) and R the orifice root below:
///   x_v ≥ 0:  Q_A = k x_v R(p_s − p_A)  (P→A),   Q_B = k x_v R(p_B − p_T)  (B→T)
///   x_v < 0:  Q_A = k x_v R(p_A − p_T)  (A→T),   Q_B = k x_v R(p_s − p_B)  (P→B)
/// The piston feels A_A p_A − A_B p_B = A_A p_L with
///   p_L = p_A − (A_B/A_A) p_B,
/// the load pressure the paper's controller reads: it is the one pressure that enters the force
/// balance (1) with the area A_p = A_A, so eq. (1) holds exactly and only eq. (2) is the
/// approximation. With A_A = A_B, V_A = V_B = V_t/2 held constant, C_i = C_tl, C_e = 0 and
/// p_A + p_B = p_s, p_L obeys eq. (2) exactly (docs/fidelity.md derives it).
///
/// Pressure limits (optional, smooth): a chamber cannot fall below the oil's cavitation
/// pressure (its emptying rate fades to 0 over a band above it, and what still flows out opens
/// a void that the inflow must refill before the pressure rises again), and a relief valve from each
/// chamber to tank opens at its set pressure with a flow that grows linearly past it, rounded
/// over the same band. Pressures are gauge pressures, tank at p_T.

#include <array>
#include <cmath>
#include <string_view>

#include "ehs/core/model/component_columns.hpp"
#include "ehs/core/parameters.hpp"
#include "ehs/core/state_info.hpp"
#include "ehs/core/validation.hpp"

namespace ehs {

/// The orifice root sgn(Δp)·√|Δp| [√Pa], made C¹ at Δp = 0: below the transition pressure
/// p_tr it is √p_tr·(5s − s³)/4 with s = Δp/p_tr, which meets the root and its slope at
/// |Δp| = p_tr and is laminar-like (linear) at 0. The exact root's infinite slope at 0 would
/// stall every error-controlled step through a reversal. p_tr = 0: the exact root.
template <class T>
[[nodiscard]] T orifice_root(const T& dp_pa, double transition_pa) noexcept {
  using std::abs;
  using std::sqrt;
  if (abs(dp_pa) >= transition_pa) return dp_pa < 0.0 ? T(-sqrt(-dp_pa)) : T(sqrt(dp_pa));
  const T s = dp_pa / transition_pa;
  return std::sqrt(transition_pa) * s * (5.0 - s * s) * 0.25;
}

/// The smooth ramp ∫ step: 0 below 0, x − b/2 above b, x²/(2b) between [Pa] (b > 0).
template <class T>
[[nodiscard]] constexpr T smooth_ramp(const T& x, double band) noexcept {
  if (x <= 0.0) return T(0.0);
  if (x >= band) return x - 0.5 * band;
  return 0.5 * x * x / band;
}

/// The smooth step from 0 at x ≤ 0 to 1 at x ≥ 1 (3x² − 2x³).
template <class T>
[[nodiscard]] constexpr T smooth_step(const T& x) noexcept {
  if (x <= 0.0) return T(0.0);
  if (x >= 1.0) return T(1.0);
  return x * x * (3.0 - 2.0 * x);
}

/// The [pressure_limits] keys: the chambers' cavitation floor and relief valves, a force-free
/// part of the plant switched by its `enabled` flag (it acts on the two-chamber cylinder).
struct PressureLimitsParameters {
  bool pressure_limits = false;              ///< [pressure_limits] enabled (two_chamber)
  double cavitation_pressure_pa = -0.95e5;   ///< p_cav, gauge [Pa] (≈ 6 kPa absolute)
  double relief_pressure_pa = 50e5;          ///< p_relief, gauge [Pa]
  double relief_gradient_m3_s_pa = 2e-11;    ///< G [m³/(s·Pa)]
  double pressure_band_pa = 1e4;             ///< The rounding band of both limits [Pa]

  template <class P, class V>
  static constexpr void describe(V& v, std::string_view section) {
    if (section != "pressure_limits") return;
    using S = PressureLimitsParameters;
    constexpr ParameterTags rig{.rig_only = true};
    v.flag("enabled", "Cavitation floor and relief valves on the chambers (plant.model = \"two_chamber\").",
           member_of<P>(&S::pressure_limits), rig);
    v.number("cavitation_pressure_pa", "Pa", "finite, < relief_pressure_pa",
             "Gauge pressure a chamber cannot fall below (oil's vapour/air-release pressure).", rig,
             member_of<P>(&S::cavitation_pressure_pa));
    v.number("relief_pressure_pa", "Pa", "> tank_pressure_pa", "Set (cracking) pressure of each chamber's relief valve.",
             rig, member_of<P>(&S::relief_pressure_pa));
    v.number("relief_gradient_m3_s_pa", "m³/(s·Pa)", "> 0", "Relief flow per pascal past the set pressure.", rig,
             member_of<P>(&S::relief_gradient_m3_s_pa));
    v.number("band_pa", "Pa", "> 0", "Band over which both limits are rounded.", rig,
             member_of<P>(&S::pressure_band_pa));
  }

  /// p_relief > p_T, and p_cav < p_relief.
  template <class P>
  static void validate(const P& p, check::Problems& problems) {
    if (problems.finite("pressure_limits.relief_pressure_pa", p.relief_pressure_pa) &&
        std::isfinite(p.tank_pressure_pa) && !(p.relief_pressure_pa > p.tank_pressure_pa)) {
      problems.add("pressure_limits.relief_pressure_pa", p.relief_pressure_pa,
                   "must be > plant.tank_pressure_pa = " + check::format_value(p.tank_pressure_pa));
    } else if (std::isfinite(p.cavitation_pressure_pa) && std::isfinite(p.relief_pressure_pa) &&
               !(p.cavitation_pressure_pa < p.relief_pressure_pa)) {
      problems.add("pressure_limits.cavitation_pressure_pa", p.cavitation_pressure_pa,
                   "must be < pressure_limits.relief_pressure_pa = " + check::format_value(p.relief_pressure_pa));
    }
  }
};

/// Cavitation floor and relief valves of the chambers, as the rates read them.
struct PressureLimits {
  using Parameters = PressureLimitsParameters;
  bool enabled = false;
  double cavitation_pa = 0.0;  ///< p_cav [Pa], gauge
  double relief_pa = 0.0;      ///< p_relief [Pa], gauge
  double relief_gradient_m3_s_pa = 0.0;  ///< G: Q_r = G (p − p_relief) well past the set point
  double band_pa = 1.0;        ///< The band both are rounded over [Pa], > 0

  /// The relief valve's flow to tank from a chamber at p [m³/s].
  template <class T>
  [[nodiscard]] constexpr T relief_flow(const T& p_pa) const noexcept {
    return enabled ? T(relief_gradient_m3_s_pa * smooth_ramp(T(p_pa - relief_pa), band_pa)) : T(0.0);
  }
  /// A chamber's ṗ [Pa/s] and the rate of its void V_v [m³/s], from its pressure p, its void
  /// and its net oil inflow Q [m³/s] (whose unlimited ṗ is β_e Q / V):
  ///  - emptying (Q < 0): the fraction f = smooth_step((p − p_cav)/band) of the outflow lowers
  ///    p, the rest opens the void: ṗ = f β_e Q/V, V̇_v = −(1 − f) Q. At the floor (f = 0) the
  ///    pressure holds and the void grows by what flows out;
  ///  - filling (Q ≥ 0): the void closes first, with g = smooth_step(V_v / kVoidBand_m3):
  ///    V̇_v = −g Q, ṗ = (1 − g) β_e Q/V. The pressure rises only once the void is refilled,
  ///    so a chamber that cavitated recovers in the time its inflow takes to refill it.
  /// Without limits: ṗ = β_e Q/V and the void stays 0.
  template <class T>
  constexpr void chamber_rates(const T& p_pa, const T& void_m3, const T& inflow_m3_s, const T& bulk_over_volume,
                               T& dp_dt, T& dvoid_dt) const noexcept {
    const T free_rate = bulk_over_volume * inflow_m3_s;
    if (!enabled) {
      dp_dt = free_rate;
      dvoid_dt = T(0.0);
    } else if (inflow_m3_s < 0.0) {
      const T f = smooth_step(T((p_pa - cavitation_pa) / band_pa));
      dp_dt = f * free_rate;
      dvoid_dt = -(1.0 - f) * inflow_m3_s;
    } else {
      const T g = smooth_step(T(void_m3 / kVoidBand_m3));
      dp_dt = (1.0 - g) * free_rate;
      dvoid_dt = -g * inflow_m3_s;
    }
  }
  /// The void below which the chamber counts as full [m³]: 1 mm³, a thousandth of a cm³ void.
  static constexpr double kVoidBand_m3 = 1e-9;
};

/// The chamber pressures (p_A, p_B) of a cylinder at rest with load pressure p_L: the ones a
/// moving piston settles to, where the edges' flows are in the area ratio α = A_B/A_A
/// (Q_B = α Q_A, so p_B − p_T = α²(p_s − p_A)), with p_A − α p_B = p_L:
///   p_A = (p_L + α p_T + α³ p_s)/(1 + α³).
/// For α = 1, p_T = 0: p_A = (p_s + p_L)/2, p_B = (p_s − p_L)/2 [Pa].
struct ChamberPressures {
  double p_A_pa = 0.0;
  double p_B_pa = 0.0;
};
[[nodiscard]] inline ChamberPressures chamber_pressures_at_rest(double p_L_pa, double area_ratio, double p_s_pa,
                                                                double p_T_pa) noexcept {
  const double a3 = area_ratio * area_ratio * area_ratio;
  const double p_A = (p_L_pa + area_ratio * p_T_pa + a3 * p_s_pa) / (1.0 + a3);
  return {p_A, (p_A - p_L_pa) / area_ratio};
}

/// The two-chamber cylinder's constants, in the scalar T.
template <class T>
struct TwoChamberConstants {
  T area_a_m2{};                 ///< A_A [m²]
  T area_b_m2{};                 ///< A_B [m²]
  T dead_volume_a_m3{};          ///< V_A0 [m³]
  T dead_volume_b_m3{};          ///< V_B0 [m³]
  T stroke_m{};                  ///< L [m]
  T bulk_modulus_pa{};           ///< β_e [Pa]
  T internal_leakage_m3_s_pa{};  ///< C_i [m³/(s·Pa)]
  T external_leakage_m3_s_pa{};  ///< C_e [m³/(s·Pa)]
  T edge_gain{};                 ///< k = C_d ω √(2/ρ) [m²/√(kg/m³)] per metre of spool
  double supply_pressure_pa = 0.0;      ///< p_s [Pa]
  double tank_pressure_pa = 0.0;        ///< p_T [Pa]
  double transition_pressure_pa = 0.0;  ///< p_tr of orifice_root [Pa]
  bool constant_volumes = false;        ///< V_A = V_A0, V_B = V_B0 (the reduction to eq. 2)
  PressureLimits limits{};
};

/// The two-chamber cylinder's plant.* keys and its valve.transition_pressure_pa.
struct TwoChamberParameters {
  double area_a_m2 = 2.01e-4;  ///< A_A, cap side [m²]
  double area_b_m2 = 2.01e-4;  ///< A_B, rod side [m²]
  /// V_A0, V_B0 [m³]: with these, each chamber holds V_t/2 at mid-stroke (8.7e-6 m³ − A·L/2).
  double dead_volume_a_m3 = 2.871e-6;
  double dead_volume_b_m3 = 2.871e-6;
  bool constant_volumes = false;              ///< V_A = V_A0, V_B = V_B0 (for the reduction to eq. 2)
  double internal_leakage_m3_s_pa = 2.5e-11;  ///< C_i across the piston [m³/(s·Pa)]
  double external_leakage_m3_s_pa = 0.0;      ///< C_e from each chamber to drain [m³/(s·Pa)]
  double tank_pressure_pa = 0.0;              ///< p_T [Pa]
  double valve_transition_pressure_pa = 1e4;  ///< p_tr of the orifice root [Pa]

  template <class P, class V>
  static constexpr void describe(V& v, std::string_view section) {
    using S = TwoChamberParameters;
    constexpr ParameterTags rig{.rig_only = true};
    if (section == "plant") {
      constexpr ParameterTags fit_rig{.estimable = true, .log_scale = true, .rig_only = true};
      const auto tagged = [&](std::string_view symbol) {
        ParameterTags t = fit_rig;
        t.symbol = symbol;
        return t;
      };
      v.number("area_a_m2", "m²", "> 0", "Cap-side area A_A (two_chamber); the controllers' A_p should be A_A.",
               tagged("A_A"),
               member_of<P>(&S::area_a_m2));
      v.number("area_b_m2", "m²", "> 0", "Rod-side (annulus) area A_B (two_chamber).", tagged("A_B"), member_of<P>(&S::area_b_m2));
      v.number("dead_volume_a_m3", "m³", "> 0", "Chamber A's volume at y = 0, V_A0 (two_chamber).", tagged("V_A0"),
               member_of<P>(&S::dead_volume_a_m3));
      v.number("dead_volume_b_m3", "m³", "> 0", "Chamber B's volume at y = L, V_B0 (two_chamber).", tagged("V_B0"),
               member_of<P>(&S::dead_volume_b_m3));
      v.flag("constant_volumes", "Hold V_A = V_A0 and V_B = V_B0 whatever y (two_chamber; the reduction to eq. 2).",
             member_of<P>(&S::constant_volumes), rig);
      v.number("internal_leakage_m3_s_pa", "m³/(s·Pa)", ">= 0", "Leakage across the piston C_i (two_chamber).",
               {.symbol = "C_i", .estimable = true, .log_scale = true, .rig_only = true, .draw = 13,
                .spread_doc = "Spread of the true plant.internal_leakage_m3_s_pa (two_chamber)."},
               member_of<P>(&S::internal_leakage_m3_s_pa));
      v.number("external_leakage_m3_s_pa", "m³/(s·Pa)", ">= 0", "Leakage from each chamber to drain C_e (two_chamber).",
               {.symbol = "C_e", .estimable = true, .log_scale = true, .rig_only = true, .draw = 14,
                .spread_doc = "Spread of the true plant.external_leakage_m3_s_pa (two_chamber)."},
               member_of<P>(&S::external_leakage_m3_s_pa));
      v.number("tank_pressure_pa", "Pa", ">= 0, < plant.supply_pressure_pa", "Tank pressure p_T (two_chamber).", rig,
               member_of<P>(&S::tank_pressure_pa));
    } else if (section == "valve") {
      v.number("transition_pressure_pa", "Pa", ">= 0",
               "Pressure drop below which a metering edge's root is rounded (plant.model = \"two_chamber\"); 0: exact.",
               rig, member_of<P>(&S::valve_transition_pressure_pa));
    }
  }

  /// p_T < p_s.
  template <class P>
  static void validate(const P& p, check::Problems& problems) {
    if (std::isfinite(p.tank_pressure_pa) && p.tank_pressure_pa >= 0.0 && std::isfinite(p.supply_pressure_pa) &&
        !(p.tank_pressure_pa < p.supply_pressure_pa)) {
      problems.add("plant.tank_pressure_pa", p.tank_pressure_pa,
                   "must be < plant.supply_pressure_pa = " + check::format_value(p.supply_pressure_pa));
    }
  }
};

/// Chambers A and B, their continuity equations and the valve's four metering edges.
template <class T = double>
class TwoChamberCylinder {
 public:
  using Parameters = TwoChamberParameters;
  static constexpr std::string_view kName = "two_chamber";
  static constexpr std::string_view kDescription =
      "p_A and p_B with their own continuity equations, a four-way valve's metering edges";
  /// The chambers' pressures (1 bar each: the error control's scales) and the volumes of
  /// their voids, where a chamber at the cavitation floor lost its oil (1 cm³ each; zero
  /// unless pressure_limits are on, and zero at rest).
  static constexpr std::array<StateInfo, 4> kStates{{{"p_A", "Pa", 1e5},
                                                     {"p_B", "Pa", 1e5},
                                                     {"void_A", "m³", 1e-6, true},
                                                     {"void_B", "m³", 1e-6, true}}};
  static constexpr ComponentColumns kColumns = ComponentColumns::chambers;
  /// The states identification searches at the start of each stretch of a log: the pressures.
  /// The voids start empty (a chamber full of oil), the state a rig's log starts from.
  static constexpr std::size_t kSearchedStates = 2;

  TwoChamberCylinder() = default;
  explicit TwoChamberCylinder(const TwoChamberConstants<T>& k) noexcept
      : k_(k), area_ratio_(k.area_b_m2 / k.area_a_m2), volume_floor_a_m3_(0.01 * k.dead_volume_a_m3),
        volume_floor_b_m3_(0.01 * k.dead_volume_b_m3) {}
  /// From the plant's parameters (ActuatorParams: the plant.*, valve.* and pressure_limits.*
  /// keys of the two-chamber cylinder).
  template <class Params>
    requires requires(const Params& p) { p.dead_volume_a_m3; }
  explicit TwoChamberCylinder(const Params& p) : TwoChamberCylinder(constants_of(p)) {}

  /// The states at rest with load pressure p_L [Pa] (chamber_pressures_at_rest).
  void initial(double p_L_pa, T* x) const noexcept {
    const ChamberPressures pc =
        chamber_pressures_at_rest(p_L_pa, area_ratio_, k_.supply_pressure_pa, k_.tank_pressure_pa);
    x[0] = pc.p_A_pa;
    x[1] = pc.p_B_pa;
    x[2] = 0.0;
    x[3] = 0.0;
  }
  /// α = A_B/A_A.
  [[nodiscard]] const T& area_ratio() const noexcept { return area_ratio_; }

  /// The chambers' volumes V_A(y) = V_A0 + A_A y and V_B(y) = V_B0 + A_B (L − y) [m³] (V_A0 and
  /// V_B0 with constant_volumes); a piston past its end (no stops) keeps 1 % of its dead volume.
  struct Volumes {
    T a_m3{};
    T b_m3{};
  };
  [[nodiscard]] Volumes volumes(const T& y_m) const noexcept {
    if (k_.constant_volumes) return {T(k_.dead_volume_a_m3), T(k_.dead_volume_b_m3)};
    return {at_least(T(k_.dead_volume_a_m3 + k_.area_a_m2 * y_m), volume_floor_a_m3_),
            at_least(T(k_.dead_volume_b_m3 + k_.area_b_m2 * (k_.stroke_m - y_m)), volume_floor_b_m3_)};
  }

  /// p_L = p_A − (A_B/A_A) p_B [Pa]: the force balance's pressure over A_A.
  [[nodiscard]] T load_pressure(const T* x) const noexcept { return x[0] - area_ratio_ * x[1]; }
  /// The continuity equations: writes ṗ_A, ṗ_B [Pa/s] and the voids' rates [m³/s]
  /// (PressureLimits::chamber_rates) for the piston at y [m], ẏ [m/s] and the metering spool
  /// x_v [m]; returns the piston force A_A p_A − A_B p_B [N].
  template <class X>
  T rates(const T& y_m, const T& v_m_s, const X& x_v_m, const T* x, T* dxdt) const noexcept {
    const T& p_A = x[0];
    const T& p_B = x[1];
    const double p_s = k_.supply_pressure_pa;
    const double p_T = k_.tank_pressure_pa;
    const double p_tr = k_.transition_pressure_pa;
    const T kx = k_.edge_gain * x_v_m;
    const T q_A = kx * orifice_root(x_v_m >= 0.0 ? T(p_s - p_A) : T(p_A - p_T), p_tr);  // into A
    const T q_B = kx * orifice_root(x_v_m >= 0.0 ? T(p_B - p_T) : T(p_s - p_B), p_tr);  // out of B
    const T q_int = k_.internal_leakage_m3_s_pa * (p_A - p_B);
    const Volumes vol = volumes(y_m);
    const T& V_A = vol.a_m3;
    const T& V_B = vol.b_m3;
    const T sum_A = q_A - k_.area_a_m2 * v_m_s - q_int - k_.external_leakage_m3_s_pa * p_A - k_.limits.relief_flow(p_A);
    const T sum_B = -q_B + k_.area_b_m2 * v_m_s + q_int - k_.external_leakage_m3_s_pa * p_B - k_.limits.relief_flow(p_B);
    k_.limits.chamber_rates(p_A, x[2], sum_A, T(k_.bulk_modulus_pa / V_A), dxdt[0], dxdt[2]);
    k_.limits.chamber_rates(p_B, x[3], sum_B, T(k_.bulk_modulus_pa / V_B), dxdt[1], dxdt[3]);
    return k_.area_a_m2 * p_A - k_.area_b_m2 * p_B;
  }

  [[nodiscard]] const TwoChamberConstants<T>& constants() const noexcept { return k_; }

 private:
  // std::max(a, b), in T.
  static T at_least(const T& a, const T& b) noexcept { return a < b ? b : a; }

  template <class Params>
  static TwoChamberConstants<T> constants_of(const Params& p) {
    using std::sqrt;
    TwoChamberConstants<T> k;
    using S = TwoChamberParameters;
    const auto read = [&p](auto member) { return read_number<T>(p, member); };
    k.area_a_m2 = read(&S::area_a_m2);
    k.area_b_m2 = read(&S::area_b_m2);
    k.dead_volume_a_m3 = read(&S::dead_volume_a_m3);
    k.dead_volume_b_m3 = read(&S::dead_volume_b_m3);
    k.stroke_m = T(p.stroke_m);
    k.bulk_modulus_pa = read(&Params::bulk_modulus_pa);
    k.internal_leakage_m3_s_pa = read(&S::internal_leakage_m3_s_pa);
    k.external_leakage_m3_s_pa = read(&S::external_leakage_m3_s_pa);
    k.edge_gain = read(&Params::discharge_coeff) * read(&Params::area_gradient_m) *
                  sqrt(2.0 / read(&Params::oil_density_kg_m3));
    k.supply_pressure_pa = p.supply_pressure_pa;
    k.tank_pressure_pa = p.tank_pressure_pa;
    k.transition_pressure_pa = p.valve_transition_pressure_pa;
    k.constant_volumes = p.constant_volumes;
    k.limits.enabled = p.pressure_limits;
    k.limits.cavitation_pa = p.cavitation_pressure_pa;
    k.limits.relief_pa = p.relief_pressure_pa;
    k.limits.relief_gradient_m3_s_pa = p.relief_gradient_m3_s_pa;
    k.limits.band_pa = p.pressure_band_pa;
    return k;
  }

  TwoChamberConstants<T> k_{};
  T area_ratio_{1.0};        // α = A_B/A_A
  T volume_floor_a_m3_{};    // 1 % of V_A0
  T volume_floor_b_m3_{};    // 1 % of V_B0
};

}  // namespace ehs
