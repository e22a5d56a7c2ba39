/// @file
/// Levant's arbitrary-order robust exact differentiator (A. Levant, "Higher-order sliding modes,
/// differentiation and output-feedback control", Int. J. Control 76(9/10):924-941, 2003), in its
/// non-recursive form, discretised at a fixed sample period tau.
///
/// Continuous form, order n, input f(t) with |f^(n+1)| <= L (L: the Lipschitz constant of f^(n)):
///   z_i' = -k_i L^{(i+1)/(n+1)} |z_0 - f|^{(n-i)/(n+1)} sign(z_0 - f) + z_{i+1},  i = 0..n-1
///   z_n' = -k_n L sign(z_0 - f)
/// z_i -> f^(i) in finite time without noise. The gains k_i are the non-recursive images of
/// Levant's (2003) recursive coefficients lambda_0..lambda_5 = 1.1, 1.5, 2, 3, 5, 8 (valid for
/// n <= 5): k_i = prod_{j=0..i} lambda_{n-j}^{(n-i)/(n-j)}; for n = 2, k = (2, 2.12, 1.1).
///
/// Discretisation (one update per sample, period tau, input f_k = f(t_k) + noise), e = z_0 - f_k:
///  - "euler":       z_i(k+1) = z_i + tau (-k_i L^.. |e|^.. sign(e) + z_{i+1})   (explicit Euler)
///  - "homogeneous": the same plus the Taylor terms sum_{j=2}^{n-i} tau^j / j! z_{i+j}(k)
///                   (M. Livne, A. Levant, "Proper discretization of homogeneous differentiators",
///                   Automatica 50:2007-2014, 2014); exact for polynomials of degree <= n.
/// Accuracy (Levant 2003, Thm 6-7): with |noise| <= eps, after a finite transient
///   |z_i - f^(i)| <= mu_i L rho^{n+1-i},  rho = max(tau, (eps/L)^{1/(n+1)}),
/// i.e. O(L tau^{n+1-i}) without noise and O(L^{i/(n+1)} eps^{(n+1-i)/(n+1)}) when noise dominates
/// (order 2: x' error ~ L^{1/3} eps^{2/3}, x'' error ~ L^{2/3} eps^{1/3}).
///
/// The update is noexcept and allocation-free (fixed-size arrays); parameters are validated once.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <type_traits>
#include <utility>

#include "fxsmc/control/derivatives.hpp"
#include "fxsmc/core/enum_names.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/core/lanes.hpp"
#include "fxsmc/core/math.hpp"

