/// @file
/// The closed loop of Fig. 1: plant (eq. 8) + observer-based controller (eq. 12-15) + derivative
/// source. State X = [x1, x2 | x̂1, x̂11, x̂2, u1, h, ∫p, ∫(A4+B4)]. The RHS is a pure function.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <optional>

#include "fxsmc/control/controller.hpp"
#include "fxsmc/control/derivatives.hpp"
#include "fxsmc/control/levant.hpp"
#include "fxsmc/plant/concepts.hpp"
#include "fxsmc/plant/reference.hpp"
#include "fxsmc/sim/engine.hpp"
#include "fxsmc/sim/measurement.hpp"
#include "fxsmc/sim/signals.hpp"

namespace fxsmc {

inline constexpr int kX1 = 0;  ///< x1 (rad)
inline constexpr int kX2 = 1;  ///< x2 (rad/s)
inline constexpr int kNPlant = 2;
inline constexpr int kNx = kNPlant + kNCtrl;
using State = Eigen::Matrix<double, kNx, 1>;

[[nodiscard]] inline CtrlState ctrl_part(const State& x) { return x.segment<kNCtrl>(kNPlant); }

template <Plant P, class Ref>
class ClosedLoop {
 public:
  using Model = typename P::Model;
  ClosedLoop(const P& plant, const Ref& ref, const ControllerConfig& cfg)
      : plant_(plant), ref_(ref), ctrl_(cfg, plant.model()) {}

  [[nodiscard]] const ObserverController<Model>& controller() const noexcept { return ctrl_; }
  [[nodiscard]] const P& plant() const noexcept { return plant_; }
  [[nodiscard]] const Ref& reference() const noexcept { return ref_; }

  /// DIAGNOSTIC only: the "oracle" derivative source reads the true plant state. Never used by
  /// the backward-difference or observer readings.
  [[nodiscard]] DerivativeEstimate oracle_estimate(double t, const State& x) const noexcept {
    const Model& m = plant_.model();
    DerivativeEstimate e;
    e.x1_dot = x[kX2];
    e.x1_ddot = plant_.accel(t, x[kX1], x[kX2], 0.0);  // f(t,x) + d, without the u term
    e.x1_ddot_per_u = m.g(t, x[kX1]);
    // q' = e1'' - p = (f + g u + d - x2d') - (f(t,x̂) + g u - x2d') = f + d - f(t,x̂)
    e.q_dot = e.x1_ddot - m.f(t, x[kX1], x[kXh2 + kNPlant]);
    return e;
  }

  /// Actuator saturation applied to the u that drives the plant ([actuator], off by default).
  void set_actuator(const ActuatorParams& a) noexcept { act_ = a; }
  [[nodiscard]] const ActuatorParams& actuator() const noexcept { return act_; }

  /// Controller signals and the full state derivative at (t, x). `y_held`: the per-step held
  /// sensor output when a [measurement] model is active; otherwise the controller sees the
  /// stage value of x1 (Simulink parity).
  [[nodiscard]] ControlSignals control(double t, const State& x, const DerivativeEstimate& held,
                                       std::optional<double> y_held = std::nullopt) const noexcept {
    return control(t, x, ref_(t), held, y_held);
  }
  /// The same with the reference sample r = reference()(t) already at hand.
  [[nodiscard]] ControlSignals control(double t, const State& x, const RefSample& r,
                                       const DerivativeEstimate& held,
                                       std::optional<double> y_held) const noexcept {
    const bool oracle = ctrl_.config().derivatives == DerivativeSource::kOracle;
    const DerivativeEstimate est = oracle ? oracle_estimate(t, x) : held;
    // The controller sees the measurement x1 and its own states only.
    return ctrl_.evaluate(Measurement{t, y_held.value_or(x[kX1])}, r, ctrl_part(x), est);
  }

  /// X' = F(t, X): the plant is the only place that reads the true x2 and d.
  [[nodiscard]] State rhs(double t, const State& x, const DerivativeEstimate& held,
                          std::optional<double> y_held = std::nullopt) const noexcept {
    return rhs_from(t, x, control(t, x, held, y_held));
  }

  /// Both from one controller evaluation: the engine's logged sample and RK4's first stage k1
  /// (bit-identical to rhs()).
  using Evaluation = LoopEvaluation<double, 1, State>;
  [[nodiscard]] Evaluation evaluate(double t, const State& x, const DerivativeEstimate& held,
                                    std::optional<double> y_held = std::nullopt) const noexcept {
    return evaluate(t, x, ref_(t), held, y_held);
  }
  /// The same with r = reference()(t) at hand: one reference evaluation for the controller and
  /// the log (callgrind: an out-of-line reference is not merged by the compiler).
  [[nodiscard]] Evaluation evaluate(double t, const State& x, const RefSample& r,
                                    const DerivativeEstimate& held,
                                    std::optional<double> y_held) const noexcept {
    const ControlSignals cs = control(t, x, r, held, y_held);
    return Evaluation{{signals_from(t, x, r, cs, y_held)}, rhs_from(t, x, cs)};  // in place
  }

