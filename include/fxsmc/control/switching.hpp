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
FXSMC_ENUM_NAMES(Switching, {Switching::kExplicit, "explicit"}, {Switching::kImplicit, "implicit"});

}  // namespace fxsmc
