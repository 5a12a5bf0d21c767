#pragma once
/// \file How a parameter struct lists its scenario keys, once, next to its members.
///
/// A struct T of parameters (ActuatorParams, each controller's configuration, each
/// reference's parameters) has a static `describe(v)` that calls, in file order, a visitor's
///   v.section(name)                                        the section of the keys that follow
///   v.number(key, unit, allowed, doc, &T::member)          a double
///   v.number(key, unit, allowed, doc, tags, &T::member)    a double with its ParameterTags
///   v.flag(key, doc, &T::member[, tags])                   a bool
///   v.choice(key, doc, names, &T::member, parse[, tags])   an enum; to_string(E) by ADL
///   v.numbers(key, unit, allowed, doc, &T::member)         a std::vector<double>
///   v.text(key, allowed, doc, &T::member)                  a std::string
///   v.integer(key, min, max, doc, &T::member)              an unsigned integer in [min, max]
///   v.number_or_plant(key, unit, allowed, doc, &T::member, &ActuatorParams::m)
///   v.choice_or_plant(key, doc, names, &T::member, parse, &ActuatorParams::m)
///                                                          an override of the nominal plant's
///                                                          value (std::optional; unset: the plant's)
/// with member pointers, so that the visitor can read and write the field of any T it finds
/// (a number may also be reached by a path of them: &T::spool, &SpoolLimits::lower_m).
/// The core only declares the keys: ehs::io turns them into the scenario file's schema (the
/// parser, `--set`, `ehsctl check`, summary.json, the key table of docs/scenarios.md), and
/// the tuner and identification find parameters by the same keys. (Pinocchio's visitors
/// and Boost.Describe do the same: one declaration, many readers.)

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ehs {

struct ActuatorParams;

/// What a plant parameter may be beyond its bound, declared beside it in describe(), so that
/// every reader derives its list from the one declaration: identification's quantities
/// (estimable, log_scale, symbol), the Monte Carlo spreads (draw, spread_doc) and the
/// parameters only the true plant reads (rig_only: the controllers' nominal plant and their
/// FMUs leave them out). Untagged: none of these.
struct ParameterTags {
  std::string_view symbol{};      ///< As the paper writes it ("m", "β_e"): messages and figures.
  bool estimable = false;         ///< Enters the model `identify` fits: `--estimate` may name it.
  bool log_scale = false;         ///< Searched as its logarithm (a positive value, whose size spans decades).
  bool rig_only = false;          ///< Only the true plant reads it (the rig's physics, the stroke).
  /// Its place among the Monte Carlo draws and runs.csv's columns (kNoDraw: never spread). A
  /// fixed order: a new one takes the next number, never an old one, or every seed's plants change.
  std::size_t draw = kNoDraw;
  std::string_view spread_doc{};  ///< The doc of its [uncertainty] key.
  static constexpr std::size_t kNoDraw = static_cast<std::size_t>(-1);
};

/// The member `m` of a base C of P (a component's parameters inside the plant's, plant_components.hpp)
/// as a member of P: what a component's describe<P>() hands the visitor, whose member pointers are
/// all of P.
template <class P, class M, class C>
[[nodiscard]] constexpr M P::*member_of(M C::*m) noexcept {
  return static_cast<M P::*>(m);
}

/// A number of the plant's parameters in the scalar T: `source.*member`, or, where the source
/// carries numbers of its own (identification's estimates as dual numbers: a
/// `number<T>(double ActuatorParams::*)` member), the source's. Every component reads its
/// constants through this, so the one constructor builds it for simulation and for the fit.
template <class T, class Source, class C>
[[nodiscard]] constexpr T read_number(const Source& source, double C::*member) {
  if constexpr (requires { source.template number<T>(member); }) {
    return source.template number<T>(member);
  } else {
    return T(source.*member);
  }
}

/// A visitor that ignores every field: the protocol above in code, for the concept below.
template <class T>
struct NullFieldVisitor {
  using Names = std::initializer_list<std::string_view>;
  constexpr void section(std::string_view) noexcept {}
  template <class... Path>
  constexpr void number(std::string_view, std::string_view, std::string_view, std::string_view, Path...) noexcept {}
  template <class... Path>
  constexpr void number(std::string_view, std::string_view, std::string_view, std::string_view, ParameterTags,
                        Path...) noexcept {}
  constexpr void flag(std::string_view, std::string_view, bool T::*, ParameterTags = {}) noexcept {}
  template <class E, class Parse>
  constexpr void choice(std::string_view, std::string_view, Names, E T::*, Parse, ParameterTags = {}) noexcept {}
  template <class E, class Parse, std::size_t N>
  constexpr void choice(std::string_view, std::string_view, const std::array<std::string_view, N>&, E T::*, Parse,
                        ParameterTags = {}) noexcept {}
  void numbers(std::string_view, std::string_view, std::string_view, std::string_view,
               std::vector<double> T::*) noexcept {}
  void text(std::string_view, std::string_view, std::string_view, std::string T::*) noexcept {}
  template <class I>
  void integer(std::string_view, std::uint64_t, std::uint64_t, std::string_view, I T::*) noexcept {}
  void number_or_plant(std::string_view, std::string_view, std::string_view, std::string_view,
                       std::optional<double> T::*, double ActuatorParams::*) noexcept {}
  template <class E, class Parse>
  void choice_or_plant(std::string_view, std::string_view, Names, std::optional<E> T::*, Parse,
                       E ActuatorParams::*) noexcept {}
};

/// A parameter struct that lists its keys.
template <class T>
concept DescribedParameters = requires(NullFieldVisitor<T>& v) { T::describe(v); };

/// What a number's `allowed` text says of its value alone, as a type: the check every described
/// number gets (validation.hpp: check_value_bounds) and the identification's search (a log
/// scale for a positive one) read it, not the text.
enum class ValueBound {
  finite,        ///< "finite"
  positive,      ///< "> 0", alone or before a bound on another key ("> 0, < ...")
  non_negative,  ///< ">= 0", the same
  negative,      ///< "< 0"
  positive_or_infinite,  ///< "> 0, or inf": a bound whose infinity turns a term off
  relational,    ///< a bound on another key only (">= coulomb_force_n"): its validate() checks it
};

/// The bound `allowed` starts with, up to its first comma or semicolon.
[[nodiscard]] constexpr ValueBound value_bound(std::string_view allowed) noexcept {
  if (allowed == "> 0, or inf") return ValueBound::positive_or_infinite;
  const std::string_view first = allowed.substr(0, allowed.find_first_of(",;"));
  if (first == "finite") return ValueBound::finite;
  if (first == "> 0") return ValueBound::positive;
  if (first == ">= 0") return ValueBound::non_negative;
  if (first == "< 0") return ValueBound::negative;
  return ValueBound::relational;
}

}  // namespace ehs
