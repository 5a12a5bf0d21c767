#pragma once
/// \file The numbers a controller on a chip is built from, in one order: what `ehsctl export-c`
/// writes into the generated ehs_params.h/.c and what ehs_mcu.cpp reads back on the chip.
///
/// The order is the scenario schema's own: simulation.sample_time_s, then every key the law's
/// configuration structs declare (its registry entry's Configs, in their describe() order), then
/// every key of the plant the law assumes (ActuatorParams::describe). Both sides walk the same
/// describe() functions, so the order is written once; a fingerprint of the keys (FNV-1a over the
/// law's name and every key) is compiled into both, and ehs_mcu.cpp refuses, at compile time, a
/// generated header of another layout.
///
/// Each value is one double: a number as it is; a flag as 0 or 1; a choice as its code (the
/// enum's value, or the registry index of a component); an unset override of the nominal plant's
/// value as NaN (a number) or −1 (a choice). Freestanding: no heap, no exceptions, no I/O.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "ehs/core/control/controller_type.hpp"
#include "ehs/core/model/actuator.hpp"

namespace ehs::mcu {

/// A value's kind, for the comment the generator writes beside it.
enum class SlotKind { number, flag, choice, optional_number, optional_choice };

/// One slot of the layout: where it comes from and what it holds.
struct SlotInfo {
  std::string_view section;
  std::string_view key;
  std::string_view unit;  ///< SI; "" for flags and choices
  std::string_view doc;
  SlotKind kind = SlotKind::number;
};

/// A choice's names, in the order of its codes.
using NameList = std::span<const std::string_view>;

/// A choice's code: the enum's value, or a registry entry's index.
template <class E>
[[nodiscard]] constexpr double choice_code(const E& e) noexcept {
  if constexpr (std::is_enum_v<E>) {
    return static_cast<double>(static_cast<std::underlying_type_t<E>>(e));
  } else {
    return static_cast<double>(e.index());
  }
}
/// The choice of code `k` among `n` names; false when k is not one of 0, …, n − 1.
template <class E>
[[nodiscard]] constexpr bool choice_from_code(double k, std::size_t n, E& out) noexcept {
  if (!(k >= 0.0 && k < static_cast<double>(n)) || k != std::floor(k)) return false;
  const auto i = static_cast<std::size_t>(k);
  if constexpr (std::is_enum_v<E>) {
    out = static_cast<E>(i);
  } else {
    out = E::all()[i];
  }
  return true;
}

namespace detail {

template <class T, class M>
constexpr M& at_path(T& obj, M T::*m) noexcept {
  return obj.*m;
}
template <class T, class A, class M, class... Rest>
constexpr auto& at_path(T& obj, A T::*first, M A::*next, Rest... rest) noexcept {
  return at_path(obj.*first, next, rest...);
}

/// The describe() protocol (parameters.hpp) for the struct T held by `obj`: every field it
/// declares goes to op as a slot and a reference to the field.
template <class T, class Op>
struct SlotVisitor {
  T& obj;
  Op& op;
  std::string_view section_name{};
  using Names = std::initializer_list<std::string_view>;

