#pragma once
/// \file The plant's numbers identification can estimate, derived at compile time from the
/// `estimable` tags of ActuatorParams::describe (parameters.hpp), in its order: a parameter
/// tagged there is a fit quantity without a line here. The response model of eqs. (1)-(2)
/// (plant_response.hpp) finds each of its numbers by member, not by position.

#include <array>
#include <cstddef>
#include <string_view>

#include "ehs/core/model/actuator.hpp"
#include "ehs/core/parameters.hpp"

namespace ehs::fit {

/// One estimable number of the plant.
struct PlantQuantityInfo {
  std::string_view section;  ///< "plant"
  std::string_view key;      ///< "mass_kg"
  std::string_view unit;     ///< "kg"
  ValueBound bound = ValueBound::finite;  ///< of its allowed text
  std::string_view symbol;   ///< "m"
  bool log_scale = false;    ///< searched as its logarithm (with a positive prior)
  double ActuatorParams::*member = nullptr;
};

namespace detail {
template <std::size_t N>
struct QuantityCollector : NullFieldVisitor<ActuatorParams> {
  using NullFieldVisitor<ActuatorParams>::number;
  std::array<PlantQuantityInfo, N> table{};
  std::size_t count = 0;
  std::string_view section_name;
  constexpr void section(std::string_view name) { section_name = name; }
  template <class... Path>
  constexpr void number(std::string_view key, std::string_view unit, std::string_view allowed, std::string_view,
                        ParameterTags tags, Path... path) {
    if (!tags.estimable) return;
    if constexpr (sizeof...(Path) != 1) {
      throw "an estimable number is a member of ActuatorParams itself";
    } else {
      if constexpr (N > 0) table[count] = {section_name, key, unit, value_bound(allowed), tags.symbol, tags.log_scale, path...};
      ++count;
    }
  }
};
template <std::size_t N>
constexpr QuantityCollector<N> collect_quantities() {
  QuantityCollector<N> c;
  ActuatorParams::describe(c);
  return c;
}
}  // namespace detail

/// How many numbers of the plant can be estimated.
inline constexpr std::size_t kNumPlantQuantities = detail::collect_quantities<0>().count;

/// The estimable numbers, in the order of ActuatorParams::describe.
inline constexpr std::array<PlantQuantityInfo, kNumPlantQuantities> kPlantQuantities =
    detail::collect_quantities<kNumPlantQuantities>().table;

/// The index in kPlantQuantities of the member `m`. In a constant expression, a member not
/// tagged estimable does not compile.
[[nodiscard]] constexpr std::size_t quantity_index(double ActuatorParams::*m) {
  for (std::size_t i = 0; i < kNumPlantQuantities; ++i) {
    if (kPlantQuantities[i].member == m) return i;
  }
  throw "not an estimable number of ActuatorParams::describe";
}

/// The plant's numbers in the scalar T, in kPlantQuantities' order.
template <class T>
using PlantQuantities = std::array<T, kNumPlantQuantities>;

/// The number of `Member` in q: a member not tagged estimable does not compile.
template <auto Member, class T>
[[nodiscard]] constexpr const T& quantity(const PlantQuantities<T>& q) noexcept {
  constexpr std::size_t i = quantity_index(Member);
  return q[i];
}

}  // namespace ehs::fit
