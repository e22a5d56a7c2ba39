/// @file
/// N joints, one observer-based controller each (Remarks 1 and 6). The state stacks one block per
/// joint with exactly the single-joint layout of closed_loop.hpp:
///   X = [x1_1, x2_1, ctrl_1(7) | x1_2, x2_2, ctrl_2(7) | ...],  x1_i = q_i, x2_i = q_i'.
/// Joint i's controller sees only its measured q_i, its reference and its own states; the plant
/// integrates the coupled q'' = accel(t, q, q', u). Same RK4, same held derivative sources per
/// joint (backward differences or Levant's), same Signals per joint as the single-joint loop. With
/// a [measurement] model every joint has its own sensor (the same model, its own noise stream: seed
/// + i for joint i + 1), sampled once per step as in the single-joint loop; [actuator] u_max
/// saturates every joint's torque.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "fxsmc/control/levant.hpp"
#include "fxsmc/plant/two_link.hpp"
#include "fxsmc/sim/measurement.hpp"
#include "fxsmc/sim/signals.hpp"
#include "fxsmc/sim/simulator.hpp"

namespace fxsmc {

/// A plant whose controllers command through a vector nominal model (plant/urdf_arm.hpp): the
/// commands v become the torques tau = input_map(q, qhat', v), from the measured q and the
/// observers' x-hat2 only.
template <class P>
concept HasInputMap = requires(const P& p, const typename P::Vec& v) {
  { p.input_map(v, v, v) } -> std::convertible_to<typename P::Vec>;
};

template <MultiPlant P, class Ref>
class MultiClosedLoop {
 public:
  static constexpr int kN = P::kJoints;
  static constexpr int kDim = kN * kNx;
  using Model = typename P::Model;
  using Vec = typename P::Vec;
  using MState = Eigen::Matrix<double, kDim, 1>;
  using Held = std::array<DerivativeEstimate, kN>;
  using Meas = std::array<double, kN>;  ///< the measured q_i (the sensors' outputs)

  MultiClosedLoop(const P& plant, const std::array<Ref, kN>& refs,
                  const std::array<ControllerConfig, kN>& cfg)
      : plant_(plant),
        refs_(refs),
        ctrl_(make_ctrls(plant, cfg, std::make_integer_sequence<int, kN>{})) {}

  [[nodiscard]] const P& plant() const noexcept { return plant_; }
  [[nodiscard]] const Ref& reference(int i) const noexcept {
    return refs_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] const ObserverController<Model>& controller(int i) const noexcept {
    return ctrl_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] static int base(int i) noexcept { return i * kNx; }
  /// [actuator] u_max: every joint's torque within +-u_max (0: none).
  void set_saturation(double u_max) noexcept { u_max_ = u_max; }

  /// The ideal sensors' outputs: the true q_i.
  [[nodiscard]] static Meas ideal(const MState& x) noexcept {
    Meas y;
    for (int i = 0; i < kN; ++i) y[static_cast<std::size_t>(i)] = x[base(i) + kX1];
    return y;
  }

  /// The joints' controls at (t, X); each controller gets its own measurement y_i only.
  [[nodiscard]] std::array<ControlSignals, kN> control(double t, const MState& x, const Held& held,
                                                       const Meas& y) const noexcept {
    std::array<ControlSignals, kN> cs;
    for (int i = 0; i < kN; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const CtrlState c = x.template segment<kNCtrl>(base(i) + kNPlant);
      DerivativeEstimate est = held[k];
      if (ctrl_[k].config().derivatives == DerivativeSource::kOracle) est = oracle(t, x, i);
      cs[k] = ctrl_[k].evaluate(Measurement{t, y[k]}, refs_[k](t), c, est);
    }
    return cs;
  }
  [[nodiscard]] std::array<ControlSignals, kN> control(double t, const MState& x,
                                                       const Held& held) const noexcept {
    return control(t, x, held, ideal(x));
  }

  [[nodiscard]] MState rhs(double t, const MState& x, const Held& held) const noexcept {
    return evaluate(t, x, held).rate;
  }
  [[nodiscard]] MState rhs(double t, const MState& x, const Held& held,
                           const Meas& y) const noexcept {
    return evaluate(t, x, held, y).rate;
  }