  constexpr void section(std::string_view s) noexcept { section_name = s; }
  template <class... Path>
  constexpr void number(std::string_view key, std::string_view unit, std::string_view /*allowed*/, std::string_view doc,
              Path... path) noexcept {
    op.number(SlotInfo{section_name, key, unit, doc, SlotKind::number}, at_path(obj, path...));
  }
  template <class... Path>
  constexpr void number(std::string_view key, std::string_view unit, std::string_view /*allowed*/, std::string_view doc,
              ParameterTags /*tags*/, Path... path) noexcept {
    op.number(SlotInfo{section_name, key, unit, doc, SlotKind::number}, at_path(obj, path...));
  }
  constexpr void flag(std::string_view key, std::string_view doc, bool T::*m, ParameterTags = {}) noexcept {
    op.flag(SlotInfo{section_name, key, "", doc, SlotKind::flag}, obj.*m);
  }
  template <class E, class Parse>
  constexpr void choice(std::string_view key, std::string_view doc, Names names, E T::*m, Parse, ParameterTags = {}) noexcept {
    op.choice(SlotInfo{section_name, key, "", doc, SlotKind::choice}, obj.*m, NameList(names.begin(), names.size()));
  }
  template <class E, class Parse, std::size_t N>
  constexpr void choice(std::string_view key, std::string_view doc, const std::array<std::string_view, N>& names, E T::*m,
              Parse, ParameterTags = {}) noexcept {
    op.choice(SlotInfo{section_name, key, "", doc, SlotKind::choice}, obj.*m, NameList(names));
  }
  constexpr void number_or_plant(std::string_view key, std::string_view unit, std::string_view /*allowed*/,
                       std::string_view doc, std::optional<double> T::*m, double ActuatorParams::* /*plant*/) noexcept {
    op.optional_number(SlotInfo{section_name, key, unit, doc, SlotKind::optional_number}, obj.*m);
  }
  template <class E, class Parse>
  constexpr void choice_or_plant(std::string_view key, std::string_view doc, Names names, std::optional<E> T::*m, Parse,
                       E ActuatorParams::* /*plant*/) noexcept {
    op.optional_choice(SlotInfo{section_name, key, "", doc, SlotKind::optional_choice}, obj.*m,
                       NameList(names.begin(), names.size()));
  }
  // A law's configuration or the plant holding a list, a text or an integer: not on a chip yet.
  template <class M>
  void numbers(std::string_view, std::string_view, std::string_view, std::string_view, M) noexcept {
    static_assert(sizeof(M) == 0, "a controller's or the plant's list of numbers has no place in ehs_params.h");
  }
  template <class M>
  void text(std::string_view, std::string_view, std::string_view, M) noexcept {
    static_assert(sizeof(M) == 0, "a controller's or the plant's text has no place in ehs_params.h");
  }
  template <class M>
  void integer(std::string_view, std::uint64_t, std::uint64_t, std::string_view, M) noexcept {
    static_assert(sizeof(M) == 0, "a controller's or the plant's integer has no place in ehs_params.h");
  }
};

template <class T, class Op>
constexpr void visit_struct(T& obj, Op& op) {
  SlotVisitor<T, Op> v{obj, op};
  T::describe(v);
}

}  // namespace detail

/// What a chip's controller is built from: the period, the configurations registry entry Entry
/// reads (its Configs, and no other law's) and the plant it assumes.
template <class Entry>
struct ControllerInputs {
  double sample_time_s = 1e-4;
  RebindTypes<std::tuple, typename Entry::Configs> configs{};
  ActuatorParams nominal{};

