/// @file
/// Implicit (backward-Euler) discretisation of the set-valued switching terms of eq. (13)-(15)
/// (Acary & Brogliato, Syst. Control Lett. 59, 2010; Acary, Brogliato & Orlov, IEEE TAC 57, 2012;
/// docs/discretisation.md). A sample of x' = -K(|x|) Sgn(x) + (terms kept explicit) is taken as
///   x_{k+1} = y - Ts K(|x_{k+1}|) Sgn(x_{k+1}),   y = x_k + Ts (explicit terms),
/// with Sgn the set-valued sign (Sgn(0) = [-1, 1]) and K(r) = k0 + k1 r^e1 + k2 r^e2 >= 0
/// nondecreasing. The unique solution: x_{k+1} = 0 when |y| <= Ts k0 (the switching term is then
/// y / Ts, inside [-k0, k0]), else x_{k+1} = sign(y) r with r > 0 the root of the monotone
/// r + Ts (k1 r^e1 + k2 r^e2) = |y| - Ts k0. Scalar, noexcept, no allocation.
#pragma once

#include <algorithm>
#include <cmath>

#include "fxsmc/core/math.hpp"

namespace fxsmc {

/// The unique v in Sgn(y - a v) for a >= 0: the projection of y / a onto [-1, 1] (a > 0), or
/// sign(y) (a = 0; then Sgn(y) is single-valued for y != 0, and 0 is taken at y = 0). With a =
/// gain * Ts this is the implicit step of x' = -gain Sgn(x): x_{k+1} = y - a v.
[[nodiscard]] inline double implicit_sign(double y, double a) noexcept {
  if (!(a > 0.0)) return sign(y);
  return std::clamp(y / a, -1.0, 1.0);
}

/// K(r) = k0 + k1 r^e1 + k2 r^e2 (r >= 0), the gain of a switching term; k_i >= 0, e_i > 0.
struct SwitchGain {
  double k0{0.0};
  double k1{0.0};
  double e1{0.5};
  double k2{0.0};
  double e2{1.0};
  [[nodiscard]] double operator()(double r) const noexcept {
    return k0 + k1 * abs_pow(r, e1) + k2 * abs_pow(r, e2);
  }
};

/// The result of one implicit switching step.
struct ImplicitSwitch {
  double w{0.0};      ///< the switching term K(|x_{k+1}|) Sgn(x_{k+1}) applied over the sample
  double next{0.0};   ///< x_{k+1} = y - ts w
  int iterations{0};  ///< Newton/bisection steps taken (0: closed form)
};

/// The most Newton/bisection steps implicit_switch takes (each halves the bracket at worst).
inline constexpr int kImplicitMaxIterations = 60;

/// Solves x = y - ts K(|x|) Sgn(x) (above) for x and w = (y - x) / ts (= K(|x|) sign(x), x != 0).
/// ts = 0 gives the explicit value w = K(|y|) sign(y). Closed form when k1 = k2 = 0 (projection) or
/// k2 = 0 and e1 = 1/2 (a quadratic in sqrt(r)); else a safeguarded Newton iteration on the bracket
/// [0, |y| - ts k0] (keeps the root bracketed, bisects when Newton leaves it), at most
/// kImplicitMaxIterations steps and in practice 3-6.
[[nodiscard]] inline ImplicitSwitch implicit_switch(double y, double ts,
                                                    const SwitchGain& k) noexcept {
  if (!(ts > 0.0)) return {k(std::abs(y)) * sign(y), y, 0};
  const double ay = std::abs(y);
  const double c = ay - ts * k.k0;
  if (!(c > 0.0)) return {y / ts, 0.0, 0};  // |y| <= ts k0: x_{k+1} = 0 (or y is NaN)
  const double a1 = ts * k.k1;
  const double a2 = ts * k.k2;
  double r = c;   // the root when a1 = a2 = 0
  double hi = c;  // phi(c) >= 0
  int it = 0;
  const bool sqrt_form = a1 > 0.0 && k.e1 == 0.5;
  if (sqrt_form) {
    const double z = 2.0 * c / (a1 + std::sqrt(a1 * a1 + 4.0 * c));  // z^2 + a1 z = c, z = sqrt r
    r = std::min(z * z, c);
    hi = r;  // the root without the a2 term: an upper bound of the root with it
  } else if (a1 > 0.0) {
    r = c / (1.0 + a1);  // a starting point inside (0, c]
  }
  if (a2 > 0.0 || (a1 > 0.0 && !sqrt_form)) {
    // phi(r) = r + a1 r^e1 + a2 r^e2 - c: increasing, phi(0) = -c < 0, phi(hi) >= 0.
    double lo = 0.0;
    for (; it < kImplicitMaxIterations; ++it) {
      const double p1 = abs_pow(r, k.e1), p2 = abs_pow(r, k.e2);
      const double phi = r + a1 * p1 + a2 * p2 - c;
      if (phi == 0.0) break;
      (phi > 0.0 ? hi : lo) = r;
      const double dphi = 1.0 + (r > 0.0 ? (a1 * k.e1 * p1 + a2 * k.e2 * p2) / r : 0.0);
      double rn = r - phi / dphi;
      if (!(rn > lo && rn < hi)) rn = 0.5 * (lo + hi);
      if (std::abs(rn - r) <= 4e-16 * r || hi - lo <= 4e-16 * hi) {
        r = rn;
        ++it;
        break;
      }
      r = rn;
    }
  }
  // w = K(r) sign(y) evaluated directly: (|y| - r) / ts would cancel when ts K << |y|.
  return {std::copysign(k(r), y), std::copysign(r, y), it};
}

}  // namespace fxsmc
