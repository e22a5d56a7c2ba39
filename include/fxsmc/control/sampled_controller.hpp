/// @file
/// The deployable controller: one method's ObserverController (eq. 12-15 / 25-28, Remark 5), its
/// derivative source and its internal states, stepped as `u = ctrl.update(t, x1_measured)` at a
/// fixed sample period Ts. Independent of the simulator; the only input is the measured x1 (the
/// reference is part of the controller, as on a real drive).
///
/// Discretisation (explicit, documented in docs/robustness.md):
///  - the 7 internal states c = [x̂1, x̂11, x̂2, u1, h, ∫p, ∫(A4+B4)] of eq. (13)-(15) by forward
///    Euler at Ts:  c_{k+1} = c_k + Ts c'(t_k, y_k, c_k),  c' = ControlSignals::rate;
///  - the derivative source at the sample rate: "backward-difference" (BackwardDifference with
///    h = Ts: differences of the sampled x1 and of q), "observer" (the observer's x̂2), or "levant"
///    (LevantSource with tau = Ts), or "known-input" (KnownInputObserver at Ts, with the known
///    f̂ + g u injected). Never the true x2 or d ("oracle" is refused);
///  - u_k is applied over [t_k, t_k + Ts) (zero-order hold by the caller/actuator).
///  - switching = kImplicit (simulation.switching = "implicit"): the switching terms (OFSMC's
///    reaching law, Q sign(sigma), u1', h1) are solved at the end of the sample with the
///    designer's model (core/implicit.hpp, docs/discretisation.md); the other terms stay explicit.
///
/// Construction validates every parameter and throws ConfigError (validate() is the rule check
/// on its own; the Unchecked constructor builds without it); update() is noexcept and
/// performs no heap allocation (tests/test_sampled_no_alloc.cpp counts operator new).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>

#include "fxsmc/control/controller.hpp"
#include "fxsmc/control/derivatives.hpp"
#include "fxsmc/control/known_input.hpp"
#include "fxsmc/control/levant.hpp"
#include "fxsmc/control/switching.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/plant/concepts.hpp"
#include "fxsmc/plant/reference.hpp"

namespace fxsmc {

struct SampledControllerConfig {
  ControllerConfig controller{};              ///< method, gains, derivative source
  double sample_time{1e-3};                   ///< Ts, s
  LevantParams levant{};                      ///< used when controller.derivatives = levant
  CtrlState initial{CtrlState::Zero()};       ///< c(0): x̂1, x̂11, x̂2, u1, h, ∫p, ∫(A4+B4)
  Switching switching{Switching::kExplicit};  ///< discretisation of the switching terms
  KnownInputParams known_input{};             ///< used when controller.derivatives = known-input
};

/// The rules of a SampledControllerConfig (also used by the config loader).
void validate(const SampledControllerConfig& c, Validator& v);

/// validate() and ConfigError naming every broken rule (the host path).
void check(const SampledControllerConfig& c);

/// Construction from a configuration already checked (validate()/check()): no exception. The
/// float firmware build, which has none, calls validate() itself, then constructs with this tag.
struct Unchecked {};

/// V: double (one run: the SampledController of every existing caller), float (the laws in
/// single precision), or a batch of runs (one per SIMD lane: the method, the derivative source,
/// the switching, Ts, the Levant order/discretisation and anti-windup on/off shared; gains,
/// model parameters, initial state, L and u_limit per lane). Model is the designer's model of
/// value type V (a batch: every lane's), Ref the reference all lanes track.
template <class Model, class Ref, class V = double>
requires NominalModelFor<Model, V>
class BasicSampledController {
  using L = Lanes<V>;
  using S = LaneScalar<V>;

 public:
  using Value = V;
  using CState = BasicCtrlState<V>;
  using Signals_ = BasicControlSignals<V>;
  using KnownInput = BasicKnownInputObserver<V>;

