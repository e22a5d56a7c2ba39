/// @file
/// simulation.switching: how the sampled controller discretises its switching terms over a
/// sample (docs/discretisation.md). "explicit": forward Euler, the sign() of the value at t_k held
/// for the whole sample (numerical chattering of amplitude O(Ts)); "implicit": backward Euler of
/// the set-valued sign with the designer's model (core/implicit.hpp).
#pragma once

#include <array>
#include <string_view>

#include "fxsmc/core/enum_names.hpp"

namespace fxsmc {

enum class Switching { kExplicit, kImplicit };
template <>
struct EnumNames<Switching> {
  static constexpr std::array<EnumName<Switching>, 2> kList{
      {{Switching::kExplicit, "explicit"}, {Switching::kImplicit, "implicit"}}};
};
[[nodiscard]] inline std::string_view to_string(Switching v) noexcept { return enum_name(v); }

}  // namespace fxsmc