  template <class C>
  [[nodiscard]] constexpr C& config() noexcept {
    return std::get<C>(configs);
  }
  template <class C>
  [[nodiscard]] constexpr const C& config() const noexcept {
    return std::get<C>(configs);
  }
};

/// Every slot of Entry's layout, in order: op.number(info, double&), op.flag(info, bool&),
/// op.choice(info, E&, names), op.optional_number(info, std::optional<double>&),
/// op.optional_choice(info, std::optional<E>&, names), on the fields of `in`.
template <class Entry, class Op>
constexpr void for_each_slot(ControllerInputs<Entry>& in, Op& op) {
  op.number(SlotInfo{"simulation", "sample_time_s", "s", "The controller's period T_s.", SlotKind::number},
            in.sample_time_s);
  [&]<class... Cs>(TypeList<Cs...>) { (detail::visit_struct(in.template config<Cs>(), op), ...); }(
      typename Entry::Configs{});
  detail::visit_struct(in.nominal, op);
}

namespace detail {
/// Counts the slots and folds their keys into an FNV-1a fingerprint.
struct LayoutSummary {
  std::size_t count = 0;
  std::uint32_t hash = 2166136261u;
  constexpr void mix(std::string_view s) noexcept {
    for (const char c : s) hash = (hash ^ static_cast<unsigned char>(c)) * 16777619u;
    hash = (hash ^ 0xffu) * 16777619u;  // the end of one string
  }
  constexpr void slot(const SlotInfo& s) noexcept {
    mix(s.section);
    mix(s.key);
    hash = (hash ^ static_cast<std::uint32_t>(s.kind)) * 16777619u;
    ++count;
  }
  /// A choice's codes mean its names in their order: a reordered list is another layout.
  constexpr void names(NameList n) noexcept {
    for (const std::string_view name : n) mix(name);
  }
  constexpr void number(const SlotInfo& s, double&) noexcept { slot(s); }
  constexpr void flag(const SlotInfo& s, bool&) noexcept { slot(s); }
  template <class E>
  constexpr void choice(const SlotInfo& s, E&, NameList n) noexcept {
    slot(s);
    names(n);
  }
  constexpr void optional_number(const SlotInfo& s, std::optional<double>&) noexcept { slot(s); }
  template <class E>
  constexpr void optional_choice(const SlotInfo& s, std::optional<E>&, NameList n) noexcept {
    slot(s);
    names(n);
  }
};
}  // namespace detail

/// The number of slots of Entry's layout and its fingerprint.
template <class Entry>
[[nodiscard]] constexpr detail::LayoutSummary layout_summary() {
  ControllerInputs<Entry> in;
  detail::LayoutSummary s;
  s.mix(Entry::kName);
  for_each_slot<Entry>(in, s);
  return s;
}

namespace detail {
/// Reads one double a slot from unaligned bytes: read_slots().
struct SlotReader {
  const unsigned char* v;
  std::size_t n;
  std::size_t i = 0;
  std::size_t bad = static_cast<std::size_t>(-1);
  double next() noexcept {
    double x = std::numeric_limits<double>::quiet_NaN();
    if (i < n) std::memcpy(&x, v + i * sizeof(double), sizeof(double));
    ++i;
    return x;
  }
  void fail() noexcept {
    if (bad == static_cast<std::size_t>(-1)) bad = i - 1;
  }
  void number(const SlotInfo&, double& x) noexcept { x = next(); }
  void flag(const SlotInfo&, bool& x) noexcept {
    const double c = next();
    if (c != 0.0 && c != 1.0) fail();
    x = c != 0.0;
  }
  template <class E>
  void choice(const SlotInfo&, E& x, NameList names) noexcept {
    if (!choice_from_code(next(), names.size(), x)) fail();
  }
  void optional_number(const SlotInfo&, std::optional<double>& x) noexcept {
    const double c = next();
    if (std::isnan(c)) {
      x.reset();
    } else {
      x = c;
    }
  }
  template <class E>
  void optional_choice(const SlotInfo&, std::optional<E>& x, NameList names) noexcept {
    const double c = next();
    if (c == -1.0) {
      x.reset();
      return;
    }
    E e{};
    if (!choice_from_code(c, names.size(), e)) fail();
    x = e;
  }
};
}  // namespace detail

namespace detail {
/// Writes one double a slot: write_slots().
struct SlotWriter {
  double* v;
  std::size_t n;
  std::size_t i = 0;
  constexpr void put(double x) noexcept {
    if (i < n) v[i] = x;
    ++i;
  }
  constexpr void number(const SlotInfo&, double& x) noexcept { put(x); }
  constexpr void flag(const SlotInfo&, bool& x) noexcept { put(x ? 1.0 : 0.0); }
  template <class E>
  constexpr void choice(const SlotInfo&, E& x, NameList) noexcept {
    put(choice_code(x));
  }
  constexpr void optional_number(const SlotInfo&, std::optional<double>& x) noexcept {
    put(x ? *x : std::numeric_limits<double>::quiet_NaN());
  }
  template <class E>
  constexpr void optional_choice(const SlotInfo&, std::optional<E>& x, NameList) noexcept {
    put(x ? choice_code(*x) : -1.0);
  }
};
}  // namespace detail

/// Writes `in` as the layout's values into `values` (room for `count`); the number of slots.
template <class Entry>
constexpr std::size_t write_slots(ControllerInputs<Entry>& in, double* values, std::size_t count) noexcept {
  detail::SlotWriter writer{values, count};
  for_each_slot<Entry>(in, writer);
  return writer.i;
}

/// Reads a layout's values (`count` doubles, in order, from `values`, which need not be aligned)
/// into `in`; `count` when every one was read and the layout has `count` slots, else the index of
/// a slot at fault (a code that is not a flag's or a choice's, or where the counts part; then
/// `in` is partly read).
template <class Entry>
[[nodiscard]] std::size_t read_slots(const void* values, std::size_t count, ControllerInputs<Entry>& in) noexcept {
  detail::SlotReader reader{static_cast<const unsigned char*>(values), count};
  for_each_slot<Entry>(in, reader);
  if (reader.i < count) return reader.i;          // values beyond the layout's: the first of them
  if (reader.i > count) return count == 0 ? static_cast<std::size_t>(-1) : count - 1;  // too few values
  return reader.bad == static_cast<std::size_t>(-1) ? count : reader.bad;
}

}  // namespace ehs::mcu