  /// Throws ConfigError naming every broken rule.
  BasicSampledController(const SampledControllerConfig& cfg, const Model& model,
                         const Ref& ref) requires kScalar<V>
      : BasicSampledController((check(cfg), cfg), model, ref, Unchecked{}) {}
  /// cfg already checked: no exception.
  BasicSampledController(const SampledControllerConfig& cfg, const Model& model, const Ref& ref,
                         Unchecked /*tag*/) requires kScalar<V>
      : cfg_(cfg),
        ctrl_(cfg.controller, model),
        ref_(ref),
        bd_(cfg.sample_time),
        c_(cfg.initial.template cast<V>()),
        c_used_(c_) {
    if (cfg.controller.derivatives == DerivativeSource::kLevant) {
      lev_.emplace(levant_coefficients(cfg.levant, cfg.sample_time),
                   levant_coefficients(levant_w_params(cfg.levant), cfg.sample_time),
                   cfg.sample_time);
    }
    finish_setup([&](int) -> const SampledControllerConfig& { return cfg; });
  }
  /// A batch: lane w runs cfg_of(w), each checked (a loaded run configuration is).
  template <class C>
  BasicSampledController(C&& cfg_of, const Model& model, const Ref& ref) requires(!kScalar<V>)
      : cfg_(cfg_of(0)),
        ctrl_([&](int w) -> const ControllerConfig& { return cfg_of(w).controller; }, model),
        ref_(ref),
        bd_(cfg_.sample_time) {
    for (int i = 0; i < kNCtrl; ++i) {
      c_[i] = L::make([&](int w) { return cfg_of(w).initial[i]; });
    }
    c_used_ = c_;
    if (cfg_.controller.derivatives == DerivativeSource::kLevant) {
      const double ts = cfg_.sample_time;
      lev_.emplace(
          [&](int w) { return levant_coefficients(cfg_of(w).levant, ts); },
          [&](int w) { return levant_coefficients(levant_w_params(cfg_of(w).levant), ts); }, ts);
    }
    finish_setup(cfg_of);
  }

  /// One sample at time t with the measured x1: returns u(t_k), to be held until t_k + Ts.
  [[nodiscard]] V update(double t, V x1_measured) noexcept {
    const RefSample r = ref_(t);
    BasicDerivativeEstimate<V> est{};
    switch (cfg_.controller.derivatives) {
      case DerivativeSource::kBackwardDifference:
        est = bd_.push(x1_measured, V(r.x2d), c_[kPInt]);
        break;
      case DerivativeSource::kLevant:
        est = lev_->push(x1_measured, V(r.x1d), c_[kPInt]);
        break;
      case DerivativeSource::kKnownInput:
        est = known_input_estimate(t, x1_measured);
        break;
      case DerivativeSource::kObserver:
      case DerivativeSource::kOracle:
        break;  // observer: formed inside evaluate(); oracle refused
    }
    last_ = ctrl_.evaluate(BasicMeasurement<V>{t, x1_measured}, r, c_, est);
    if (kio_) {
      // the known acceleration over [t_k, t_k + Ts): f(t, y, x̂2) + g u (sat(u) under anti-windup)
      V u_in = last_.u;
      if constexpr (kScalar<V>) {
        const double ul = cfg_.controller.u_limit;
        if (ul > 0.0) u_in = static_cast<V>(std::clamp(static_cast<double>(last_.u), -ul, ul));
      } else {
        if (aw_) u_in = L::clamp(last_.u, -u_limit_, u_limit_);
      }
      const Model& m = ctrl_.model();
      kio_->update(x1_measured, m.f(t, x1_measured, kio_->x2()) + m.g(t, x1_measured) * u_in);
    }
    c_used_ = c_;
    c_ += static_cast<S>(cfg_.sample_time) * last_.rate;  // forward Euler of eq. (13)-(15) at Ts
    return last_.u;
  }

