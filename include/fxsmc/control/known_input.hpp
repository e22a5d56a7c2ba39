/// @file
/// The "known-input" derivative source (issue 16 item 2): a second-order sliding-mode observer
/// for the mechanical system x1' = x2, x2' = f(t, x1, x2) + g(t, x1) u + d that injects the part
/// the controller knows, f(t, x1, x̂2) + g u, and only has to bound the unknown part
/// w = f(t, x1, x2) - f(t, x1, x̂2) + d (|w'| <= L; the paper's case: |d'| <= 1.1). The idea is
/// Davila, Fridman & Levant, "Second-order sliding-mode observer for mechanical systems", IEEE TAC
/// 50(11), 2005; the form here is Levant's order-2 robust exact differentiator (control/levant.hpp)
/// of the measured x1 with the known input added to its second state, so that the third state
/// estimates w itself:
///   e = x̂1 - y
///   x̂1' = x̂2 - k0 L^{1/3} |e|^{2/3} sign(e)
///   x̂2' = f(t, y, x̂2) + g u + ŵ - k1 L^{2/3} |e|^{1/3} sign(e)
///   ŵ'  = -k2 L sign(e)                                   k = (2, 2.12, 1.1) (Levant 2003)
/// discretised at the sample period tau = Ts by Livne & Levant's homogeneous scheme (Automatica
/// 2014): explicit Euler plus the Taylor term tau^2/2 x̂2' in x̂1. With |noise| <= eps, after a
/// finite transient (Levant 2003, Thm 6-7, rho = max(tau, (eps/L)^{1/3})):
///   |x̂2 - x2| <= mu1 L rho^2,   |ŵ - w| <= mu2 L rho     (mu1, mu2: docs/discretisation.md)
/// The estimates handed to the controller at t_k are the states formed from the samples up to
/// t_{k-1} and the inputs u_0..u_{k-1} (as LevantSource): x1' = x̂2, x1'' = f(t, y, x̂2) + ŵ + g u
/// (the u term by its known coefficient g, x1_ddot_per_u, evaluated with the current u inside the
/// laws; it only enters s2, which only enters u1', so no algebraic loop), and the DO's
/// q' = e1'' - p = f(t, y, x̂2) - f(t, y, x̂2_ctrl) + ŵ, in which u cancels exactly.
/// Never reads the true x2 or d. update() is noexcept and allocation-free.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

#include "fxsmc/control/derivatives.hpp"
#include "fxsmc/control/levant.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/core/lanes.hpp"
#include "fxsmc/core/math.hpp"

namespace fxsmc {

/// [known_input] section.
struct KnownInputParams {
  /// L: bound on |w'|, w = f(t,x1,x2) - f(t,x1,x̂2) + d the part of x1'' the controller does not
  /// know (rad/s^3). Default 2: the paper's plant has |d'| <= 1.1 (eq. 36); after the start-up
  /// transient x̂2 = x2 and w = d (L = 2 to 10 all work there, 2 chatters least:
  /// docs/discretisation.md).
  double lipschitz{2.0};
  double noise{0.0};     ///< eps: the bound |noise| <= eps on the measured x1 the user states, rad
  double accuracy{0.0};  ///< > 0: the largest |ŵ - w| accepted (N m for g = 1/J); 0 = none
};

/// The constants of the accuracy law |x̂2 - x2| <= mu1 L rho^2, |ŵ - w| <= mu2 L rho, measured
/// on sin t with uniform noise (tests/test_discretisation.cpp, KnownInput.*;
/// docs/discretisation.md). Measured maxima 10.1 and 4.9 over L = 1..10, tau = 0.1..10 ms, eps =
/// 0..1e-3.
inline constexpr double kKnownInputMu1 = 12.0;
inline constexpr double kKnownInputMu2 = 6.0;

/// rho = max(tau, (eps / L)^{1/3}).
[[nodiscard]] inline double known_input_rho(const KnownInputParams& p, double tau) noexcept {
  return std::max(tau, std::cbrt(p.noise / p.lipschitz));
}
/// The derived bounds on |x̂2 - x2| and |ŵ - w| at sample period tau.
[[nodiscard]] inline double known_input_x2_bound(const KnownInputParams& p, double tau) noexcept {
  const double r = known_input_rho(p, tau);
  return kKnownInputMu1 * p.lipschitz * r * r;
}
[[nodiscard]] inline double known_input_w_bound(const KnownInputParams& p, double tau) noexcept {
  return kKnownInputMu2 * p.lipschitz * known_input_rho(p, tau);
}

/// Rules of [known_input] at sample period tau: lipschitz > 0, noise >= 0, accuracy >= 0 and,
/// when accuracy > 0, the derived bound mu2 L rho must not exceed it.
void validate(const KnownInputParams& p, double tau, Validator& v);

/// The observer's constants at sample period tau: tau, tau^2/2 and the gains k_i L^{(i+1)/3}.
struct KnownInputGains {
  double tau{0.0}, half_tau2{0.0};
  double g0{0.0}, g1{0.0}, g2{0.0};
};
/// The constants of p at tau, without any check (validate() is the rule check; a build without
/// exceptions calls the two separately).
[[nodiscard]] inline KnownInputGains known_input_gains(const KnownInputParams& p,
                                                       double tau) noexcept {
  const double l = p.lipschitz;
  return {tau, 0.5 * tau * tau, levant_coefficient(2, 0) * std::cbrt(l),
          levant_coefficient(2, 1) * std::pow(l, 2.0 / 3.0), levant_coefficient(2, 2) * l};
}
/// validate(p, tau) and tau > 0, then the constants: throws ConfigError naming every broken rule.
[[nodiscard]] KnownInputGains checked_known_input_gains(const KnownInputParams& p, double tau);

/// V: double (one run), float (the laws in single precision) or a batch (one run per lane, each
/// lane with its own L; all lanes start at the same sample).
template <class V>
class BasicKnownInputObserver {
  using L = Lanes<V>;
  using S = LaneScalar<V>;

