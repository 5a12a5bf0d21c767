#pragma once
/// \file What every position controller sees and produces, and the shape the simulation
/// loops expect of it.
///
/// A controller is a pure law with explicit state (as Drake keeps a System apart from its
/// Context): `evaluate()` maps a measurement, a reference sample and the controller's own
/// continuous states to u and to those states' time derivatives. The continuous ("paper")
/// loop integrates those states with the plant; `update()` is the stateful, sampled-data
/// entry point that runs on a real valve.

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <string_view>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/model/measurement.hpp"
#include "ehs/core/reference/trajectory.hpp"
#include "ehs/core/state_info.hpp"

namespace ehs {

[[nodiscard]] inline bool is_finite(const ReferenceSample& r) noexcept {
  return std::isfinite(r.y_m) && std::isfinite(r.dy_m_s) && std::isfinite(r.ddy_m_s2) &&
         std::isfinite(r.dddy_m_s3);
}

/// A signal a law computes beyond the paper's fields of ControlSignals, declared by the law in
/// its kSignals (as kStates declares its states) and written to ControlSignals::own in that
/// order. The time series records it as a column of its name (sim/timeseries_columns.hpp), so
/// timeseries.csv, .npy, the MAT-file and Python's arrays have it for that law's runs; the C
/// API reads it by index (ehs_controller_signal_*). A name is unique among all laws' signals
/// and the columns: prefix it with the law's ("pid_p").
struct LawSignal {
  std::string_view name;         ///< the column's name
  std::string_view unit;         ///< SI; "" for a number without one
  std::string_view description;  ///< what it is, with its equation where it has one
};

/// A gain `ehsctl tune` searches by default for a law, and the interval it searches: a
/// registry entry's kTuneRanges (ehs/tune/gain_space.hpp checks each against the schema).
struct TuneRange {
  std::string_view key;  ///< the scenario key, "pid.k_p"
  double lower;
  double upper;
};

/// The tag of a law's constructor that trusts its configuration and plant: they were validated
/// where they were made (the validating constructor, or `ehsctl export-c` on the host), so it
/// neither checks nor throws. The laws' own sources (each law's .cpp, not its _config.cpp)
/// hold only such code, so that the embedded build (embedded/) compiles them with no
/// exceptions, no RTTI and no heap.
struct Prevalidated {
  explicit constexpr Prevalidated() = default;
};
inline constexpr Prevalidated kPrevalidated{};

/// The arithmetic a registry entry's make() builds its law in: Setup::Scalar where the setup
/// names one (the chip's single-precision build, ehs/embedded/ehs_mcu.cpp), else double. A law
/// that has no other arithmetic ignores it.
template <class Setup>
struct SetupScalarOf {
  using type = double;
};
template <class Setup>
  requires requires { typename Setup::Scalar; }
struct SetupScalarOf<Setup> {
  using type = typename Setup::Scalar;
};
template <class Setup>
using SetupScalar = typename SetupScalarOf<Setup>::type;

/// The most signals a law may declare.
inline constexpr std::size_t kMaxLawSignals = 6;

/// The signals a controller computes in one evaluation, kept for recording. The fields are
/// the paper's; another law fills e and u, and its own analogue of r, p_Ld and z where it has
/// one (its header says which), and leaves the rest at 0; what it has beyond them goes in
/// `own`, as its kSignals declare.
struct ControlSignals {
  double u_m = 0.0;          ///< Commanded spool position u, before saturation [m].
  double e_m = 0.0;          ///< Tracking error e = y_d − y, eq. (11) [m].
  double r_m_s = 0.0;        ///< Filtered error r = ė + k_e e, eq. (12) [m/s].
  double p_Ld_pa = 0.0;      ///< Virtual control p_Ld, eq. (18) [Pa].
  double z_pa = 0.0;         ///< Backstepping error z = p_L − p_Ld, eq. (16) [Pa].
  double v = 0.0;            ///< Bracket of eq. (25), v = θ_z0 u [√Pa·m].
  double theta_z0 = 0.0;     ///< θ_z0 used to form u, eq. (3) / docs/design.md §2 [√Pa].
  double sigma = 0.0;        ///< NN activation σ(z), eq. (23) [–].
  double delta_hat = 0.0;    ///< NN compensation δ̂ = ŵσ, eq. (26) [√Pa·m].
  double w_hat = 0.0;        ///< NN weight ŵ the evaluation used, eq. (26) [m·√Pa].
  bool measurement_ok = true;  ///< false when the inputs were not finite (u is then held).
  std::array<double, kMaxLawSignals> own{};  ///< The law's own signals, in its kSignals' order.
};

/// The signals a law declares beyond ControlSignals' fields: its kSignals, or none.
template <class Law>
[[nodiscard]] constexpr std::span<const LawSignal> law_signals() noexcept {
  if constexpr (requires { Law::kSignals; }) {
    static_assert(Law::kSignals.size() <= kMaxLawSignals, "a law declares at most kMaxLawSignals signals");
    return std::span<const LawSignal>(Law::kSignals);
  } else {
    return {};
  }
}

/// A controller usable by the simulation loops: a fixed-size vector of continuous states
/// with their names, units and error scales (kStates), a pure evaluate(), and the projection
/// applied to those states after each step.
template <class C>
concept ContinuousController =
    requires(const C& c, const Measurement& m, const ReferenceSample& ref,
             const typename C::StateVector& xc, typename C::StateVector& dxc,
             ControlSignals& out) {
      { C::kNumStates } -> std::convertible_to<std::size_t>;
      { C::kStates } -> std::convertible_to<std::array<StateInfo, C::kNumStates>>;
      { c.initial_state() } -> std::same_as<typename C::StateVector>;
      { c.evaluate(m, ref, xc, dxc, out) } noexcept;
      { c.project(xc) } noexcept -> std::same_as<typename C::StateVector>;
    };

}  // namespace ehs