namespace fxsmc {

enum class LevantDiscretisation { kEuler, kHomogeneous };

FXSMC_ENUM_NAMES(LevantDiscretisation, {LevantDiscretisation::kHomogeneous, "homogeneous"},
                 {LevantDiscretisation::kEuler, "euler"});
[[nodiscard]] inline bool parse_levant_discretisation(std::string_view s,
                                                      LevantDiscretisation& out) noexcept {
  return parse_enum(s, out);
}

/// [levant] section: order n (estimates f', ..., f^(n)), L bounds |f^(n+1)|.
struct LevantParams {
  int order{2};
  /// L, in rad/s^(n+1) for f = x1. Default: the paper's loop (docs/robustness.md): below ~5e3
  /// the differentiator is too slow for the start-up transient (u(0) = -188 N m) and FFSMC
  /// diverges.
  double lipschitz{1e4};
  double lipschitz_q{100.0};  ///< L of the q' differentiator (LevantSource); 0 = lipschitz
  double noise{0.0};  ///< eps: the |noise| bound on x1 the user designs for (accuracy bound only)
  LevantDiscretisation discretisation{LevantDiscretisation::kHomogeneous};
};

inline constexpr int kLevantMaxOrder = 5;

/// Rules: 1 <= order <= 5 (the coefficient table), lipschitz > 0. `prefix` names the section.
void validate(const LevantParams& p, Validator& v, const std::string& prefix);
/// The rule of simulation.derivatives = "levant": order >= 2, since s2 needs x1''.
/// The one place it is checked (loader, sampled controller, LevantSource).
void require_levant_order(int order, Validator& v);
/// validate(p, v, "levant") plus require_levant_order: the controller's differentiator.
void validate_controller_levant(const LevantParams& p, Validator& v);

/// The differentiator's constants at period tau (the rule check is validate(); this struct is
/// what construction needs, so a build without exceptions checks, then constructs).
struct LevantCoefficients {
  int n{2};
  double tau{0.0};
  bool homogeneous{true};
  std::array<double, kLevantMaxOrder + 1> gain{};    ///< k_i L^{(i+1)/(n+1)}
  std::array<double, kLevantMaxOrder + 1> expo{};    ///< (n-i)/(n+1)
  std::array<double, kLevantMaxOrder + 1> taylor{};  ///< tau^j / j!
};
/// Levant (2003), recursive-form coefficients lambda_0..lambda_5 (valid choice for n <= 5).
inline constexpr std::array<double, kLevantMaxOrder + 1> kLevantLambda = {1.1, 1.5, 2.0,
                                                                          3.0, 5.0, 8.0};
/// The non-recursive coefficient k_i of order n (without the L factor): k_i =
/// prod_{j=0..i} lambda_{n-j}^{(n-i)/(n-j)}, the recursive form rewritten in the non-recursive
/// one (Levant 2003, Sec. 3). Inline: the exported controller (fxsmc export) compiles it.
[[nodiscard]] inline double levant_coefficient(int n, int i) noexcept {
  double k = 1.0;
  for (int j = 0; j <= i; ++j) {
    const double lam = kLevantLambda[static_cast<std::size_t>(n - j)];
    k *= j == i ? lam : std::pow(lam, static_cast<double>(n - i) / static_cast<double>(n - j));
  }
  return k;
}
/// The constants of p at tau, no check (p must satisfy validate(p, v, prefix) and tau > 0).
[[nodiscard]] inline LevantCoefficients levant_coefficients(const LevantParams& p,
                                                            double tau) noexcept {
  LevantCoefficients c;
  c.n = p.order;
  c.tau = tau;
  c.homogeneous = p.discretisation == LevantDiscretisation::kHomogeneous;
  const auto np1 = static_cast<double>(c.n + 1);
  for (int i = 0; i <= c.n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    c.gain[iu] =
        levant_coefficient(c.n, i) * std::pow(p.lipschitz, static_cast<double>(i + 1) / np1);
    c.expo[iu] = static_cast<double>(c.n - i) / np1;
  }
  double fact = 1.0;
  for (int j = 1; j <= kLevantMaxOrder; ++j) {
    fact *= static_cast<double>(j);
    c.taylor[static_cast<std::size_t>(j)] = std::pow(tau, j) / fact;
  }
  return c;
}
/// validate(p, "levant") and tau > 0, then the constants: throws ConfigError.
[[nodiscard]] LevantCoefficients checked_levant_coefficients(const LevantParams& p, double tau);

/// V: double (one run), float, or a batch (one run per lane: order and discretisation shared,
/// L per lane; all lanes start at the same sample).
template <class V>
class BasicLevantDifferentiator {
  using L = Lanes<V>;
  using S = LaneScalar<V>;

