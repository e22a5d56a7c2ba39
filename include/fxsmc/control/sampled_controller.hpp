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
/// Construction validates every parameter and throws ConfigError; update() is noexcept and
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

template <NominalModel Model, class Ref>
class SampledController {
 public:
  /// Throws ConfigError naming every broken rule.
  SampledController(const SampledControllerConfig& cfg, const Model& model, const Ref& ref)
      : cfg_(checked(cfg)),
        ctrl_(cfg.controller, model),
        ref_(ref),
        bd_(cfg.sample_time),
        c_(cfg.initial),
        c_used_(cfg.initial) {
    if (cfg.controller.derivatives == DerivativeSource::kLevant)
      lev_.emplace(cfg.levant, cfg.sample_time);
    if (cfg.switching == Switching::kImplicit) ctrl_.set_implicit_step(cfg.sample_time);
    if (cfg.controller.derivatives == DerivativeSource::kKnownInput)
      kio_.emplace(cfg.known_input, cfg.sample_time, cfg.initial[kXh2]);
  }

  /// One sample at time t with the measured x1: returns u(t_k), to be held until t_k + Ts.
  [[nodiscard]] double update(double t, double x1_measured) noexcept {
    const RefSample r = ref_(t);
    DerivativeEstimate est{};
    switch (cfg_.controller.derivatives) {
      case DerivativeSource::kBackwardDifference:
        est = bd_.push(x1_measured, r.x2d, c_[kPInt]);
        break;
      case DerivativeSource::kLevant:
        est = lev_->push(x1_measured, r.x1d, c_[kPInt]);
        break;
      case DerivativeSource::kKnownInput:
        est = known_input_estimate(t, x1_measured);
        break;
      case DerivativeSource::kObserver:
      case DerivativeSource::kOracle:
        break;  // observer: formed inside evaluate(); oracle refused
    }
    last_ = ctrl_.evaluate(Measurement{t, x1_measured}, r, c_, est);
    if (kio_) {
      // the known acceleration over [t_k, t_k + Ts): f(t, y, x̂2) + g u (sat(u) under anti-windup)
      const double ul = cfg_.controller.u_limit;
      const double u_in = ul > 0.0 ? std::clamp(last_.u, -ul, ul) : last_.u;
      const Model& m = ctrl_.model();
      kio_->update(x1_measured, m.f(t, x1_measured, kio_->x2()) + m.g(t, x1_measured) * u_in);
    }
    c_used_ = c_;
    c_ += cfg_.sample_time * last_.rate;  // forward Euler of eq. (13)-(15) states at Ts
    return last_.u;
  }

  /// The known-input observer (derivatives = known-input), else nullptr.
  [[nodiscard]] const KnownInputObserver* known_input() const noexcept {
    return kio_ ? &*kio_ : nullptr;
  }
  /// Signals of the last update (u, d̂, s1, s2, σ, Z, ξ, ...).
  [[nodiscard]] const ControlSignals& last() const noexcept { return last_; }
  /// The internal state the last update used (c_k) and the one the next will use (c_{k+1}).
  [[nodiscard]] const CtrlState& state_used() const noexcept { return c_used_; }
  [[nodiscard]] const CtrlState& state() const noexcept { return c_; }
  [[nodiscard]] double sample_time() const noexcept { return cfg_.sample_time; }
  [[nodiscard]] const SampledControllerConfig& config() const noexcept { return cfg_; }
  /// The designer's model the laws evaluate (this controller's own copy).
  [[nodiscard]] const Model& model() const noexcept { return ctrl_.model(); }
  /// The reference the controller tracks (its own copy).
  [[nodiscard]] const Ref& reference() const noexcept { return ref_; }

 private:
  static const SampledControllerConfig& checked(const SampledControllerConfig& c) {
    Validator v;
    validate(c, v);
    v.throw_if_any();
    return c;
  }

  /// control/known_input.hpp: x1' = x̂2, x1'' = f(t,y,x̂2) + ŵ + g u (u term by x1_ddot_per_u),
  /// q' = f(t,y,x̂2) - f(t,y,x̂2 of eq. 14) + ŵ (u cancels).
  [[nodiscard]] DerivativeEstimate known_input_estimate(double t, double y) noexcept {
    kio_->start(y);
    const Model& m = ctrl_.model();
    const double f_obs = m.f(t, y, kio_->x2());
    DerivativeEstimate e{};
    e.x1_dot = kio_->x2();
    e.x1_ddot = f_obs + kio_->w();
    e.x1_ddot_per_u = m.g(t, y);
    e.q_dot = f_obs - m.f(t, y, c_[kXh2]) + kio_->w();
    return e;
  }

  SampledControllerConfig cfg_;
  ObserverController<Model> ctrl_;
  Ref ref_;
  BackwardDifference bd_;
  std::optional<LevantSource> lev_;  // in-place storage, no heap
  std::optional<KnownInputObserver> kio_;
  CtrlState c_;
  CtrlState c_used_;
  ControlSignals last_{};
};

}  // namespace fxsmc
