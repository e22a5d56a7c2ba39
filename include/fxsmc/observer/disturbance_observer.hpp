/// @file
/// The sliding-mode disturbance observer, eq. (15) (FFSMC, OFSMC) and eq. (28) (FTSMC):
/// @f[ Z = h - q,\quad q = \dot e_1 - \int p\,dt,\quad p = f(t,\hat x) + g u - \dot x_{2d},\quad
///     \dot h = \hat d,\quad \xi = Z + \int (A_4(Z) + B_4(Z))\,dt @f]
/// @f[ \hat d = h_1 - A_4(Z) - B_4(Z) + \dot q,\quad
///     h_1 = -(r_1|\xi|^{\beta_1} + r_2|\xi|^{\beta_2})\,\mathrm{sign}(\xi) @f]
#pragma once

#include "fxsmc/control/params.hpp"
#include "fxsmc/core/implicit.hpp"
#include "fxsmc/core/lanes.hpp"
#include "fxsmc/core/math.hpp"

namespace fxsmc {

/// h1 of eq. (15) / (28). G: GainsT<V> (Gains for double).
template <class G, class V>
[[nodiscard]] V do_h1(const G& g, bool fixed_time, V xi) noexcept {
  using L = Lanes<V>;
  if (!fixed_time) return -(g.r[0] * L::abs_pow(xi, g.beta1)) * L::sign(xi);  // eq. (28)
  const auto p = L::abs_pow_pair(xi, g.beta1, g.beta2);                       // one |xi| for both
  return -(g.r[0] * p.lo + g.r[1] * p.hi) * L::sign(xi);                      // eq. (15)
}

/// The gain of h1 = -K(|xi|) sign(xi) for its implicit step (core/implicit.hpp): under the
/// designer's model xi' = h1 exactly (xi' = Z' + A4 + B4 = d̂ - q' + A4 + B4 = h1, eq. 15).
[[nodiscard]] inline SwitchGain do_switch_gain(const Gains& g, bool fixed_time) noexcept {
  return {0.0, g.r[0], g.beta1, fixed_time ? g.r[1] : 0.0, g.beta2};  // eq. (15) / (28)
}

/// d̂ = h1 - A4(Z) - B4(Z) + q̇ (eq. 15); ab4 = A4(Z) + B4(Z).
template <class V>
[[nodiscard]] V do_dhat(V h1, V ab4, V q_dot) noexcept {
  return h1 - ab4 + q_dot;
}

}  // namespace fxsmc
