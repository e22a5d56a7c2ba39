/// @file
/// The sliding-mode state observer, eq. (14) (FFSMC, OFSMC) and eq. (27) (FTSMC):
/// @f[ \dot{\hat x}_1 = -A_3(\tilde x_1) - B_3(\tilde x_1) + \hat x_{11},\quad
///     \dot{\hat x}_{11} = Q\,\mathrm{sign}(\sigma) + f(t,\hat x) + g u,\quad
///     \dot{\hat x}_2 = -c_1 \hat x_2 + f(t,\hat x) + g u @f]
/// @f[ Q = -2(|\hat d| + \delta_1) - |c_1 \hat x_2| + Q_1,\quad
///     Q_1 = -c_2|\sigma|^{\beta_1} - c_3(|\hat x_2|+\eta)^{\beta_1}
///           - c_4|\sigma|^{\beta_2} - c_5(|\hat x_2|+\eta)^{\beta_2} @f]
/// Only measured x1, the observer's own states, u and d-hat enter; never the true x2 or d.
#pragma once

#include <cmath>

#include "fxsmc/control/params.hpp"
#include "fxsmc/core/implicit.hpp"
#include "fxsmc/core/lanes.hpp"
#include "fxsmc/core/math.hpp"

namespace fxsmc {

/// The powers Q of eq. (14) / (27) takes of w = |x̂2| + eta (w^beta1, w^beta2; eq. 27: w^beta1
/// alone) as a request of a power group (core/power_group.hpp). on = false: not needed.
template <class V>
[[nodiscard]] BasicPairRequest<V> so_w_request(const GainsT<V>& g, bool fixed_time, V xh2, V eta,
                                               bool on = true) noexcept {
  return {Lanes<V>::abs(xh2) + eta, g.beta1, g.beta2, fixed_time, true, on};  // w >= 0
}
/// The powers Q takes of sigma (|sigma|^beta1, |sigma|^beta2; eq. 27: the first alone).
template <class V>
[[nodiscard]] BasicPairRequest<V> so_sigma_request(const GainsT<V>& g, bool fixed_time, V sigma,
                                                   bool on = true) noexcept {
  return {sigma, g.beta1, g.beta2, fixed_time, false, on};
}

/// Q of eq. (14) / (27) given its powers: ps of sigma (so_sigma_request), pw of w (so_w_request).
template <class V>
[[nodiscard]] V so_gain_Q_from(  // NOLINT(readability-identifier-naming): Q of eq. (14)
    const GainsT<V>& g, bool fixed_time, const BasicPowPair<V>& ps, const BasicPowPair<V>& pw,
    V xh2, V dhat, V delta1) noexcept {
  using L = Lanes<V>;
  V q1(0.0);
  if (fixed_time) {  // eq. (14): one |sigma| and one w evaluation for both exponents
    q1 = -g.c[1] * ps.lo - g.c[2] * pw.lo;
    q1 += -g.c[3] * ps.hi - g.c[4] * pw.hi;
  } else {
    q1 = -g.c[1] * ps.lo - g.c[2] * pw.lo;  // eq. (27)
  }
  return V(-2.0) * (L::abs(dhat) + delta1) - L::abs(g.c[0] * xh2) + q1;  // eq. (14): Q
}

/// Q of eq. (14) / (27). NOTE(interp-3): the unbalanced bar of eq. (14) is read as eq. (27)
/// prints it, c3 ||xhat2| + eta|^beta1. V: double, float or a batch (one run per lane).
template <class V>
[[nodiscard]] V so_gain_Q(const GainsT<V>& g, bool fixed_time, V sigma, V xh2, V dhat, V delta1,
                          V eta) noexcept {
  return so_gain_Q_from(g, fixed_time, so_sigma_request(g, fixed_time, sigma).direct(),
                        so_w_request(g, fixed_time, xh2, eta).direct(), xh2, dhat, delta1);
}

/// Q of eq. (14) / (27) as -K(|sigma|) (core/implicit.hpp) for the implicit step of
/// Q sign(sigma): K(r) = k0 + c2 r^beta1 (+ c4 r^beta2, eq. 14), k0 = 2(|d̂| + delta1) + |c1 x̂2| +
/// c3 w^beta1 (+ c5 w^beta2), w = |x̂2| + eta. so_gain_Q(...) = -K(|sigma|) up to the order of
/// the sums (a few ulp): so_gain_Q shares one power of w between both exponents (issue 6).
template <class V>
[[nodiscard]] BasicSwitchGain<V> so_switch_gain(const GainsT<V>& g, bool fixed_time, V xh2, V dhat,
                                                V delta1, V eta) noexcept {
  using L = Lanes<V>;
  const V w = L::abs(xh2) + eta;
  V k0 = V(2.0) * (L::abs(dhat) + delta1) + L::abs(g.c[0] * xh2) + g.c[2] * L::pow_pos(w, g.beta1);
  if (fixed_time) k0 += g.c[4] * L::pow_pos(w, g.beta2);
  return {k0, g.c[1], g.beta1, fixed_time ? g.c[3] : V(0.0), g.beta2, fixed_time};
}

/// x̂̇2 = -c1 x̂2 + f(t,x̂) + g u (eq. 14, last line)
template <class V>
[[nodiscard]] V so_xh2_dot(const GainsT<V>& g, V xh2, V f_hat, V gu) noexcept {
  return -g.c[0] * xh2 + f_hat + gu;
}

}  // namespace fxsmc
