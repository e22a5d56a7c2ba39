/// @file
/// The sliding-mode disturbance observer, eq. (15) (FFSMC, OFSMC) and eq. (28) (FTSMC):
/// @f[ Z = h - q,\quad q = \dot e_1 - \int p\,dt,\quad p = f(t,\hat x) + g u - \dot x_{2d},\quad
///     \dot h = \hat d,\quad \xi = Z + \int (A_4(Z) + B_4(Z))\,dt @f]
/// @f[ \hat d = h_1 - A_4(Z) - B_4(Z) + \dot q,\quad
///     h_1 = -(r_1|\xi|^{\beta_1} + r_2|\xi|^{\beta_2})\,\mathrm{sign}(\xi) @f]
#pragma once

#include "fxsmc/control/params.hpp"
#include "fxsmc/core/math.hpp"

namespace fxsmc {

/// h1 of eq. (15) / (28).
[[nodiscard]] inline double do_h1(const Gains& g, bool fixed_time, double xi) noexcept {
  if (!fixed_time) return -(g.r[0] * abs_pow(xi, g.beta1)) * sign(xi);  // eq. (28)
  const PowPair p = abs_pow_pair(xi, g.beta1, g.beta2);                 // one |xi| for both
  return -(g.r[0] * p.lo + g.r[1] * p.hi) * sign(xi);                   // eq. (15)
}

/// d̂ = h1 - A4(Z) - B4(Z) + q̇ (eq. 15); ab4 = A4(Z) + B4(Z).
[[nodiscard]] inline double do_dhat(double h1, double ab4, double q_dot) noexcept {
  return h1 - ab4 + q_dot;
}

}  // namespace fxsmc
