/// @file
/// The observer-based sliding-mode controller: sliding surfaces (eq. 12 / 25), control law
/// (eq. 13 / 26, or the direct-switching law of OFSMC, Remark 5), state observer (eq. 14 / 27) and
/// disturbance observer (eq. 15 / 28), as one design with options (MethodTraits).
///
/// The controller's inputs are the measured x1, the reference, its own state vector and a
/// DerivativeEstimate; it holds only the designer's Model (f, g, delta1, delta2, eta). There is
/// no parameter through which the true x2 or d could reach it (tests/test_controller.cpp checks
/// this at compile time).
#pragma once

#include <algorithm>

#include <Eigen/Core>

#include "fxsmc/control/derivatives.hpp"
#include "fxsmc/control/params.hpp"
#include "fxsmc/control/surfaces.hpp"
#include "fxsmc/core/implicit.hpp"
#include "fxsmc/core/lanes.hpp"
#include "fxsmc/core/math.hpp"
#include "fxsmc/observer/disturbance_observer.hpp"
#include "fxsmc/observer/state_observer.hpp"
#include "fxsmc/plant/concepts.hpp"
#include "fxsmc/plant/reference.hpp"

namespace fxsmc {

/// Named indices of the controller/observer state. Every integral of the laws is a state.
inline constexpr int kXh1 = 0;    ///< x̂1, eq. (14)
inline constexpr int kXh11 = 1;   ///< x̂11, eq. (14)
inline constexpr int kXh2 = 2;    ///< x̂2, eq. (14)
inline constexpr int kU1 = 3;     ///< u1, eq. (13) (held at 0 by direct switching)
inline constexpr int kH = 4;      ///< h, h' = d̂, eq. (15)
inline constexpr int kPInt = 5;   ///< ∫ p dt, eq. (15)
inline constexpr int kXiInt = 6;  ///< ∫ (A4(Z) + B4(Z)) dt, eq. (15)
inline constexpr int kNCtrl = 7;
using CtrlState = Eigen::Matrix<double, kNCtrl, 1>;
/// The controller state of value type V (CtrlState for double).
template <class V>
using BasicCtrlState = VecOf<V, kNCtrl>;

/// Measurement handed to the controller: time and the measured x1 only.
template <class V>
struct BasicMeasurement {
  double t{0.0};
  V x1 = V(0.0);
};
using Measurement = BasicMeasurement<double>;

/// Everything the controller computes at one evaluation (Drake-style computed outputs).
template <class V>
struct BasicControlSignals {
  V u = V(0.0);
  V dhat = V(0.0);
  V e1 = V(0.0), e1_dot = V(0.0), e1_ddot = V(0.0);
  V s1 = V(0.0), s2 = V(0.0), sigma = V(0.0), xi = V(0.0), Z = V(0.0), q = V(0.0), q_dot = V(0.0);
  V x1_dot_est = V(0.0);
  BasicCtrlState<V> rate{zero_vec<V, kNCtrl>()};  ///< time derivative of the controller state
  /// The same signals in scalar W (a float controller's, logged by the double loop).
  template <class W>
  [[nodiscard]] BasicControlSignals<W> as() const requires(kScalar<V>&& kScalar<W>) {
    return {
        W(u),     W(dhat), W(e1), W(e1_dot), W(e1_ddot), W(s1),         W(s2),
        W(sigma), W(xi),   W(Z),  W(q),      W(q_dot),   W(x1_dot_est), rate.template cast<W>()};
  }
};
using ControlSignals = BasicControlSignals<double>;

struct ControllerConfig {
  Method method{Method::kFfsmc};
  Gains gains{};
  DerivativeSource derivatives{DerivativeSource::kBackwardDifference};
  /// Anti-windup ([actuator] anti_windup = true): the actuator limit |u| <= u_limit the laws are
  /// told about. 0 (default) = the paper's laws as printed: the observers integrate the command.
  /// > 0: the state observer (eq. 14) and ∫p (eq. 15) use the applied sat(u), and u1 (eq. 13)
  /// stops integrating while the command is saturated and u1' pushes it further out
  /// (conditional integration). Not in the paper; see docs/robustness.md.
  double u_limit{0.0};
};

/// The gain of u1' = -K(|s2|) sign(s2), eq. (13) / (26): K(r) = delta2 + iota1 r^beta1 +
/// iota2 r^beta2 (no iota2 term in eq. 26). Under the designer's model s2 = u1, so its implicit
/// step is s2_{k+1} = s2_k + Ts u1'.
template <class V>
[[nodiscard]] BasicSwitchGain<V> u1_switch_gain(const GainsT<V>& g, bool fixed_time,
                                                V delta2) noexcept {
  return {delta2, g.iota[0], g.beta1, fixed_time ? g.iota[1] : V(0.0), g.beta2, fixed_time};
}

/// u1' of eq. (13) / (26), the explicit law: -(delta2 + K0(|s2|)) sign(s2), K0 the gain above
/// without delta2 (k0 = -0; delta2 added last: the order of the sums the results were recorded
/// with).
template <class V>
[[nodiscard]] V u1_rate(const GainsT<V>& g, bool fixed_time, V delta2, V s2) noexcept {
  return -(delta2 + u1_switch_gain(g, fixed_time, V(-0.0)).at(s2)) * Lanes<V>::sign(s2);
}
/// u1_rate given the powers p of s2 (u1_switch_gain's request).
template <class V>
[[nodiscard]] V u1_rate_from(const GainsT<V>& g, bool fixed_time, V delta2, V s2,
                             const BasicPowPair<V>& p) noexcept {
  return -(delta2 + u1_switch_gain(g, fixed_time, V(-0.0)).of(p)) * Lanes<V>::sign(s2);
}

/// The gain of OFSMC's reaching law u_sw = -K(|s1|) sign(s1) (NOTE(interp-11), Remark 5):
/// K(r) = delta1 + iota1 r^beta1 + iota2 r^beta2.
template <class V>
[[nodiscard]] BasicSwitchGain<V> ofsmc_switch_gain(const GainsT<V>& g, V delta1) noexcept {
  return {delta1, g.iota[0], g.beta1, g.iota[1], g.beta2, true};
}

/// OFSMC's reaching law, explicit: u_sw = -K(|s1|) sign(s1).
template <class V>
[[nodiscard]] V ofsmc_switching(const GainsT<V>& g, V delta1, V s1) noexcept {
  return -ofsmc_switch_gain(g, delta1).at(s1) * Lanes<V>::sign(s1);
}
/// ofsmc_switching given the powers p of s1 (ofsmc_switch_gain's request).
template <class V>
[[nodiscard]] V ofsmc_switching_from(const GainsT<V>& g, V delta1, V s1,
                                     const BasicPowPair<V>& p) noexcept {
  return -ofsmc_switch_gain(g, delta1).of(p) * Lanes<V>::sign(s1);
}

/// OFSMC's reaching law by its implicit step: under the designer's model (f = f̂, d = d̂) the
/// control law gives s1' = -(A2 + B2)(s1) + u_sw, so with A2 + B2 explicit (ab2 at s1_k)
/// s1_{k+1} = s1_k - Ts ab2 + Ts u_sw, u_sw = -K(|s1_{k+1}|) Sgn(s1_{k+1})
/// (docs/discretisation.md). Returns w = u_sw and the predicted s1_{k+1}.
template <class V>
[[nodiscard]] BasicImplicitSwitch<V> ofsmc_implicit_reaching(const GainsT<V>& g, V delta1, V s1,
                                                             V ab2, LaneScalar<V> ts) noexcept {
  BasicImplicitSwitch<V> r = implicit_switch(s1 - V(ts) * ab2, ts, ofsmc_switch_gain(g, delta1));
  r.w = -r.w;
  return r;
}

/// The laws for one run (V = double) or a batch of runs (one per lane, core/simd.hpp): the
/// method, the derivative source and whether anti-windup is on are shared by the batch; gains,
/// the model's parameters and u_limit are per lane.
template <class Model, class V = double>
requires NominalModelFor<Model, V>
class BasicObserverController {
  using L = Lanes<V>;
  using S = LaneScalar<V>;