 public:
  /// Throws ConfigError if `p` breaks a rule or tau <= 0.
  BasicLevantDifferentiator(const LevantParams& p, double tau)
      : BasicLevantDifferentiator(checked_levant_coefficients(p, tau)) {}
  /// From checked constants (no check, no exception).
  explicit BasicLevantDifferentiator(const LevantCoefficients& k)
      : BasicLevantDifferentiator([&](int) -> const LevantCoefficients& { return k; }) {}
  /// Lane w's constants coef_of(w) (the same n, tau and discretisation in every lane).
  template <class C>
  requires std::is_invocable_v<C, int>
  // NOLINTNEXTLINE(bugprone-forwarding-reference-overload): constrained to invocables of int
  explicit BasicLevantDifferentiator(C&& coef_of) {
    const LevantCoefficients& k0 = coef_of(0);
    n_ = k0.n;
    tau_ = static_cast<S>(k0.tau);
    homogeneous_ = k0.homogeneous;
    for (std::size_t i = 0; i < gain_.size(); ++i) {
      if constexpr (kScalar<V>) {
        gain_[i] = static_cast<S>(k0.gain[i]);
      } else {
        gain_[i] = L::make([&](int w) { return coef_of(w).gain[i]; });
      }
      expo_[i] = static_cast<S>(k0.expo[i]);
      taylor_[i] = static_cast<S>(k0.taylor[i]);
    }
  }

  /// Sets z_0 = f0 and the derivative estimates to 0 (done by the first update()).
  void reset(V f0) noexcept {
    z_.fill(V(0.0));
    z_[0] = f0;
    started_ = true;
  }

  /// One sample: returns nothing; afterwards z(i) estimates f^(i)(t_k + tau).
  void update(V f) noexcept {
    if (!started_) reset(f);
    const V e = z_[0] - f;
    const V se = L::sign(e);
    std::array<V, kLevantMaxOrder + 1> zn;  // NOLINT(cppcoreguidelines-pro-type-member-init)
    for (int i = 0; i <= n_; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      // correction -k_i L^{(i+1)/(n+1)} |e|^{(n-i)/(n+1)} sign(e)
      V corr = -gain_[iu] * se;
      if constexpr (kScalar<V>) {
        if (i < n_) corr = corr * std::pow(std::abs(e), expo_[iu]);
      } else {
        if (i < n_) corr = corr * L::abs_pow(e, V(expo_[iu]));
      }
      V next = z_[iu] + V(tau_) * corr;
      // Taylor part: tau z_{i+1} (Euler) and, homogeneous, + sum_{j>=2} tau^j/j! z_{i+j}
      const int jmax = homogeneous_ ? n_ - i : std::min(1, n_ - i);
      for (int j = 1; j <= jmax; ++j)
        next += V(taylor_[static_cast<std::size_t>(j)]) * z_[iu + static_cast<std::size_t>(j)];
      zn[iu] = next;
    }
    for (int i = 0; i <= n_; ++i) z_[static_cast<std::size_t>(i)] = zn[static_cast<std::size_t>(i)];
  }

  /// z_i (i = 0..order): estimate of f^(i) at the time following the last update.
  [[nodiscard]] V z(int i) const noexcept { return z_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] int order() const noexcept { return n_; }
  [[nodiscard]] S tau() const noexcept { return tau_; }
  [[nodiscard]] bool started() const noexcept { return started_; }
  /// The non-recursive coefficient k_i (without the L factor).
  [[nodiscard]] static double coefficient(int n, int i) noexcept {
    return levant_coefficient(n, i);
  }

 private:
  int n_{2};
  S tau_{};
  bool homogeneous_{true};
  bool started_{false};
  std::array<V, kLevantMaxOrder + 1> z_{};
  std::array<V, kLevantMaxOrder + 1> gain_{};    ///< k_i L^{(i+1)/(n+1)}
  std::array<S, kLevantMaxOrder + 1> expo_{};    ///< (n-i)/(n+1)
  std::array<S, kLevantMaxOrder + 1> taylor_{};  ///< tau^j / j!
};
using LevantDifferentiator = BasicLevantDifferentiator<double>;

}  // namespace fxsmc

