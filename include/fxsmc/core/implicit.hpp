/// @file
/// Implicit (backward-Euler) discretisation of the set-valued switching terms of eq. (13)-(15)
/// (Acary & Brogliato, Syst. Control Lett. 59, 2010; Acary, Brogliato & Orlov, IEEE TAC 57, 2012;
/// docs/discretisation.md). A sample of x' = -K(|x|) Sgn(x) + (terms kept explicit) is taken as
///   x_{k+1} = y - Ts K(|x_{k+1}|) Sgn(x_{k+1}),   y = x_k + Ts (explicit terms),
/// with Sgn the set-valued sign (Sgn(0) = [-1, 1]) and K(r) = k0 + k1 r^e1 + k2 r^e2 >= 0
/// nondecreasing (BasicSwitchGain). The unique solution: x_{k+1} = 0 when |y| <= Ts k0 (the
/// switching term is then y / Ts, inside [-k0, k0]), else x_{k+1} = sign(y) r with r > 0 the root
/// of the monotone r + Ts (k1 r^e1 + k2 r^e2) = |y| - Ts k0. Any value type (a batch lane by
/// lane), noexcept, no allocation.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <type_traits>

#include "fxsmc/core/lanes.hpp"
#include "fxsmc/core/math.hpp"
#include "fxsmc/core/power_group.hpp"

namespace fxsmc {

/// The unique v in Sgn(y - a v) for a >= 0: the projection of y / a onto [-1, 1] (a > 0), or
/// sign(y) (a = 0; then Sgn(y) is single-valued for y != 0, and 0 is taken at y = 0). With a =
/// gain * Ts this is the implicit step of x' = -gain Sgn(x): x_{k+1} = y - a v.
template <std::floating_point S>
[[nodiscard]] S implicit_sign(S y, S a) noexcept {
  if (!(a > S(0))) return sign(y);
  return std::clamp(y / a, S(-1), S(1));
}

/// K(r) = k0 + k1 r^e1 + k2 r^e2 (r >= 0), the gain of a switching term -K(|x|) Sgn(x) of
/// eq. (13)-(15); k_i >= 0, e_i > 0. The one formulation of each law's gain: the explicit law is
/// K(|x|) sign(x) (implicit_switch with ts = 0), the implicit step solves with the same K.
/// V: double, float or a batch (one law per lane). fixed_time = false (eq. 26-28): no k2 term,
/// and |x|^e2 is not evaluated (0 * inf would make K NaN where the power overflows). A law
/// without k0 takes k0 = -0: -0 + x = x for every x, so the sum folds away.
template <class V>
struct BasicSwitchGain {
  V k0 = V(0.0);
  V k1 = V(0.0);
  V e1 = V(0.5);
  V k2 = V(0.0);
  V e2 = V(1.0);
  bool fixed_time{true};

