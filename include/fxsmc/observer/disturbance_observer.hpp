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
  double k = g.r[0] * abs_pow(xi, g.beta1);       // eq. (28)
  if (fixed_time) k += g.r[1] * abs_pow(xi, g.beta2);  // eq. (15)
  return -k * sign(xi);
}

/// d̂ = h1 - A4(Z) - B4(Z) + q̇ (eq. 15); ab4 = A4(Z) + B4(Z).
[[nodiscard]] inline double do_dhat(double h1, double ab4, double q_dot) noexcept {
  return h1 - ab4 + q_dot;
}

}  // namespace fxsmc