 private:
  [[nodiscard]] State rhs_from(double t, const State& x, const ControlSignals& cs) const noexcept {
    State dx;
    dx[kX1] = x[kX2];                                             // eq. (33): x1' = x2
    dx[kX2] = plant_.accel(t, x[kX1], x[kX2], act_.apply(cs.u));  // x2' = f + g sat(u) + d
    dx.template segment<kNCtrl>(kNPlant) = cs.rate;
    return dx;
  }

  [[nodiscard]] Signals signals_from(double t, const State& x, const RefSample& r,
                                     const ControlSignals& cs,
                                     std::optional<double> y_held) const noexcept {
    const double x1 = x[kX1], x2 = x[kX2];
    return make_signals(t, x1, x2, r, ctrl_part(x), plant_.d_effective(t, x1, x2), cs,
                        act_.apply(cs.u), cs.u, y_held.value_or(x1));
  }

  P plant_;
  Ref ref_;
  ObserverController<Model> ctrl_;
  ActuatorParams act_{};
};

/// What the loop adds to the ideal one: Levant parameters (derivatives = levant), the x1 sensor
/// and the actuator. All defaults are the ideal loop.
struct LoopExtras {
  LevantParams levant{};
  MeasurementParams measurement{};
  ActuatorParams actuator{};
};

/// The states and outputs of one joint that the engine checks (sim/engine.hpp, step 4), in
/// report order: the 9 states of the single-joint layout, then u, d̂, s1, s2, σ, ξ.
template <class F>
[[gnu::always_inline]] inline void for_each_checked_joint(int joint, const Signals& s,
                                                          const double* state, F&& f) {
  static constexpr std::array<const char*, kNx> kStateNames = {
      "x1", "x2", "xhat1", "xhat11", "xhat2", "u1", "h", "int_p", "int_A4B4"};
  for (std::size_t i = 0; i < kStateNames.size(); ++i) f(joint, kStateNames[i], state[i]);
  f(joint, "u", s.u);
  f(joint, "dhat", s.dhat);
  f(joint, "s1", s.s1);
  f(joint, "s2", s.s2);
  f(joint, "sigma", s.sigma);
  f(joint, "xi", s.xi);
}

/// The continuous-mode system of the engine (controller_mode = "continuous"): the derivative
/// source is sampled once per step and held over the RK4 stages; the controller is evaluated in
/// every stage (Simulink parity). With a [measurement] model the sensor output is sampled once
/// per step and is what the derivative source AND the controller see; the actuator saturates the
/// u that drives the plant.
template <Plant P, class Ref>
class ContinuousSystem {
 public:
  using Value = double;
  using StateVec = State;
  static constexpr int kJoints = 1;
  using Evaluation = LoopEvaluation<double, 1, State>;

  ContinuousSystem(const ClosedLoop<P, Ref>& loop, double step, const LoopExtras& ex)
      : loop_(loop),
        bd_(step),
        sensor_(ex.measurement),
        sensed_(ex.measurement.active()),
        levant_(loop.controller().config().derivatives == DerivativeSource::kLevant) {
    loop_.set_actuator(ex.actuator);
    if (levant_) lev_.emplace(ex.levant, step);
  }

  /// Held over step k: only the measured x1 and the DO's own ∫p enter.
  void sample(long /*k*/, double t, const State& x) {
    ref_t_ = t;
    ref_ = loop_.reference()(t);
    const RefSample& r = ref_;
    const double y = sensor_.sample(x[kX1]);
    held_ =
        levant_ ? lev_->push(y, r.x1d, x[kNPlant + kPInt]) : bd_.push(y, r.x2d, x[kNPlant + kPInt]);
    y_held_ = sensed_ ? std::optional<double>(y) : std::nullopt;
  }
  [[nodiscard]] Evaluation evaluate(double t, const State& x) const noexcept {
    // The engine evaluates at the sampled t_k: reuse that step's reference sample.
    return loop_.evaluate(t, x, t == ref_t_ ? ref_ : loop_.reference()(t), held_, y_held_);
  }
  [[nodiscard]] State rate(double t, const State& x) const noexcept {
    return loop_.rhs(t, x, held_, y_held_);
  }
  [[nodiscard]] double g(int /*joint*/, double t, const State& x) const noexcept {
    return loop_.plant().model().g(t, x[kX1]);
  }
  [[nodiscard]] static double x1(int /*joint*/, const State& x) noexcept { return x[kX1]; }
  template <class F>
  [[gnu::always_inline]] void for_each_checked(const Evaluation& ev, const State& x, F&& f) const {
    for_each_checked_joint(0, ev.signals[0], x.data(), f);
  }

 private:
  ClosedLoop<P, Ref> loop_;
  BackwardDifference bd_;
  std::optional<LevantSource> lev_;
  Sensor sensor_;
  bool sensed_;
  bool levant_;
  DerivativeEstimate held_{};
  std::optional<double> y_held_;
  double ref_t_{std::numeric_limits<double>::quiet_NaN()};  ///< t of ref_ (NaN: none yet)
  RefSample ref_{};
};

}  // namespace fxsmc
