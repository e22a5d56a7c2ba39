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

/// OFSMC's reaching law (NOTE(interp-11)) by its implicit step: under the designer's model
/// (f = f̂, d = d̂) the control law gives s1' = -(A2 + B2)(s1) + u_sw, so with A2 + B2 explicit
/// (ab2 at s1_k) s1_{k+1} = s1_k - Ts ab2 + Ts u_sw, u_sw = -(δ1 + ι1|s1|^β1 + ι2|s1|^β2)
/// Sgn(s1) at s1_{k+1} (docs/discretisation.md). Returns w = u_sw and the predicted s1_{k+1}.
[[nodiscard]] inline ImplicitSwitch ofsmc_implicit_reaching(const Gains& g, double delta1,
                                                            double s1, double ab2,
                                                            double ts) noexcept {
  ImplicitSwitch r = implicit_switch(s1 - ts * ab2, ts,
                                     SwitchGain{delta1, g.iota[0], g.beta1, g.iota[1], g.beta2});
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
  /// docs/discretisation.md). 0 (default): the laws as printed, sign() of the current value.
  void set_implicit_step(double ts) noexcept requires kScalar<V> { its_ = ts; }
  [[nodiscard]] double implicit_step() const noexcept { return its_; }

  /// Evaluates the laws. `est` is ignored by the observer derivative source.
  [[nodiscard]] BasicControlSignals<V> evaluate(
      const BasicMeasurement<V>& y, const RefSample& ref, const BasicCtrlState<V>& c,
      const BasicDerivativeEstimate<V>& est) const noexcept {
    return evaluate(y, ref, c.data(), est);
  }
  /// The same with the controller state given by its first element (a segment of the loop's
  /// state vector, read in place).
  [[nodiscard]] BasicControlSignals<V> evaluate(
      const BasicMeasurement<V>& y, const RefSample& ref, const V* c,
      const BasicDerivativeEstimate<V>& est) const noexcept {
    const auto& g = g_;
    const bool ft = tr_.fixed_time;
    const double t = y.t;
    const V x1 = y.x1;
    const V xh1 = c[kXh1], xh11 = c[kXh11], xh2 = c[kXh2];
    const V f_hat = model_.f(t, x1, xh2);  // f(t, x̂), x̂ = [x1, x̂2] (Assumption 2)
    const V gg = model_.g(t, x1);
    const V d1 = model_.delta1(t, x1, xh2);
    const V d2 = model_.delta2(t, x1, xh2);
    const bool obs = cfg_.derivatives == DerivativeSource::kObserver;

    BasicControlSignals<V> o;
    // NOTE(interp-7): x1' is replaced by x̂2 (observer) or by the source's estimate.
    o.x1_dot_est = obs ? xh2 : est.x1_dot;
    o.e1 = x1 - ref.x1d;                   // eq. (10)
    o.e1_dot = o.x1_dot_est - ref.x2d;     // e1' = x1' - x2d
    const auto t1 = surf_.terms(0, o.e1);  // one |e1| evaluation for A1, B1, Ȧ1, Ḃ1
    o.s1 = o.e1_dot + t1.ab;               // eq. (12): s1 = e1' + A1(e1) + B1(e1)
    const V dab1 =
        t1.slope * o.e1_dot;  // Ȧ1 + Ḃ1 = (a1 (p/q)|e1|^(p/q-1) + b1 (m/n)|e1|^(m/n-1)) e1'
    const V ab2 = surf_.AB(1, o.s1);  // A2(s1) + B2(s1)

    // State observer, first line of eq. (14), and sigma of eq. (12).
    const V xt1 = xh1 - x1;  // x̃1 = x̂1 - x1, eq. (10)
    const V ab3 = surf_.AB(2, xt1);
    const V xh1_dot = -ab3 + xh11;             // eq. (14)
    o.sigma = (xh1_dot - o.x1_dot_est) + ab3;  // eq. (12): σ = x̃1' + A3 + B3

    // Disturbance observer, eq. (15).
    o.q = o.e1_dot - c[kPInt];  // q = e1' - ∫p dt
    o.Z = c[kH] - o.q;          // Z = h - q
    o.xi = o.Z + c[kXiInt];     // ξ = Z + ∫(A4 + B4) dt
    const V ab4 = surf_.AB(3, o.Z);
    V h1(0.0);
    if constexpr (kScalar<V>) {
      // Implicit (sampled, simulation.switching = "implicit"): xi_{k+1} = xi_k + Ts h1(xi_{k+1}).
      h1 = its_ > 0.0 ? -implicit_switch(o.xi, its_, do_switch_gain(g, ft)).w : do_h1(g, ft, o.xi);
    } else {
      h1 = do_h1(g, ft, o.xi);
    }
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
      bool done = false;
      if constexpr (kScalar<V>) {
        if (its_ > 0.0) {
          u_sw = ofsmc_implicit_reaching(g, d1, o.s1, ab2, its_).w;
          done = true;
        }
      }
      if (!done) {
        const auto ps1 = L::abs_pow_pair(o.s1, g.beta1, g.beta2);
        u_sw = -(d1 + g.iota[0] * ps1.lo + g.iota[1] * ps1.hi) * L::sign(o.s1);
      }
    }
    // eq. (13): u = g^-1 (-f(t,x̂) + x2d' - Ȧ1 - Ḃ1 - A2(s1) - B2(s1) - d̂ + u1)
    o.u = (-f_hat + ref.x2d_dot - dab1 - ab2 - o.dhat + u_sw) / gg;
    // The input the plant receives: the command, or sat(u) under anti-windup (u_limit > 0).
    const bool aw = aw_;
    const V u_in = aw ? L::clamp(o.u, -u_limit_, u_limit_) : o.u;
    const V gu = gg * u_in;

    const V xh2_dot = so_xh2_dot(g, xh2, f_hat, gu);  // eq. (14)
    // e1'' for s2: observer -> x̂2' - x2d'; held/oracle -> estimate (+ oracle's u term).
    o.e1_ddot =
        obs ? V(xh2_dot - ref.x2d_dot) : V(est.x1_ddot + est.x1_ddot_per_u * u_in - ref.x2d_dot);
    o.s2 = (o.e1_ddot + dab1) + ab2;  // eq. (12): s2 = s1' + A2 + B2

    o.rate[kXh1] = xh1_dot;  // eq. (14)
    bool sigma_done = false;
    if constexpr (kScalar<V>) {
      if (its_ > 0.0) {
        // Implicit: sigma = x̂11 - x1'; under the designer's model sigma' = Q sign(sigma) - d̂
        // (measured x1') or + c1 x̂2 (observer source: x1' = x̂2).
        const double drift = obs ? g.c[0] * xh2 : -o.dhat;
        const SwitchGain k = so_switch_gain(g, ft, xh2, o.dhat, d1, model_.eta());
        o.rate[kXh11] = -implicit_switch(o.sigma + its_ * drift, its_, k).w + f_hat + gu;
        sigma_done = true;
      }
    }
    if (!sigma_done) {
      const V Q = so_gain_Q(g, ft, o.sigma, xh2, o.dhat, d1, V(model_.eta()));
      o.rate[kXh11] = Q * L::sign(o.sigma) + f_hat + gu;  // eq. (14)
    }
    o.rate[kXh2] = xh2_dot;  // eq. (14)
    if (tr_.integrated_switching) {
      bool u1_done = false;
      if constexpr (kScalar<V>) {
        if (its_ > 0.0) {
          // Implicit: under the designer's model s2 = u1, so s2_{k+1} = s2_k + Ts u1'.
          const SwitchGain k{d2, g.iota[0], g.beta1, ft ? g.iota[1] : 0.0, g.beta2};
          o.rate[kU1] = -implicit_switch(o.s2, its_, k).w;
          u1_done = true;
        }
      }
      if (!u1_done) {
        V k = d2;
        if (ft) {
          const auto ps2 = L::abs_pow_pair(o.s2, g.beta1, g.beta2);
          k += g.iota[0] * ps2.lo + g.iota[1] * ps2.hi;  // eq. (13)
        } else {
          k += g.iota[0] * L::abs_pow(o.s2, g.beta1);  // eq. (26)
        }
        o.rate[kU1] = -k * L::sign(o.s2);  // u1' = (-δ2 - ι1|s2|^β1 - ι2|s2|^β2) sign(s2)
      }
      // Anti-windup: u1 enters u as u1/g; hold it while it would drive a saturated u further out.
      if (aw) {
        if constexpr (kScalar<V>) {
          if (u_in != o.u && o.rate[kU1] * o.u / gg > 0.0) o.rate[kU1] = 0.0;
        } else {
          o.rate[kU1] =
              L::select((u_in != o.u) & (o.rate[kU1] * o.u / gg > V(0.0)), V(0.0), o.rate[kU1]);
        }
      }
    } else {
      o.rate[kU1] = V(0.0);
    }
    o.rate[kH] = o.dhat;                       // h' = d̂, eq. (15)
    o.rate[kPInt] = f_hat + gu - ref.x2d_dot;  // p = f(t,x̂) + g u - x2d'
    o.rate[kXiInt] = ab4;                      // (A4 + B4)(Z)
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
  double its_{0.0};  ///< implicit switching step Ts (scalar, sampled); 0 = explicit
};

template <class Model>
using ObserverController = BasicObserverController<Model, double>;

}  // namespace fxsmc