 public:
  using Value = V;
  BasicObserverController(const ControllerConfig& cfg, const Model& model) requires kScalar<V>
      : cfg_(cfg),
        tr_(traits_of(cfg.method)),
        surf_(cfg.gains, tr_.fixed_time),
        model_(model),
        g_(lane_gains<V>([&](int /*lane*/) -> const Gains& { return cfg.gains; })),
        u_limit_(cfg.u_limit),
        aw_(cfg.u_limit > 0.0) {}
  /// A batch: lane w runs cfg_of(w) (same method, derivative source and anti-windup on/off in
  /// every lane; study/batch.cpp groups runs so), `model` holds every lane's model.
  template <class C>
  BasicObserverController(C&& cfg_of, const Model& model) requires(!kScalar<V>)
      : cfg_(cfg_of(0)),
        tr_(traits_of(cfg_.method)),
        surf_([&](int w) { return cfg_of(w).gains; }, tr_.fixed_time),
        model_(model),
        g_(lane_gains<V>([&](int w) { return cfg_of(w).gains; })),
        u_limit_(L::make([&](int w) { return cfg_of(w).u_limit; })),
        aw_(cfg_.u_limit > 0.0) {}

  /// Lane 0's configuration (the shared method and derivative source; for double, the run's).
  [[nodiscard]] const ControllerConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] const Model& model() const noexcept { return model_; }
  /// Implicit switching at sample time ts (> 0; the sampled controller, simulation.switching =
  /// "implicit"): the switching terms are solved at the end of the sample (core/implicit.hpp,
  /// docs/discretisation.md; a batch lane by lane). 0 (default): the laws as printed, sign() of
  /// the current value.
  void set_implicit_step(double ts) noexcept { its_ = ts; }
  [[nodiscard]] double implicit_step() const noexcept { return its_; }

