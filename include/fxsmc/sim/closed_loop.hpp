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
#include "fxsmc/control/known_input.hpp"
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
/// The closed-loop state of value type V (State for double; one run per lane for a batch).
template <class V>
using BasicState = VecOf<V, kNx>;

[[nodiscard]] inline CtrlState ctrl_part(const State& x) { return x.segment<kNCtrl>(kNPlant); }

/// Actuator saturation for value type V: ActuatorParams::apply per lane (u_max per lane, 0: none).
template <class V>
struct BasicSaturation {
  V u_max = V(0.0);
  [[nodiscard]] V apply(V u) const noexcept {
    using L = Lanes<V>;
    if constexpr (kScalar<V>) {
      return ActuatorParams{u_max, false}.apply(u);
    } else {
      return L::select(u_max > V(0.0), L::clamp(u, -u_max, u_max), u);
    }
  }
};

/// The closed loop for one run (V = double) or a batch of runs (one per lane). P is a plant of
/// value type V: its model carries each lane's parameters; the reference is one for the batch.
/// Pow: how the laws take their powers (core/power_group.hpp; NativePowers: the reference, the
/// packed powers of the single-run SIMD engine: core/packed_pow.hpp).
template <class P, class Ref, class V = double, class Pow = NativePowers>
requires PlantFor<P, V>
class BasicClosedLoop {
 public:
  using Model = typename P::Model;
  using Powers = Pow;
  using Controller = BasicObserverController<Model, V>;
  using X = BasicState<V>;
  using Signals_ = BasicSignals<V>;
  using Estimate = BasicDerivativeEstimate<V>;
  BasicClosedLoop(const P& plant, const Ref& ref, const ControllerConfig& cfg) requires kScalar<V>
      : plant_(plant), ref_(ref), ctrl_(cfg, plant.model()) {}
  /// A batch: lane w's controller runs cfg_of(w).
  template <class C>
  BasicClosedLoop(const P& plant, const Ref& ref, C&& cfg_of) requires(!kScalar<V>)
      : plant_(plant), ref_(ref), ctrl_(cfg_of, plant.model()) {}

  [[nodiscard]] const Controller& controller() const noexcept { return ctrl_; }
  [[nodiscard]] const P& plant() const noexcept { return plant_; }
  [[nodiscard]] const Ref& reference() const noexcept { return ref_; }

  /// DIAGNOSTIC only: the "oracle" derivative source reads the true plant state. Never used by
  /// the backward-difference or observer readings.
  [[nodiscard]] Estimate oracle_estimate(double t, const X& x) const noexcept {
    const Model& m = plant_.model();
    Estimate e;
    e.x1_dot = x[kX2];
    e.x1_ddot = plant_.accel(t, x[kX1], x[kX2], V(0.0));  // f(t,x) + d, without the u term
    e.x1_ddot_per_u = m.g(t, x[kX1]);
    // q' = e1'' - p = (f + g u + d - x2d') - (f(t,x̂) + g u - x2d') = f + d - f(t,x̂)
    e.q_dot = e.x1_ddot - m.f(t, x[kX1], x[kXh2 + kNPlant]);
    return e;
  }

  /// Actuator saturation applied to the u that drives the plant ([actuator], off by default).
  void set_actuator(const ActuatorParams& a) noexcept requires kScalar<V> {
    act_ = a;
    sat_.u_max = a.u_max;
  }
  /// A batch: lane w saturates at u_max_of(w).
  template <class F>
  void set_saturation(F&& u_max_of) {
    sat_.u_max = Lanes<V>::make(u_max_of);
  }
  [[nodiscard]] const ActuatorParams& actuator() const noexcept { return act_; }

  /// Controller signals and the full state derivative at (t, x). `y_held`: the per-step held
  /// sensor output when a [measurement] model is active (`sensed`); otherwise the controller sees
  /// the stage value of x1 (Simulink parity).
  [[nodiscard]] BasicControlSignals<V> control(double t, const X& x, const RefSample& r,
                                               const Estimate& held, bool sensed,
                                               V y_held) const noexcept {
    const bool oracle = ctrl_.config().derivatives == DerivativeSource::kOracle;
    const Estimate est = oracle ? oracle_estimate(t, x) : held;
    // The controller sees the measurement x1 and its own states only.
    return ctrl_.template evaluate<Pow>(BasicMeasurement<V>{t, sensed ? y_held : x[kX1]}, r,
                                        x.data() + kNPlant, est);
  }
  [[nodiscard]] ControlSignals control(
      double t, const State& x, const DerivativeEstimate& held,
      std::optional<double> y_held = std::nullopt) const noexcept requires kScalar<V> {
    return control(t, x, ref_(t), held, y_held.has_value(), y_held.value_or(0.0));
  }

