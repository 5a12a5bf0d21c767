#pragma once
/// \file A compile-time list of types, for the registries (controllers, references): the
/// list is written once, and the variant, the tuple of configurations and the name tables
/// are derived from it.

#include <cstddef>
#include <tuple>
#include <type_traits>
#include <variant>

namespace ehs {

template <class... Ts>
struct TypeList {
  static constexpr std::size_t size = sizeof...(Ts);
};

namespace detail {

template <class T, class List>
struct Contains;
template <class T, class... Ts>
struct Contains<T, TypeList<Ts...>> : std::bool_constant<(std::is_same_v<T, Ts> || ...)> {};

template <class List, class T>
struct AppendUnique;
template <class... Ts, class T>
struct AppendUnique<TypeList<Ts...>, T> {
  using type = std::conditional_t<Contains<T, TypeList<Ts...>>::value, TypeList<Ts...>, TypeList<Ts..., T>>;
};

template <class Acc, class... Ts>
struct Unique {
  using type = Acc;
};
template <class Acc, class T, class... Ts>
struct Unique<Acc, T, Ts...> : Unique<typename AppendUnique<Acc, T>::type, Ts...> {};

template <class Acc, class... Lists>
struct Concat {
  using type = Acc;
};
template <class... As, class... Bs, class... Rest>
struct Concat<TypeList<As...>, TypeList<Bs...>, Rest...> : Concat<TypeList<As..., Bs...>, Rest...> {};

template <template <class...> class To, class List>
struct Rebind;
template <template <class...> class To, class... Ts>
struct Rebind<To, TypeList<Ts...>> {
  using type = To<Ts...>;
};

template <class T, class... Ts>
constexpr std::size_t index_in() noexcept {
  constexpr bool same[] = {std::is_same_v<T, Ts>...};
  for (std::size_t i = 0; i < sizeof...(Ts); ++i) {
    if (same[i]) return i;
  }
  return sizeof...(Ts);
}

}  // namespace detail

/// The types of `Ts...` without repeats, in order of first appearance.
template <class... Ts>
using UniqueTypes = typename detail::Unique<TypeList<>, Ts...>::type;

/// The lists joined, in order.
template <class... Lists>
using ConcatTypes = typename detail::Concat<TypeList<>, Lists...>::type;

/// TypeList<Ts...> as To<Ts...> (std::variant, std::tuple).
template <template <class...> class To, class List>
using RebindTypes = typename detail::Rebind<To, List>::type;

/// The position of T in the list (the list's size when absent).
template <class T, class List>
struct IndexOf;
template <class T, class... Ts>
struct IndexOf<T, TypeList<Ts...>> : std::integral_constant<std::size_t, detail::index_in<T, Ts...>()> {};

/// Calls f(std::type_identity<T>{}) for each T of the list, in order.
template <class... Ts, class F>
constexpr void for_each_type(TypeList<Ts...> /*list*/, F&& f) {
  (f(std::type_identity<Ts>{}), ...);
}

}  // namespace ehs