  /// Evaluates the laws. `est` is ignored by the observer derivative source. Pow: how the powers
  /// are taken (core/power_group.hpp): NativePowers (the reference) or, for one run, the packed
  /// powers of the single-run SIMD engine (core/packed_pow.hpp). The powers of one right-hand
  /// side come in three groups, each of bases known at that point: (A) |e1|, |x̃1|, |Z|, |xi|,
  /// w = |x̂2| + eta; (B) |s1|, |sigma|; (C) |s2|.
  template <class Pow = NativePowers>
  [[nodiscard]] BasicControlSignals<V> evaluate(
      const BasicMeasurement<V>& y, const RefSample& ref, const BasicCtrlState<V>& c,
      const BasicDerivativeEstimate<V>& est) const noexcept {
    return evaluate<Pow>(y, ref, c.data(), est);
  }
  /// The same with the controller state given by its first element (a segment of the loop's
  /// state vector, read in place).
  template <class Pow = NativePowers>
  [[nodiscard]] BasicControlSignals<V> evaluate(
      const BasicMeasurement<V>& y, const RefSample& ref, const V* c,
      const BasicDerivativeEstimate<V>& est) const noexcept {
    const auto& g = g_;
    const bool ft = tr_.fixed_time;
    const double t = y.t;
    const V x1 = y.x1;
    const V x1d = V(ref.x1d), x2d = V(ref.x2d), x2d_dot = V(ref.x2d_dot);
    const V xh1 = c[kXh1], xh11 = c[kXh11], xh2 = c[kXh2];
    const V f_hat = model_.f(t, x1, xh2);  // f(t, x̂), x̂ = [x1, x̂2] (Assumption 2)
    const V gg = model_.g(t, x1);
    const V d1 = model_.delta1(t, x1, xh2);
    const V d2 = model_.delta2(t, x1, xh2);
    const bool obs = cfg_.derivatives == DerivativeSource::kObserver;
    const bool expl = !(its_ > 0.0);  // the explicit laws take their powers in the groups

    BasicControlSignals<V> o;
    // NOTE(interp-7): x1' is replaced by x̂2 (observer) or by the source's estimate.
    o.x1_dot_est = obs ? xh2 : est.x1_dot;
    o.e1 = x1 - x1d;                // eq. (10)
    o.e1_dot = o.x1_dot_est - x2d;  // e1' = x1' - x2d
    const V xt1 = xh1 - x1;         // x̃1 = x̂1 - x1, eq. (10)
    // Disturbance observer, eq. (15).
    o.q = o.e1_dot - c[kPInt];  // q = e1' - ∫p dt
    o.Z = c[kH] - o.q;          // Z = h - q
    o.xi = o.Z + c[kXiInt];     // ξ = Z + ∫(A4 + B4) dt

    // Group A: one |e1| evaluation for A1, B1, Ȧ1, Ḃ1; A3 + B3 (x̃1); A4 + B4 (Z); the powers of
    // xi (h1) and of w = |x̂2| + eta (Q).
    const auto [t1, ab3t, ab4t, pxi, pw] = Pow::group(
        surf_.request(0, o.e1, true), surf_.request(2, xt1, false), surf_.request(3, o.Z, false),
        do_switch_gain(g, ft).request(o.xi, expl), so_w_request(g, ft, xh2, V(model_.eta()), expl));
    const V ab3 = ab3t.ab;
    const V ab4 = ab4t.ab;
    o.s1 = o.e1_dot + t1.ab;  // eq. (12): s1 = e1' + A1(e1) + B1(e1)
    const V dab1 =
        t1.slope * o.e1_dot;  // Ȧ1 + Ḃ1 = (a1 (p/q)|e1|^(p/q-1) + b1 (m/n)|e1|^(m/n-1)) e1'

    // State observer, first line of eq. (14), and sigma of eq. (12).
    const V xh1_dot = -ab3 + xh11;             // eq. (14)
    o.sigma = (xh1_dot - o.x1_dot_est) + ab3;  // eq. (12): σ = x̃1' + A3 + B3

    // Group B: A2(s1) + B2(s1); the powers of sigma (Q) and, OFSMC, of s1 (its reaching law).
    const bool ofsmc_expl = !tr_.integrated_switching && expl;
    const auto [ab2t, psig, ps1] =
        Pow::group(surf_.request(1, o.s1, false), so_sigma_request(g, ft, o.sigma, expl),
                   ofsmc_switch_gain(g, d1).request(o.s1, ofsmc_expl));
    const V ab2 = ab2t.ab;  // A2(s1) + B2(s1)

    // Implicit (sampled, simulation.switching = "implicit"): xi_{k+1} = xi_k + Ts h1(xi_{k+1}).
    const V h1 = !expl ? V(-implicit_switch(o.xi, S(its_), do_switch_gain(g, ft)).w)
                       : do_h1_from(g, ft, o.xi, pxi);  // eq. (15) / (28)
    // NOTE(interp-7): with the observer source q' = (x̂2' - x2d') - p = -c1 x̂2: the u terms cancel
    // identically, so the DO receives no information about d.
    o.q_dot = obs ? V(-g.c[0] * xh2) : est.q_dot;
    o.dhat = do_dhat(h1, ab4, o.q_dot);

    // Control law.
    V u_sw(0.0);
    if (tr_.integrated_switching) {
      u_sw = c[kU1];  // eq. (13): u1 enters u, its derivative carries the sign()
    } else {
      // NOTE(interp-11) OFSMC: conventional fixed-time reaching law on s1, switching applied
      // directly: -(delta1 + iota1 |s1|^beta1 + iota2 |s1|^beta2) sign(s1).
      u_sw = !expl ? ofsmc_implicit_reaching(g, d1, o.s1, ab2, S(its_)).w
                   : ofsmc_switching_from(g, d1, o.s1, ps1);
    }
    // eq. (13): u = g^-1 (-f(t,x̂) + x2d' - Ȧ1 - Ḃ1 - A2(s1) - B2(s1) - d̂ + u1)
    o.u = (-f_hat + x2d_dot - dab1 - ab2 - o.dhat + u_sw) / gg;
    // The input the plant receives: the command, or sat(u) under anti-windup (u_limit > 0).
    const bool aw = aw_;
    const V u_in = aw ? L::clamp(o.u, -u_limit_, u_limit_) : o.u;
    const V gu = gg * u_in;

    const V xh2_dot = so_xh2_dot(g, xh2, f_hat, gu);  // eq. (14)
    // e1'' for s2: observer -> x̂2' - x2d'; held/oracle -> estimate (+ oracle's u term).
    o.e1_ddot = obs ? V(xh2_dot - x2d_dot) : V(est.x1_ddot + est.x1_ddot_per_u * u_in - x2d_dot);
    o.s2 = (o.e1_ddot + dab1) + ab2;  // eq. (12): s2 = s1' + A2 + B2

    o.rate[kXh1] = xh1_dot;  // eq. (14)
    if (its_ > 0.0) {
      // Implicit: sigma = x̂11 - x1'; under the designer's model sigma' = Q sign(sigma) - d̂
      // (measured x1') or + c1 x̂2 (observer source: x1' = x̂2).
      const V drift = obs ? V(g.c[0] * xh2) : V(-o.dhat);
      const auto k = so_switch_gain(g, ft, xh2, o.dhat, d1, V(model_.eta()));
      o.rate[kXh11] = -implicit_switch(o.sigma + V(its_) * drift, S(its_), k).w + f_hat + gu;
    } else {
      const V Q = so_gain_Q_from(g, ft, psig, pw, xh2, o.dhat, d1);
      o.rate[kXh11] = Q * L::sign(o.sigma) + f_hat + gu;  // eq. (14)
    }
    o.rate[kXh2] = xh2_dot;  // eq. (14)
    if (tr_.integrated_switching) {
      // u1' = (-δ2 - ι1|s2|^β1 - ι2|s2|^β2) sign(s2), eq. (13) / (26); implicit: s2_{k+1} =
      // s2_k + Ts u1' (under the designer's model s2 = u1).
      // Group C: the powers of s2.
      const auto [ps2] = Pow::group(u1_switch_gain(g, ft, d2).request(o.s2, expl));
      o.rate[kU1] = !expl ? V(-implicit_switch(o.s2, S(its_), u1_switch_gain(g, ft, d2)).w)
                          : u1_rate_from(g, ft, d2, o.s2, ps2);
      // Anti-windup: u1 enters u as u1/g; hold it while it would drive a saturated u further out.
      if (aw) {
        if constexpr (kScalar<V>) {
          if (u_in != o.u && o.rate[kU1] * o.u / gg > V(0.0)) o.rate[kU1] = V(0.0);
        } else {
          o.rate[kU1] =
              L::select((u_in != o.u) & (o.rate[kU1] * o.u / gg > V(0.0)), V(0.0), o.rate[kU1]);
        }
      }
    } else {
      o.rate[kU1] = V(0.0);
    }
    o.rate[kH] = o.dhat;                   // h' = d̂, eq. (15)
    o.rate[kPInt] = f_hat + gu - x2d_dot;  // p = f(t,x̂) + g u - x2d'
    o.rate[kXiInt] = ab4;                  // (A4 + B4)(Z)
    return o;
  }

 private:
  ControllerConfig cfg_;
  MethodTraits tr_;
  BasicSurfaces<V> surf_;
  Model model_;
  GainsT<V> g_{};
  V u_limit_ = V(0.0);  ///< per lane; aw_ says whether anti-windup is on (for the whole batch)
  bool aw_{false};
  double its_{0.0};  ///< implicit switching step Ts (sampled); 0 = explicit
};

template <class Model>
using ObserverController = BasicObserverController<Model, double>;

}  // namespace fxsmc