  /// One evaluation of the controllers and the coupled plant: the logged per-joint samples and
  /// the state derivative. d_i is the effective disturbance q_i'' - f_i(x_i) - g_i u_i (what
  /// joint i's observer estimates: coupling, Coriolis, gravity, mismatch and tau_d), u_i the
  /// controller's command; with an input map the logged u is the torque applied and u_cmd the
  /// command.
  using Evaluation = LoopEvaluation<double, kN, MState>;
  [[nodiscard]] Evaluation evaluate(double t, const MState& x, const Held& held) const noexcept {
    return evaluate(t, x, held, ideal(x));
  }
  /// The same with the sensors' outputs y (the measured q: the controllers' and the input map's).
  [[nodiscard]] Evaluation evaluate(double t, const MState& x, const Held& held,
                                    const Meas& y) const noexcept {
    const std::array<ControlSignals, kN> cs = control(t, x, held, y);
    Vec q, qd, v, qm;
    split(x, q, qd);
    for (int i = 0; i < kN; ++i) {
      v[i] = cs[static_cast<std::size_t>(i)].u;
      qm[i] = y[static_cast<std::size_t>(i)];
    }
    Vec u = torque(x, qm, v);
    if (u_max_ > 0.0) u = u.cwiseMax(-u_max_).cwiseMin(u_max_);  // [actuator]
    const Vec qdd = plant_.accel(t, q, qd, u);                   // the coupled truth
    Evaluation e;
    for (int i = 0; i < kN; ++i) {
      const auto k = static_cast<std::size_t>(i);
      e.rate[base(i) + kX1] = qd[i];
      e.rate[base(i) + kX2] = qdd[i];
      e.rate.template segment<kNCtrl>(base(i) + kNPlant) = cs[k].rate;
      const Model& m = plant_.model(i);
      const double d = qdd[i] - m.f(t, q[i], qd[i]) - m.g(t, q[i]) * v[i];
      // u: the torque applied (after the input map and the saturation); u_cmd: the command.
      e.signals[k] =
          make_signals(t, q[i], qd[i], refs_[k](t), x.template segment<kNCtrl>(base(i) + kNPlant),
                       d, cs[k], u[i], v[i], qm[i]);
    }
    return e;
  }

 private:
  static void split(const MState& x, Vec& q, Vec& qd) noexcept {
    for (int i = 0; i < kN; ++i) {
      q[i] = x[base(i) + kX1];
      qd[i] = x[base(i) + kX2];
    }
  }
  /// The torques of the commands v: v itself, or the plant's input map at the measured q and
  /// the observers' x-hat2 (never the true q').
  [[nodiscard]] Vec torque(const MState& x, const Vec& q, const Vec& v) const noexcept {
    if constexpr (HasInputMap<P>) {
      Vec qhat_dot;
      for (int i = 0; i < kN; ++i) qhat_dot[i] = x[base(i) + kNPlant + kXh2];
      return plant_.input_map(q, qhat_dot, v);
    } else {
      (void)x;
      (void)q;
      return v;
    }
  }
  /// DIAGNOSTIC ("oracle" source): true q_i', and q_i'' at u = 0 with the other joints' u = 0.
  /// Its u coefficient is the nominal g_i; labelled in every output.
  [[nodiscard]] DerivativeEstimate oracle(double t, const MState& x, int i) const noexcept {
    Vec q, qd;
    split(x, q, qd);
    const Model& m = plant_.model(i);
    const Vec a0 = plant_.accel(t, q, qd, torque(x, q, Vec::Zero()));
    DerivativeEstimate e;
    e.x1_dot = qd[i];
    e.x1_ddot = a0[i];
    e.x1_ddot_per_u = m.g(t, q[i]);
    e.q_dot = e.x1_ddot - m.f(t, q[i], x[base(i) + kNPlant + kXh2]);
    return e;
  }
  template <int... I>
  static std::array<ObserverController<Model>, kN> make_ctrls(
      const P& p, const std::array<ControllerConfig, kN>& c, std::integer_sequence<int, I...>) {
    return {ObserverController<Model>(c[static_cast<std::size_t>(I)], p.model(I))...};
  }

  P plant_;
  std::array<Ref, kN> refs_;
  std::array<ObserverController<Model>, kN> ctrl_;
  double u_max_{0.0};
};

/// The N-joint system of the engine (continuous mode): per joint a held derivative source, the
/// backward differences or (simulation.derivatives = "levant") a Levant differentiator on the
/// joint's measured q_i, as the single-joint loop (closed_loop.hpp BasicContinuousSystem).
template <MultiPlant P, class Ref>
class MultiSystem {
 public:
  using Loop = MultiClosedLoop<P, Ref>;
  using Value = double;
  using StateVec = typename Loop::MState;
  static constexpr int kJoints = Loop::kN;
  using Evaluation = LoopEvaluation<double, kJoints, StateVec>;

