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

/// The gain of h1 = -K(|xi|) sign(xi), eq. (15) / (28): K(r) = r1 r^beta1 + r2 r^beta2 (no r2
/// term in eq. 28). Under the designer's model xi' = h1 exactly (xi' = Z' + A4 + B4 = d̂ - q' +
/// A4 + B4 = h1, eq. 15): the equation of its implicit step (core/implicit.hpp). k0 = -0: no k0.
template <class V>
[[nodiscard]] BasicSwitchGain<V> do_switch_gain(const GainsT<V>& g, bool fixed_time) noexcept {
  return {V(-0.0), g.r[0], g.beta1, fixed_time ? g.r[1] : V(0.0), g.beta2, fixed_time};
}

/// h1 of eq. (15) / (28), the explicit law, given the powers p of xi (do_switch_gain's request).
template <class V>
[[nodiscard]] V do_h1_from(const GainsT<V>& g, bool fixed_time, V xi,
                           const BasicPowPair<V>& p) noexcept {
  return -do_switch_gain(g, fixed_time).of(p) * Lanes<V>::sign(xi);
}
/// h1 of eq. (15) / (28), the explicit law: -K(|xi|) sign(xi), one |xi| for both powers.
template <class V>
[[nodiscard]] V do_h1(const GainsT<V>& g, bool fixed_time, V xi) noexcept {
  return do_h1_from(g, fixed_time, xi, do_switch_gain(g, fixed_time).powers(xi));
}

/// d̂ = h1 - A4(Z) - B4(Z) + q̇ (eq. 15); ab4 = A4(Z) + B4(Z).
template <class V>
[[nodiscard]] V do_dhat(V h1, V ab4, V q_dot) noexcept {
  return h1 - ab4 + q_dot;
}

}  // namespace fxsmc
