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

/// Specialised next to each enum by FXSMC_ENUM_NAMES: `static constexpr std::array kList`.
template <class E>
struct EnumNames;

/// Declares the names of enum E, in the order messages list them, and its to_string:
/// `FXSMC_ENUM_NAMES(Switching, {Switching::kExplicit, "explicit"}, {...});`
#define FXSMC_ENUM_NAMES(E, ...)                                             \
  template <>                                                                \
  struct EnumNames<E> {                                                      \
    static constexpr auto kList = std::to_array<EnumName<E>>({__VA_ARGS__}); \
  };                                                                         \
  [[nodiscard]] inline std::string_view to_string(E v) noexcept { return enum_name(v); }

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