namespace fxsmc {

/// The parameters of LevantSource's W differentiator: p with lipschitz = lipschitz_q (when > 0).
[[nodiscard]] inline LevantParams levant_w_params(const LevantParams& p) noexcept {
  LevantParams w = p;
  if (p.lipschitz_q > 0.0) w.lipschitz = p.lipschitz_q;
  return w;
}

/// The "levant" derivative source (sampled once per step/sample at period h, held in between).
/// Two differentiators of the same order n >= 2, fed with signals the controller has:
///   on x1:  x1' = z_1, x1'' = z_2 (for e1' in s1 and dA1/dt, x1' in sigma, e1'' in s2);
///   on W = e1 - PP, PP = int P dt, P = int p dt the DO's own state (eq. 15):  q' = w_2.
/// Why W: q = e1' - P, so W' = q and W'' = q' = e1'' - p = f + d - f(t, x̂): the u terms cancel
/// inside the signal itself (p is the controller's own g u), so W depends on u only through the
/// plant and observer integrators. Differentiating x1 twice and subtracting p instead gives
/// u_k = u_{k-1} + g^-1 (... - z_2): a unit-gain integrator closed through the differentiator's
/// lag, which diverges (t = 0.37 s on the paper's case for every L we tried, 5 .. 5000), and
/// using p with the current u would cancel the u terms of d-hat and u exactly (the algebraic loop,
/// docs/interpretation.md#7). PP is accumulated by the trapezoid rule over the samples of P
/// (exact for the piecewise-linear P of the forward-Euler sampled controller).
/// The estimates for t_k are the differentiators' outputs z(k), formed from the samples up to
/// t_{k-1}; then both are updated with the samples at t_k. z(0) = (signal, 0, ..., 0).
/// W's differentiator has its own Lipschitz constant levant.lipschitz_q (it bounds the third
/// derivative of W, i.e. the derivative of f + d - f(t,x̂), typically much smaller than that of
/// x1'' = f + g u + d, which contains g u').
template <class V>
class BasicLevantSource {
 public:
  using Estimate = BasicDerivativeEstimate<V>;
  using Differentiator = BasicLevantDifferentiator<V>;
  /// Throws ConfigError if the parameters break a rule or p.order < 2 (x1'' is needed by s2).
  BasicLevantSource(const LevantParams& p, double h)
      : dx_(checked(p), h), dw_(levant_w_params(p), h), h_(h) {}
  /// From checked constants: lane w's differentiators of x1 and of W from x_of(w) and w_of(w)
  /// (levant_coefficients of p and of levant_w_params(p) at h; no check, no exception).
  template <class CX, class CW>
  BasicLevantSource(CX&& x_of, CW&& w_of, double h)
      : dx_(std::forward<CX>(x_of)), dw_(std::forward<CW>(w_of)), h_(h) {}

  [[nodiscard]] Estimate push(V x1, V x1d, V p_int) noexcept {
    if (count_ >= 1) pp_ += V(0.5 * h_) * (p_prev_ + p_int);  // PP = int P dt (trapezoid)
    const V w = (x1 - x1d) - pp_;
    if (!dx_.started()) dx_.reset(x1);
    if (!dw_.started()) dw_.reset(w);
    Estimate e{};
    e.x1_dot = dx_.z(1);
    e.x1_ddot = dx_.z(2);
    e.q_dot = dw_.z(2);
    p_prev_ = p_int;
    ++count_;
    dx_.update(x1);
    dw_.update(w);
    return e;
  }
  [[nodiscard]] const Differentiator& differentiator() const noexcept { return dx_; }
  [[nodiscard]] const Differentiator& q_differentiator() const noexcept { return dw_; }

 private:
  static const LevantParams& checked(const LevantParams& p) {
    Validator v;
    require_levant_order(p.order, v);
    v.throw_if_any();
    return p;
  }
  Differentiator dx_;
  Differentiator dw_;
  double h_;
  V pp_ = V(0.0);
  V p_prev_ = V(0.0);
  long count_{0};
};
using LevantSource = BasicLevantSource<double>;

}  // namespace fxsmc