  /// X' = F(t, X): the plant is the only place that reads the true x2 and d.
  [[nodiscard]] X rhs(double t, const X& x, const RefSample& r, const Estimate& held, bool sensed,
                      V y_held) const noexcept {
    return rhs_from(t, x, control(t, x, r, held, sensed, y_held));
  }
  [[nodiscard]] State rhs(
      double t, const State& x, const DerivativeEstimate& held,
      std::optional<double> y_held = std::nullopt) const noexcept requires kScalar<V> {
    return rhs(t, x, ref_(t), held, y_held.has_value(), y_held.value_or(0.0));
  }

  /// Both from one controller evaluation: the engine's logged sample and RK4's first stage k1
  /// (bit-identical to rhs()). r = reference()(t), at hand (callgrind: an out-of-line reference
  /// is not merged by the compiler).
  using Evaluation = LoopEvaluation<V, 1, X>;
  [[nodiscard]] Evaluation evaluate(double t, const X& x, const RefSample& r, const Estimate& held,
                                    bool sensed, V y_held) const noexcept {
    const BasicControlSignals<V> cs = control(t, x, r, held, sensed, y_held);
    return Evaluation{{signals_from(t, x, r, cs, sensed ? y_held : x[kX1])},
                      rhs_from(t, x, cs)};  // in place
  }
  [[nodiscard]] Evaluation evaluate(
      double t, const State& x, const DerivativeEstimate& held,
      std::optional<double> y_held = std::nullopt) const noexcept requires kScalar<V> {
    return evaluate(t, x, ref_(t), held, y_held.has_value(), y_held.value_or(0.0));
  }

 private:
  [[nodiscard]] X rhs_from(double t, const X& x, const BasicControlSignals<V>& cs) const noexcept {
    X dx;
    dx[kX1] = x[kX2];                                             // eq. (33): x1' = x2
    dx[kX2] = plant_.accel(t, x[kX1], x[kX2], sat_.apply(cs.u));  // x2' = f + g sat(u) + d
    for (int i = 0; i < kNCtrl; ++i) dx[kNPlant + i] = cs.rate[i];
    return dx;
  }

  [[nodiscard]] Signals_ signals_from(double t, const X& x, const RefSample& r,
                                      const BasicControlSignals<V>& cs, V x1_seen) const noexcept {
    const V x1 = x[kX1], x2 = x[kX2];
    const V u = sat_.apply(cs.u);
    return make_signals<V>(t, x1, x2, r, x.data() + kNPlant, disturbance_seen(plant_, t, x1, x2, u),
                           cs, u, cs.u, x1_seen);
  }

  P plant_;
  Ref ref_;
  Controller ctrl_;
  ActuatorParams act_{};
  BasicSaturation<V> sat_{};
};

template <Plant P, class Ref>
using ClosedLoop = BasicClosedLoop<P, Ref, double>;

/// What the loop adds to the ideal one: Levant parameters (derivatives = levant), the x1 sensor
/// and the actuator. All defaults are the ideal loop.
struct LoopExtras {
  LevantParams levant{};
  KnownInputParams known_input{};  ///< sampled mode, derivatives = known-input
  MeasurementParams measurement{};
  ActuatorParams actuator{};
};