  /// New gains g (already checked: check_gains) and the designer's model that goes with them
  /// (c1 enters the manipulator's delta2, eq. 36), from the next update on; the internal states
  /// and the derivative source's state are kept. No exception (fxsmc export's
  /// fxsmc_ctrl_set_gains).
  void set_gains(const Gains& g, const Model& model) noexcept requires kScalar<V> {
    cfg_.controller.gains = g;
    const double its = ctrl_.implicit_step();
    ctrl_ = BasicObserverController<Model, V>(cfg_.controller, model);
    ctrl_.set_implicit_step(its);
  }

  /// The known-input observer (derivatives = known-input), else nullptr.
  [[nodiscard]] const KnownInput* known_input() const noexcept { return kio_ ? &*kio_ : nullptr; }
  /// Signals of the last update (u, d̂, s1, s2, σ, Z, ξ, ...).
  [[nodiscard]] const Signals_& last() const noexcept { return last_; }
  /// The internal state the last update used (c_k) and the one the next will use (c_{k+1}).
  [[nodiscard]] const CState& state_used() const noexcept { return c_used_; }
  [[nodiscard]] const CState& state() const noexcept { return c_; }
  [[nodiscard]] double sample_time() const noexcept { return cfg_.sample_time; }
  /// The configuration (a batch: lane 0's, whose shared fields are every lane's).
  [[nodiscard]] const SampledControllerConfig& config() const noexcept { return cfg_; }
  /// The designer's model the laws evaluate (this controller's own copy).
  [[nodiscard]] const Model& model() const noexcept { return ctrl_.model(); }
  /// The reference the controller tracks (its own copy).
  [[nodiscard]] const Ref& reference() const noexcept { return ref_; }

 private:
  /// What both constructors share: implicit switching, the known-input observer, u_limit.
  template <class C>
  void finish_setup(C&& cfg_of) {
    const SampledControllerConfig& c0 = cfg_of(0);
    if (c0.switching == Switching::kImplicit) ctrl_.set_implicit_step(c0.sample_time);
    if (c0.controller.derivatives == DerivativeSource::kKnownInput) {
      const double ts = c0.sample_time;
      kio_.emplace([&](int w) { return known_input_gains(cfg_of(w).known_input, ts); }, c_[kXh2]);
    }
    if constexpr (!kScalar<V>) {
      u_limit_ = L::make([&](int w) { return cfg_of(w).controller.u_limit; });
      aw_ = c0.controller.u_limit > 0.0;
    }
  }

  /// control/known_input.hpp: x1' = x̂2, x1'' = f(t,y,x̂2) + ŵ + g u (u term by x1_ddot_per_u),
  /// q' = f(t,y,x̂2) - f(t,y,x̂2 of eq. 14) + ŵ (u cancels).
  [[nodiscard]] BasicDerivativeEstimate<V> known_input_estimate(double t, V y) noexcept {
    kio_->start(y);
    const Model& m = ctrl_.model();
    const V f_obs = m.f(t, y, kio_->x2());
    BasicDerivativeEstimate<V> e{};
    e.x1_dot = kio_->x2();
    e.x1_ddot = f_obs + kio_->w();
    e.x1_ddot_per_u = m.g(t, y);
    e.q_dot = f_obs - m.f(t, y, c_[kXh2]) + kio_->w();
    return e;
  }

  SampledControllerConfig cfg_;
  BasicObserverController<Model, V> ctrl_;
  Ref ref_;
  BasicBackwardDifference<V> bd_;
  std::optional<BasicLevantSource<V>> lev_;  // in-place storage, no heap
  std::optional<KnownInput> kio_;
  CState c_{};
  CState c_used_{};
  Signals_ last_{};
  V u_limit_ = V(0.0);  ///< a batch: per lane (aw_: anti-windup on in every lane)
  bool aw_{false};
};

/// The deployable controller of one run (every existing caller).
template <NominalModel Model, class Ref>
using SampledController = BasicSampledController<Model, Ref, double>;

}  // namespace fxsmc