 public:
  /// Throws ConfigError if the parameters break a rule (the host path).
  BasicKnownInputObserver(const KnownInputParams& p, double tau, V xh2_0)
      : BasicKnownInputObserver([&](int) { return checked_known_input_gains(p, tau); }, xh2_0) {}
  /// From checked constants, lane w's from gains_of(w) (no check, no exception).
  template <class G>
  requires std::is_invocable_r_v<KnownInputGains, G, int> BasicKnownInputObserver(G&& gains_of,
                                                                                  V xh2_0)
      : x2_(xh2_0) {
    const KnownInputGains k0 = gains_of(0);
    tau_ = static_cast<S>(k0.tau);
    half_tau2_ = static_cast<S>(k0.half_tau2);
    if constexpr (kScalar<V>) {
      g0_ = static_cast<S>(k0.g0);
      g1_ = static_cast<S>(k0.g1);
      g2_ = static_cast<S>(k0.g2);
    } else {
      g0_ = L::make([&](int w) { return gains_of(w).g0; });
      g1_ = L::make([&](int w) { return gains_of(w).g1; });
      g2_ = L::make([&](int w) { return gains_of(w).g2; });
    }
  }

  /// The states at t_k (from the samples up to t_{k-1}); the first call sets x̂1 = y.
  void start(V y) noexcept {
    if (started_) return;
    x1_ = y;
    started_ = true;
  }
  /// One sample: y = y_k, a = f(t_k, y_k, x̂2) + g u_k the known acceleration over the sample.
  void update(V y, V a) noexcept {
    start(y);
    const V e = x1_ - y;
    const V se = L::sign(e);
    const V acc = a + w_;  // x1'' estimate over the sample
    // |e|^{2/3}, |e|^{1/3}: both branches write them
    V p23, p13;  // NOLINT(cppcoreguidelines-pro-type-member-init)
    if constexpr (kScalar<V>) {
      const V ae = std::abs(e);
      p23 = std::pow(ae, S(2.0) / S(3.0));
      p13 = std::cbrt(ae);
    } else {
      const auto pp = L::abs_pow_pair(e, V(2.0 / 3.0), V(1.0 / 3.0));
      p23 = pp.lo;
      p13 = pp.hi;
    }
    const V x1n = x1_ + V(tau_) * (x2_ - g0_ * p23 * se) + V(half_tau2_) * acc;
    const V x2n = x2_ + V(tau_) * (acc - g1_ * p13 * se);
    w_ = w_ - V(tau_) * g2_ * se;
    x1_ = x1n;
    x2_ = x2n;
  }
  [[nodiscard]] V x1() const noexcept { return x1_; }
  [[nodiscard]] V x2() const noexcept { return x2_; }
  /// ŵ: estimate of the unknown part of x1'' (d when x̂2 = x2).
  [[nodiscard]] V w() const noexcept { return w_; }
  [[nodiscard]] bool started() const noexcept { return started_; }

 private:
  S tau_{}, half_tau2_{};
  V g0_ = V(0.0), g1_ = V(0.0), g2_ = V(0.0);  ///< k_i L^{(i+1)/3}
  V x1_ = V(0.0), x2_ = V(0.0), w_ = V(0.0);
  bool started_{false};
};
using KnownInputObserver = BasicKnownInputObserver<double>;

}  // namespace fxsmc