/// The states and outputs of one joint that the engine checks (sim/engine.hpp, step 4), in
/// report order: the 9 states of the single-joint layout, then u, d̂, s1, s2, σ, ξ.
template <class V, class F>
[[gnu::always_inline]] inline void for_each_checked_joint(int joint, const BasicSignals<V>& s,
                                                          const V* state, F&& f) {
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

/// The reference samples of the last two distinct times asked for: RK4's stages 2 and 3 share
/// t_k + h/2, and stage 4's t_{k+1} is the next step's t (the canonical grid, sim/engine.hpp), so
/// a step evaluates the reference twice instead of four times. Bit-identical to evaluating it.
template <class Ref>
class RefCache {
 public:
  explicit RefCache(const Ref& ref) : ref_(ref) {}
  [[nodiscard]] const Ref& reference() const noexcept { return ref_; }
  [[nodiscard]] const RefSample& at(double t) const noexcept {
    if (t == t_[0]) return r_[0];
    if (t == t_[1]) return r_[1];
    const std::size_t i = next_;
    next_ ^= 1U;
    t_[i] = t;
    r_[i] = ref_(t);
    return r_[i];
  }

 private:
  Ref ref_;
  mutable std::array<double, 2> t_{std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::quiet_NaN()};
  mutable std::array<RefSample, 2> r_{};
  mutable std::size_t next_{0};
};

/// The continuous-mode system of the engine (controller_mode = "continuous"): the derivative
/// source is sampled once per step and held over the RK4 stages; the controller is evaluated in
/// every stage (Simulink parity). With a [measurement] model the sensor output is sampled once
/// per step and is what the derivative source AND the controller see; the actuator saturates the
/// u that drives the plant. V = double: one run; a batch: one run per lane, each lane with its
/// own sensor and derivative source (scalar, once per step) and the laws and plant in lanes.
template <class P, class Ref, class V = double, class Pow = NativePowers>
class BasicContinuousSystem {
  using L = Lanes<V>;
  static constexpr auto kW = static_cast<std::size_t>(L::kWidth);

 public:
  using Value = V;
  using StateVec = BasicState<V>;
  static constexpr int kJoints = 1;
  using Loop = BasicClosedLoop<P, Ref, V, Pow>;
  using Evaluation = LoopEvaluation<V, 1, StateVec>;

  BasicContinuousSystem(const Loop& loop, double step, const LoopExtras& ex) requires kScalar<V>
      : BasicContinuousSystem(loop, step, [&](int) -> const LoopExtras& { return ex; }) {
    loop_.set_actuator(ex.actuator);
  }
  /// A batch: lane w has the sensor, the differentiator and the actuator of extras_of(w); the
  /// sensor is active in every lane or in none (study/batch.cpp groups runs so).
  template <class E>
  BasicContinuousSystem(const Loop& loop, double step, E&& extras_of)
      : loop_(loop),
        refs_(loop.reference()),
        sensed_(extras_of(0).measurement.active()),
        levant_(loop.controller().config().derivatives == DerivativeSource::kLevant) {
    for (std::size_t w = 0; w < kW; ++w) {
      const LoopExtras& ex = extras_of(static_cast<int>(w));
      bd_[w].emplace(step);
      sensor_[w].emplace(ex.measurement);
      if (levant_) lev_[w].emplace(ex.levant, step);
    }
    if constexpr (!kScalar<V>) {
      loop_.set_saturation([&](int w) { return extras_of(w).actuator.u_max; });
    }
  }

  /// Held over step k: only the measured x1 and the DO's own ∫p enter.
  void sample(long /*k*/, double t, const StateVec& x) {
    const RefSample& r = refs_.at(t);
    if constexpr (kScalar<V>) {
      const double y = sensor_[0]->sample(x[kX1]);
      held_ = levant_ ? lev_[0]->push(y, r.x1d, x[kNPlant + kPInt])
                      : bd_[0]->push(y, r.x2d, x[kNPlant + kPInt]);
      y_held_ = y;
    } else {
      std::array<double, kW> x1{}, p{}, y{};
      std::array<DerivativeEstimate, kW> e{};
      L::store(x[kX1], x1.data());
      L::store(x[kNPlant + kPInt], p.data());
      for (std::size_t w = 0; w < kW; ++w) {
        y[w] = sensor_[w]->sample(x1[w]);
        e[w] = levant_ ? lev_[w]->push(y[w], r.x1d, p[w]) : bd_[w]->push(y[w], r.x2d, p[w]);
      }
      held_.x1_dot = L::make([&](int w) { return e[static_cast<std::size_t>(w)].x1_dot; });
      held_.x1_ddot = L::make([&](int w) { return e[static_cast<std::size_t>(w)].x1_ddot; });
      held_.x1_ddot_per_u =
          L::make([&](int w) { return e[static_cast<std::size_t>(w)].x1_ddot_per_u; });
      held_.q_dot = L::make([&](int w) { return e[static_cast<std::size_t>(w)].q_dot; });
      y_held_ = L::make([&](int w) { return y[static_cast<std::size_t>(w)]; });
    }
  }
  [[nodiscard]] Evaluation evaluate(double t, const StateVec& x) const noexcept {
    return loop_.evaluate(t, x, refs_.at(t), held_, sensed_, y_held_);
  }
  [[nodiscard]] StateVec rate(double t, const StateVec& x) const noexcept {
    return loop_.rhs(t, x, refs_.at(t), held_, sensed_, y_held_);
  }
  [[nodiscard]] V g(int /*joint*/, double t, const StateVec& x) const noexcept {
    return loop_.plant().model().g(t, x[kX1]);
  }
  /// The loop this system drives (its plant and controller are the run's copies).
  [[nodiscard]] const Loop& loop() const noexcept { return loop_; }
  [[nodiscard]] static V x1(int /*joint*/, const StateVec& x) noexcept { return x[kX1]; }
  template <class F>
  [[gnu::always_inline]] void for_each_checked(const Evaluation& ev, const StateVec& x,
                                               F&& f) const {
    for_each_checked_joint(0, ev.signals[0], x.data(), f);
  }

 private:
  Loop loop_;
  RefCache<Ref> refs_;
  std::array<std::optional<BackwardDifference>, kW> bd_;
  std::array<std::optional<LevantSource>, kW> lev_;
  std::array<std::optional<Sensor>, kW> sensor_;
  bool sensed_{false};
  bool levant_{false};
  BasicDerivativeEstimate<V> held_{};
  V y_held_ = V(0.0);
};

template <Plant P, class Ref>
using ContinuousSystem = BasicContinuousSystem<P, Ref, double>;

}  // namespace fxsmc
