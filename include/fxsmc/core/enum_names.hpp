/// @file
/// Enum names, declared once per enum: EnumNames<E>::kList (in the order messages list them) gives
/// to_string, the parser and the accepted choices (io/schema.hpp) alike.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace fxsmc {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

/// Specialised next to each enum: `static constexpr std::array<EnumName<E>, N> kList`.
template <class E>
struct EnumNames;

/// The name of `e` ("?" for a value outside the list).
template <class E>
[[nodiscard]] constexpr std::string_view enum_name(E e) noexcept {
  for (const auto& n : EnumNames<E>::kList) {
    if (n.value == e) return n.name;
  }
  return "?";
}

/// Sets `out` to the value named `s`; false (out untouched) when no value has that name.
template <class E>
[[nodiscard]] constexpr bool parse_enum(std::string_view s, E& out) noexcept {
  for (const auto& n : EnumNames<E>::kList) {
    if (n.name == s) {
      out = n.value;
      return true;
    }
  }
  return false;
}

/// Every accepted name, in list order.
template <class E>
[[nodiscard]] constexpr auto enum_choices() noexcept {
  constexpr auto& list = EnumNames<E>::kList;
  std::array<std::string_view, list.size()> c{};
  for (std::size_t i = 0; i < list.size(); ++i) c[i] = list[i].name;
  return c;
}

}  // namespace fxsmc
