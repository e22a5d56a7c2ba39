/// @file
/// Sampled-data simulation (simulation.controller_mode = "sampled"): the plant of eq. (8) is
/// integrated by RK4 (or Euler) with step h; every M = Ts/h steps the sensor samples x1, the
/// SampledController (the same object a real loop uses) computes u, and u is held over the next
/// Ts (zero-order hold) after the actuator's saturation. The controller never sees anything but
/// the sensor output. One sample per step h is logged: plant quantities at t, controller
/// quantities held from the last sample.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <type_traits>

#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/plant/manipulator.hpp"
#include "fxsmc/sim/simulator.hpp"

namespace fxsmc {

/// The designer's model of a plant's Model M evaluated in CV (a host check of the float
/// controller, study/float_check.hpp, for plants without a model in CV: expression, C++ and
/// Python plants): each of f, g, delta1, delta2, eta evaluated in double and rounded to CV. Not
/// what a firmware runs (it evaluates the translated expressions in float); the laws, the
/// derivative source and the implicit step around it are the CV ones.
template <class M, class CV>
class RoundedModel {
 public:
  explicit RoundedModel(const M& m) : m_(m) {}
  [[nodiscard]] CV f(double t, CV x1, CV x2) const noexcept {
    return static_cast<CV>(m_.f(t, static_cast<double>(x1), static_cast<double>(x2)));
  }
  [[nodiscard]] CV g(double t, CV x1) const noexcept {
    return static_cast<CV>(m_.g(t, static_cast<double>(x1)));
  }
  [[nodiscard]] CV delta1(double t, CV x1, CV x2) const noexcept {
    return static_cast<CV>(m_.delta1(t, static_cast<double>(x1), static_cast<double>(x2)));
  }
  [[nodiscard]] CV delta2(double t, CV x1, CV x2) const noexcept {
    return static_cast<CV>(m_.delta2(t, static_cast<double>(x1), static_cast<double>(x2)));
  }
  [[nodiscard]] CV eta() const noexcept { return static_cast<CV>(m_.eta()); }
  /// The double model it rounds.
  [[nodiscard]] const M& unrounded() const noexcept { return m_; }