  /// `m`: the sensor model of every joint (joint i + 1's noise seeded with m.seed + i); `lp`:
  /// the Levant parameters of every joint, used when the controllers' derivative source is
  /// DerivativeSource::kLevant.
  MultiSystem(const Loop& loop, double step, const MeasurementParams& m = {},
              const LevantParams& lp = {})
      : loop_(loop),
        bd_(static_cast<std::size_t>(kJoints), BackwardDifference(step)),
        sensed_(m.active()),
        levant_(loop.controller(0).config().derivatives == DerivativeSource::kLevant) {
    sensors_.reserve(static_cast<std::size_t>(kJoints));
    for (int i = 0; i < kJoints; ++i) sensors_.emplace_back(joint_measurement(m, i));
    if (levant_) lev_.assign(static_cast<std::size_t>(kJoints), LevantSource(lp, step));
  }

  /// Held over step k: each joint's measured q_i (its sensor's output when a [measurement]
  /// model is active) and its DO's own ∫p.
  void sample(long /*k*/, double t, const StateVec& x) {
    for (int i = 0; i < kJoints; ++i) {
      const auto j = static_cast<std::size_t>(i);
      const RefSample r = loop_.reference(i)(t);
      const double q = x[Loop::base(i) + kX1];
      y_[j] = sensed_ ? sensors_[j].sample(q) : q;
      const double p_int = x[Loop::base(i) + kNPlant + kPInt];
      held_[j] = levant_ ? lev_[j].push(y_[j], r.x1d, p_int) : bd_[j].push(y_[j], r.x2d, p_int);
    }
  }
  /// Without a sensor model the controllers see the stage values of q (as the single-joint loop).
  [[nodiscard]] Evaluation evaluate(double t, const StateVec& x) const noexcept {
    return sensed_ ? loop_.evaluate(t, x, held_, y_) : loop_.evaluate(t, x, held_);
  }
  [[nodiscard]] StateVec rate(double t, const StateVec& x) const noexcept {
    return sensed_ ? loop_.rhs(t, x, held_, y_) : loop_.rhs(t, x, held_);
  }
  [[nodiscard]] double g(int joint, double t, const StateVec& x) const noexcept {
    return loop_.plant().model(joint).g(t, x1(joint, x));
  }
  [[nodiscard]] static double x1(int joint, const StateVec& x) noexcept {
    return x[Loop::base(joint) + kX1];
  }
  template <class F>
  void for_each_checked(const Evaluation& ev, const StateVec& x, F&& f) const {
    for (int i = 0; i < kJoints; ++i) {
      for_each_checked_joint(i, ev.signals[static_cast<std::size_t>(i)], x.data() + Loop::base(i),
                             f);
    }
  }

 private:
  Loop loop_;
  std::vector<BackwardDifference> bd_;  // allocated once, at construction
  std::vector<LevantSource> lev_;       // one per joint with the Levant source, else empty
  std::vector<Sensor> sensors_;         // one per joint, allocated once
  bool sensed_{false};
  bool levant_{false};
  typename Loop::Held held_{};
  typename Loop::Meas y_{};
};

/// Result of a multi-joint run: one log per joint (the single-joint Signals), one status.
struct MultiSimResult {
  std::vector<std::vector<Signals>> logs;  ///< logs[i] is joint i+1
  SimStatus status;                        ///< signal names carry the joint suffix ("x1_2")
  double step{1e-3};
};

/// Drives the N-joint loop from x0 and stores every sample of every joint.
template <MultiPlant P, class Ref>
[[nodiscard]] MultiSimResult simulate_multi(const MultiClosedLoop<P, Ref>& loop,
                                            const typename MultiClosedLoop<P, Ref>::MState& x0,
                                            const SimSettings& set,
                                            const StopSource* stop = nullptr) {
  MultiSystem<P, Ref> sys(loop, set.step);
  constexpr int kN = MultiSystem<P, Ref>::kJoints;
  LogSink<kN> log(1, static_cast<std::size_t>(step_count(set) + 1));
  MultiSimResult res;
  res.step = set.step;
  res.status = drive(sys, x0, set, stop, log)[0];
  for (int i = 0; i < kN; ++i) res.logs.push_back(std::move(log.log(0, i)));
  return res;
}

}  // namespace fxsmc
