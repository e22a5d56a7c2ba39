/// @file
/// Sampled-data simulation of a multi-joint plant (simulation.controller_mode = "sampled", issue
/// 17): the coupled plant q'' = accel(t, q, q', tau) is integrated by the engine's RK4 (or Euler)
/// with step h; every M = Ts/h steps each joint's sensor samples q_i, each joint's deployable
/// SampledController (control/sampled_controller.hpp, the object a real drive runs) computes its
/// command v_i from that measurement alone, the commands become torques (the plant's input map at
/// the measured q and the controllers' own x-hat2, or tau = v) and the actuator saturates them;
/// tau is held over the next Ts (zero-order hold). As sim/sampled.hpp for one joint: one sample per
/// step h is logged, plant quantities at t, controller quantities held from the last sample.
#pragma once

#include <algorithm>
#include <array>
#include <optional>
#include <vector>

#include "fxsmc/sim/multi_loop.hpp"
#include "fxsmc/sim/sampled.hpp"

namespace fxsmc {

template <MultiPlant P, class Ref>
class MultiSampledSystem {
 public:
  static constexpr int kJoints = P::kJoints;
  using Value = double;
  using StateVec = Eigen::Matrix<double, 2 * kJoints, 1>;  ///< [q_1..q_N, q'_1..q'_N]
  using Evaluation = LoopEvaluation<double, kJoints, StateVec>;
  using Vec = typename P::Vec;
  using Model = typename P::Model;
  using Controller = SampledController<Model, Ref>;

  /// `initial[i]`: joint i's controller state c(0); `m`: every joint's sensor model (joint i + 1's
  /// noise seeded with m.seed + i).
  MultiSampledSystem(const P& plant, const std::array<Ref, kJoints>& refs,
                     const std::array<ControllerConfig, kJoints>& cc,
                     const std::array<CtrlState, kJoints>& initial, const SimSettings& set,
                     const LoopExtras& ex)
      : plant_(plant), refs_(refs), actuator_(ex.actuator), m_(samples_per_period(set)) {
    ctrl_.reserve(static_cast<std::size_t>(kJoints));
    sensors_.reserve(static_cast<std::size_t>(kJoints));
    for (int i = 0; i < kJoints; ++i) {
      const auto j = static_cast<std::size_t>(i);
      ctrl_.emplace_back(sampled_controller_config(cc[j], initial[j], set, ex), plant_.model(i),
                         refs_[j]);
      sensors_.emplace_back(joint_measurement(ex.measurement, i));
    }
  }

  /// Every M-th step: each sensor samples its q_i, each controller computes its v_i, the
  /// commands become torques (input map at the measured q and the controllers' x-hat2), the
  /// actuator saturates them; tau is held until the next sample.
  void sample(long k, double t, const StateVec& x) {
    if (k % m_ != 0) return;
    Vec y, qhat_dot;
    for (int i = 0; i < kJoints; ++i) {
      const auto j = static_cast<std::size_t>(i);
      y[i] = sensors_[j].sample(x[i]);
      y_[j] = y[i];
      v_[i] = ctrl_[j].update(t, y[i]);
      qhat_dot[i] = ctrl_[j].state()[kXh2];
    }
    if constexpr (HasInputMap<P>) {
      tau_cmd_ = plant_.input_map(y, qhat_dot, v_);
    } else {
      tau_cmd_ = v_;
    }
    for (int i = 0; i < kJoints; ++i) tau_[i] = actuator_.apply(tau_cmd_[i]);
  }
  /// Plant quantities at t, controller quantities held from the last sample.
  [[nodiscard]] Evaluation evaluate(double t, const StateVec& x) const noexcept {
    Evaluation e;
    e.rate = rate(t, x);
    for (int i = 0; i < kJoints; ++i) {
      const auto j = static_cast<std::size_t>(i);
      const double q = x[i], qd = x[kJoints + i];
      const Model& m = plant_.model(i);
      // d_i: what joint i's observers estimate (coupling, mismatch, tau_d), as the continuous loop
      const double d = e.rate[kJoints + i] - m.f(t, q, qd) - m.g(t, q) * v_[i];
      e.signals[j] = make_signals(t, q, qd, refs_[j](t), ctrl_[j].state_used(), d, ctrl_[j].last(),
                                  tau_[i], v_[i], y_[j]);
    }
    return e;
  }
  [[nodiscard]] StateVec rate(double t, const StateVec& z) const noexcept {
    Vec q, qd;
    for (int i = 0; i < kJoints; ++i) {
      q[i] = z[i];
      qd[i] = z[kJoints + i];
    }
    const Vec qdd = plant_.accel(t, q, qd, tau_);  // the coupled truth, tau held
    StateVec r;
    for (int i = 0; i < kJoints; ++i) {  // element by element: GCC 12's false -Warray-bounds
      r[i] = qd[i];                      // on Eigen's packet copy for N = 1
      r[kJoints + i] = qdd[i];
    }
    return r;
  }
  [[nodiscard]] double g(int joint, double t, const StateVec& x) const noexcept {
    return plant_.model(joint).g(t, x[joint]);
  }
  [[nodiscard]] static double x1(int joint, const StateVec& x) noexcept { return x[joint]; }
  /// Each joint's plant state and its controller's state after its latest update.
  template <class F>
  void for_each_checked(const Evaluation& ev, const StateVec& x, F&& f) const {
    for (int i = 0; i < kJoints; ++i) {
      const auto j = static_cast<std::size_t>(i);
      std::array<double, kNx> full{};
      full[kX1] = x[i];
      full[kX2] = x[kJoints + i];
      const CtrlState& c = ctrl_[j].state();
      std::copy(c.data(), c.data() + kNCtrl, full.begin() + kNPlant);
      for_each_checked_joint(i, ev.signals[j], full.data(), f);
    }
  }

 private:
  P plant_;
  std::array<Ref, kJoints> refs_;
  std::vector<Controller> ctrl_;  // allocated once, at construction
  std::vector<Sensor> sensors_;
  ActuatorParams actuator_;
  long m_;
  Vec v_{Vec::Zero()}, tau_cmd_{Vec::Zero()}, tau_{Vec::Zero()};
  std::array<double, kJoints> y_{};
};

}  // namespace fxsmc