 private:
  M m_;
};

/// The controller's model type of a sampled system whose plant has model M and value V, the
/// controller running in CV: M itself when CV = V (every run but the float check), the
/// manipulator's own float model (eq. 33, 36 in float: what the exported firmware runs), else
/// the RoundedModel adapter.
template <class M, class V, class CV>
struct ControllerModelFor {
  using type = RoundedModel<M, CV>;
};
template <class M, class V>
struct ControllerModelFor<M, V, V> {
  using type = M;
};
template <>
struct ControllerModelFor<BasicManipulatorModel<double>, double, float> {
  using type = BasicManipulatorModel<float>;
};

/// Ts / h as a whole number (validated by the config loader: |M h - Ts| <= 1e-9 Ts).
[[nodiscard]] inline long samples_per_period(const SimSettings& s) {
  return s.sample_time > 0.0 ? std::max(1L, std::lround(s.sample_time / s.step)) : 1L;
}

/// The deployable controller's configuration of a run: its laws, Ts = M h, the derivative
/// source's parameters, its initial state and the switching discretisation.
[[nodiscard]] inline SampledControllerConfig sampled_controller_config(const ControllerConfig& cc,
                                                                       const CtrlState& initial,
                                                                       const SimSettings& set,
                                                                       const LoopExtras& ex) {
  SampledControllerConfig scfg;
  scfg.controller = cc;
  scfg.sample_time = static_cast<double>(samples_per_period(set)) * set.step;
  scfg.levant = ex.levant;
  scfg.initial = initial;
  scfg.switching = set.switching;
  scfg.known_input = ex.known_input;
  return scfg;
}

/// The sampled-data system of the engine: the plant state (x1, x2) is integrated; the controller
/// is the deployable SampledController, updated in sample() every M steps. V = double: one run;
/// a batch: one run per lane, each lane with its own scalar Sensor (its own noise stream, Box-
/// Muller spare, quantum and delay line: the draws are the scalar run's), the controller and the
/// plant in lanes (BasicSampledController<Model, Ref, V>), u_max per lane.
/// CV: the controller's value type, V (the default) or, for one run (V = double), float: the
/// controller is then BasicSampledController<ControllerModelFor<Model, V, CV>, Ref, CV> (the
/// firmware's), the sensor's output is rounded to CV when it enters it and u converted back to V
/// at the hold; the plant, its integration, the sensor and its noise stream, the actuator, the
/// log and the metrics stay in V (study/float_check.hpp).
template <class P, class Ref, class V = double, class CV = V>
requires PlantFor<P, V> &&
    (std::is_same_v<CV, V> || (kScalar<V> && kScalar<CV>)) class BasicSampledSystem {
  using L = Lanes<V>;
  static constexpr auto kW = static_cast<std::size_t>(L::kWidth);
  static constexpr bool kSameValue = std::is_same_v<CV, V>;

 public:
  using Value = V;
  using ControllerValue = CV;
  using StateVec = VecOf<V, 2>;
  static constexpr int kJoints = 1;
  using Evaluation = LoopEvaluation<V, 1, StateVec>;
  using ControllerModel = typename ControllerModelFor<typename P::Model, V, CV>::type;
  using Controller = BasicSampledController<ControllerModel, Ref, CV>;

  /// The controller's model from the plant's: plant.model() itself, or its RoundedModel.
  BasicSampledSystem(const P& plant, const Ref& ref, const ControllerConfig& cc,
                     const CtrlState& initial, const SimSettings& set,
                     const LoopExtras& ex) requires kScalar<V> &&
      (kSameValue || std::is_same_v<ControllerModel, RoundedModel<typename P::Model, CV>>)
      : plant_(plant),
        ref_(ref),
        ctrl_(sampled_controller_config(cc, initial, set, ex), model_in_cv(plant.model()), ref),
        m_(samples_per_period(set)) {
    sensor_[0].emplace(ex.measurement);
    sat_.u_max = ex.actuator.u_max;
    hold_controller();
  }
  /// The controller's model given (CV != V: the manipulator's float model of the configuration).
  BasicSampledSystem(const P& plant, const ControllerModel& model, const Ref& ref,
                     const ControllerConfig& cc, const CtrlState& initial, const SimSettings& set,
                     const LoopExtras& ex) requires kScalar<V>
      : plant_(plant),
        ref_(ref),
        ctrl_(sampled_controller_config(cc, initial, set, ex), model, ref),
        m_(samples_per_period(set)) {
    sensor_[0].emplace(ex.measurement);
    sat_.u_max = ex.actuator.u_max;
    hold_controller();
  }
  /// A batch: lane w's controller runs cfg_of(w) (each checked; the shared fields alike,
  /// study/batch.cpp groups runs so), its sensor is a copy of sensor_of(w) and its actuator
  /// saturates at u_max_of(w); M = Ts / h steps per sample.
  template <class C, class Sn, class U>
  BasicSampledSystem(const P& plant, const Ref& ref, C&& cfg_of, Sn&& sensor_of, U&& u_max_of,
                     long m) requires(!kScalar<V>)
      : plant_(plant), ref_(ref), ctrl_(cfg_of, plant.model(), ref), m_(m) {
    for (std::size_t w = 0; w < kW; ++w) sensor_[w].emplace(sensor_of(static_cast<int>(w)));
    sat_.u_max = L::make(u_max_of);
  }

  /// Every M-th step: the sensor samples x1, the controller computes u, the actuator saturates
  /// it; u is held until the next sample (zero-order hold).
  void sample(long k, double t, const StateVec& x) {
    if (k % m_ != 0) return;
    if constexpr (!kSameValue) {
      y_ = sensor_[0]->sample(x[0]);
      // the float controller: y rounded to CV at its input, u back to V at the hold
      u_cmd_ = static_cast<V>(ctrl_.update(t, static_cast<CV>(y_)));
      hold_controller();
    } else {
      if constexpr (kScalar<V>) {
        y_ = sensor_[0]->sample(x[0]);
      } else {
        std::array<double, kW> x1;  // NOLINT(cppcoreguidelines-pro-type-member-init): stored
        L::store(x[0], x1.data());
        y_ = L::make([&](int w) {
          const auto wi = static_cast<std::size_t>(w);
          return sensor_[wi]->sample(x1[wi]);  // lane by lane: each lane's own stream
        });
      }
      u_cmd_ = ctrl_.update(t, y_);
    }
    u_ = sat_.apply(u_cmd_);
  }
  /// Plant quantities at t, controller quantities held from the last sample.
  [[nodiscard]] Evaluation evaluate(double t, const StateVec& x) const noexcept {
    const V x1 = x[0], x2 = x[1];
    return {{make_signals<V>(t, x1, x2, ref_(t), state_used_v().data(),
                             disturbance_seen(plant_, t, x1, x2, u_), last_v(), u_, u_cmd_, y_)},
            rate(t, x)};
  }
  [[nodiscard]] StateVec rate(double t, const StateVec& z) const noexcept {
    StateVec d;
    d[0] = z[1];
    d[1] = plant_.accel(t, z[0], z[1], u_);  // eq. (8), u held
    return d;
  }
  [[nodiscard]] V g(int /*joint*/, double t, const StateVec& x) const noexcept {
    return plant_.model().g(t, x[0]);
  }
  [[nodiscard]] static V x1(int /*joint*/, const StateVec& x) noexcept { return x[0]; }
  /// The run's copies of the plant and of the controller (which holds its own model).
  [[nodiscard]] const P& plant() const noexcept { return plant_; }
  [[nodiscard]] const Controller& controller() const noexcept { return ctrl_; }
  /// The plant state and the controller's state after its latest update.
  template <class F>
  [[gnu::always_inline]] void for_each_checked(const Evaluation& ev, const StateVec& x,
                                               F&& f) const {
    std::array<V, kNx> full;  // NOLINT(cppcoreguidelines-pro-type-member-init): written in full
    full[0] = x[0];
    full[1] = x[1];
    for (int i = 0; i < kNCtrl; ++i) {
      full[static_cast<std::size_t>(kNPlant) + static_cast<std::size_t>(i)] = state_v()[i];
    }
    for_each_checked_joint(0, ev.signals[0], full.data(), f);
  }

 private:
  /// The controller's quantities in V (CV != V: copies converted at each sample).
  struct Held {
    BasicCtrlState<V> used{zero_vec<V, kNCtrl>()}, next{zero_vec<V, kNCtrl>()};
    BasicControlSignals<V> last{};
  };
  struct NoHeld {};

  template <class M>
  [[nodiscard]] static decltype(auto) model_in_cv(const M& m) {
    if constexpr (kSameValue) {
      return (m);
    } else {
      return ControllerModel(m);
    }
  }
  void hold_controller() noexcept {
    if constexpr (!kSameValue) {
      held_.used = ctrl_.state_used().template cast<V>();
      held_.next = ctrl_.state().template cast<V>();
      held_.last = ctrl_.last().template as<V>();
    }
  }
  [[nodiscard]] const BasicCtrlState<V>& state_used_v() const noexcept {
    if constexpr (kSameValue) {
      return ctrl_.state_used();
    } else {
      return held_.used;
    }
  }
  [[nodiscard]] const BasicCtrlState<V>& state_v() const noexcept {
    if constexpr (kSameValue) {
      return ctrl_.state();
    } else {
      return held_.next;
    }
  }
  [[nodiscard]] const BasicControlSignals<V>& last_v() const noexcept {
    if constexpr (kSameValue) {
      return ctrl_.last();
    } else {
      return held_.last;
    }
  }

  P plant_;
  Ref ref_;
  Controller ctrl_;
  [[no_unique_address]] std::conditional_t<kSameValue, NoHeld, Held> held_{};
  std::array<std::optional<Sensor>, kW> sensor_;
  BasicSaturation<V> sat_{};
  long m_;
  V u_cmd_ = V(0.0), u_ = V(0.0), y_ = V(0.0);
};

/// The sampled-data system of one run.
template <Plant P, class Ref>
using SampledSystem = BasicSampledSystem<P, Ref, double>;

/// The sampled-data loop from x0 (plant part and the controller's initial state), stored.
template <Plant P, class Ref>
[[nodiscard]] SimResult simulate_sampled(const P& plant, const Ref& ref, const ControllerConfig& cc,
                                         const State& x0, const SimSettings& set,
                                         const LoopExtras& ex, const StopSource* stop = nullptr) {
  SampledSystem<P, Ref> sys(plant, ref, cc, ctrl_part(x0), set, ex);
  return simulate_system(sys, Eigen::Vector2d(x0[kX1], x0[kX2]), set, stop);
}

}  // namespace fxsmc