  /// K given the powers p = {r^e1, r^e2} (p.hi unused without the fixed-time term).
  [[nodiscard]] V of(const BasicPowPair<V>& p) const noexcept {
    return fixed_time ? k0 + k1 * p.lo + k2 * p.hi : k0 + k1 * p.lo;
  }
  /// |x|^e1, |x|^e2 as the explicit laws take them (issue 6): one pair (sqrt for e1 = 1/2), or
  /// |x|^e1 alone without the fixed-time term.
  [[nodiscard]] BasicPowPair<V> powers(V x) const noexcept {
    using L = Lanes<V>;
    if (fixed_time) return L::abs_pow_pair(x, e1, e2);
    return {L::abs_pow(x, e1), V(0.0)};
  }
  /// powers(x) as a request of a power group (core/power_group.hpp); on = false: not needed.
  [[nodiscard]] BasicPairRequest<V> request(V x, bool on = true) const noexcept {
    return {x, e1, e2, fixed_time, false, on};
  }
  /// K(|x|) of the explicit laws.
  [[nodiscard]] V at(V x) const noexcept { return of(powers(x)); }
  /// K(r) of the implicit solve: each power by abs_pow (pow(r, 1/2), not sqrt: the implicit
  /// results as they were; within 1 ulp of at(r) per power, equal to it for e1 != 1/2).
  [[nodiscard]] V operator()(V r) const noexcept {
    using L = Lanes<V>;
    return of({L::abs_pow(r, e1), fixed_time ? L::abs_pow(r, e2) : V(0.0)});
  }
};
using SwitchGain = BasicSwitchGain<double>;

/// The result of one implicit switching step.
template <class V>
struct BasicImplicitSwitch {
  V w = V(0.0);       ///< the switching term K(|x_{k+1}|) Sgn(x_{k+1}) applied over the sample
  V next = V(0.0);    ///< x_{k+1} = y - ts w
  int iterations{0};  ///< Newton/bisection steps taken (0: closed form; a batch: its most)
};
using ImplicitSwitch = BasicImplicitSwitch<double>;

/// The most Newton/bisection steps implicit_switch takes (each halves the bracket at worst).
inline constexpr int kImplicitMaxIterations = 60;

/// The relative step at which the Newton iteration stops: 4e-16 for double (~2 ulp), 2 ulp else.
template <std::floating_point S>
inline constexpr S kImplicitTolerance = std::is_same_v<S, double>
                                            ? S(4e-16)
                                            : S(2) * std::numeric_limits<S>::epsilon();

/// Solves x = y - ts K(|x|) Sgn(x) (above) for x and w = (y - x) / ts (= K(|x|) sign(x), x != 0).
/// ts = 0 gives the explicit law w = K.at(y) sign(y). Closed form when k1 = k2 = 0 (projection) or
/// k2 = 0 and e1 = 1/2 (a quadratic in sqrt(r)); else a safeguarded Newton iteration on the bracket
/// [0, |y| - ts k0] (keeps the root bracketed, bisects when Newton leaves it), at most
/// kImplicitMaxIterations steps and in practice 3-6. A batch is solved lane by lane, each lane
/// as the scalar step of its own values.
template <class V>
[[nodiscard]] BasicImplicitSwitch<V> implicit_switch(V y, LaneScalar<V> ts,
                                                     const BasicSwitchGain<V>& k) noexcept {
  using L = Lanes<V>;
  using S = LaneScalar<V>;
  if (!(ts > S(0))) return {k.at(y) * L::sign(y), y, 0};  // the explicit law
  if constexpr (!kScalar<V>) {
    // The scalar step below in lanes (the same closed forms, bracket and Newton/bisection steps;
    // the powers by the lanes' abs_pow, within 1 ulp): every lane steps until all have met the
    // tolerance, a converged lane is held (select), so each lane's iterates are its own.
    // Masks are formed by comparisons and & only (a value 1/0 stands for a negation or an or).
    const V zero(0.0), one(1.0), tsv(ts);
    const V c = L::abs(y) - tsv * k.k0;
    const auto pos = c > zero;  // else |y| <= ts k0: x_{k+1} = 0 (or y is NaN)
    const V a1 = tsv * k.k1;
    const V a2 = tsv * k.k2;
    const auto sqrt_form = (a1 > zero) & (k.e1 == V(0.5));
    const V z = V(2.0) * c / (a1 + L::sqrt(a1 * a1 + V(4.0) * c));  // z^2 + a1 z = c
    const V zz = z * z;
    const V rs = L::select(c < zz, c, zz);  // std::min(z^2, c)
    V r = L::select(sqrt_form, rs, L::select(a1 > zero, c / (one + a1), c));
    V hi = L::select(sqrt_form, rs, c);
    V lo = zero;
    const V newton =
        L::select(a2 > zero, one, L::select(a1 > zero, L::select(sqrt_form, zero, one), zero));
    auto act = pos & (newton > V(0.5));
    int it = 0;
    const V tol(kImplicitTolerance<S>);
    for (; it < kImplicitMaxIterations && !L::none(act); ++it) {
      const V p1 = L::abs_pow(r, k.e1);
      const V p2 = L::select(a2 > zero, L::abs_pow(r, k.e2), zero);
      const V phi = r + a1 * p1 + a2 * p2 - c;
      const auto step = act & (phi != zero);  // phi = 0: r is the root
      hi = L::select(step & (phi > zero), r, hi);
      lo = L::select(step & (phi <= zero), r, lo);
      const V dphi = one + L::select(r > zero, (a1 * k.e1 * p1 + a2 * k.e2 * p2) / r, zero);
      V rn = r - phi / dphi;
      rn = L::select((rn > lo) & (rn < hi), rn, V(0.5) * (lo + hi));
      const V done =
          L::select(L::abs(rn - r) <= tol * r, one, L::select(hi - lo <= tol * hi, one, zero));
      r = L::select(step, rn, r);
      act = step & (done < V(0.5));
    }
    const V kr = k(r);
    const auto neg = y < zero;
    return {L::select(pos, L::select(neg, -kr, kr), y / tsv),
            L::select(pos, L::select(neg, -r, r), zero), it};
  } else {
    const S ay = std::abs(y);
    const S c = ay - ts * k.k0;
    if (!(c > S(0))) return {y / ts, S(0), 0};  // |y| <= ts k0: x_{k+1} = 0 (or y is NaN)
    const S a1 = ts * k.k1;
    const S a2 = ts * k.k2;
    S r = c;   // the root when a1 = a2 = 0
    S hi = c;  // phi(c) >= 0
    int it = 0;
    const bool sqrt_form = a1 > S(0) && k.e1 == S(0.5);
    if (sqrt_form) {
      const S z = S(2) * c / (a1 + std::sqrt(a1 * a1 + S(4) * c));  // z^2 + a1 z = c, z = sqrt r
      r = std::min(z * z, c);
      hi = r;  // the root without the a2 term: an upper bound of the root with it
    } else if (a1 > S(0)) {
      r = c / (S(1) + a1);  // a starting point inside (0, c]
    }
    if (a2 > S(0) || (a1 > S(0) && !sqrt_form)) {
      // phi(r) = r + a1 r^e1 + a2 r^e2 - c: increasing, phi(0) = -c < 0, phi(hi) >= 0.
      constexpr S kTol = kImplicitTolerance<S>;
      S lo = S(0);
      for (; it < kImplicitMaxIterations; ++it) {
        const S p1 = abs_pow(r, k.e1), p2 = a2 > S(0) ? abs_pow(r, k.e2) : S(0);
        const S phi = r + a1 * p1 + a2 * p2 - c;
        if (phi == S(0)) break;
        (phi > S(0) ? hi : lo) = r;
        const S dphi = S(1) + (r > S(0) ? (a1 * k.e1 * p1 + a2 * k.e2 * p2) / r : S(0));
        S rn = r - phi / dphi;
        if (!(rn > lo && rn < hi)) {
          if constexpr (std::is_same_v<S, double>) {
            rn = S(0.5) * (lo + hi);
          } else {
            // Single precision (tests/test_float_controller.cpp): with k0 = 0, e1 < 1 and a small
            // |y| the root lies decades below hi (r ~ (c / a1)^(1/e1)), and halving from lo = 0
            // took the whole iteration cap, ending on a subnormal r with w = K(r) >> y / ts (a
            // root below the normal range: from |y| ~ 1e-10 on for e1 = 0.3). The first time
            // Newton leaves the bracket with lo = 0, phi is taken at the smallest normal r: not
            // negative, the root is in (0, min], x_{k+1} = 0 and w = y / ts to within min / ts;
            // else lo = min and the bracket is halved geometrically while hi > 16 lo.
            if (lo == S(0)) {
              constexpr S kMin = std::numeric_limits<S>::min();
              const S pm = kMin + a1 * abs_pow(kMin, k.e1) +
                           (a2 > S(0) ? a2 * abs_pow(kMin, k.e2) : S(0)) - c;
              if (!(pm < S(0))) return {y / ts, S(0), it + 1};
              lo = kMin;
            }
            rn = hi > S(16) * lo ? std::sqrt(lo) * std::sqrt(hi) : S(0.5) * (lo + hi);
          }
        }
        if (std::abs(rn - r) <= kTol * r || hi - lo <= kTol * hi) {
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
}

}  // namespace fxsmc
