#pragma once
/// \file An entry of a registry (a TypeList of registered types) by its place in the list: what
/// ControllerType and ReferenceType share. Derived adds what its entries tell about themselves
/// (names, descriptions); the first entry is the default.

#include <array>
#include <cstddef>

#include "ehs/core/util/type_list.hpp"

namespace ehs {

template <class Derived, class Registry>
class RegistryIndex {
 public:
  constexpr RegistryIndex() noexcept = default;

  /// The registered type T.
  template <class T>
  [[nodiscard]] static constexpr Derived of() noexcept {
    constexpr std::size_t i = IndexOf<T, Registry>::value;
    static_assert(i < Registry::size, "not in the registry");
    return at(i);
  }
  /// Whether this is T.
  template <class T>
  [[nodiscard]] constexpr bool is() const noexcept {
    return index_ == IndexOf<T, Registry>::value;
  }
  [[nodiscard]] constexpr std::size_t index() const noexcept { return index_; }
  /// Every entry, in registry order.
  [[nodiscard]] static constexpr std::array<Derived, Registry::size> all() noexcept {
    std::array<Derived, Registry::size> out{};
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = at(i);
    return out;
  }
  friend constexpr bool operator==(const RegistryIndex& a, const RegistryIndex& b) noexcept {
    return a.index_ == b.index_;
  }

 private:
  static constexpr Derived at(std::size_t i) noexcept {
    Derived d;
    static_cast<RegistryIndex&>(d).index_ = i;
    return d;
  }
  std::size_t index_ = 0;
};

}  // namespace ehs
