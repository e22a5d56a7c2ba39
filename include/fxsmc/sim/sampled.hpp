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

#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/sim/simulator.hpp"

namespace fxsmc {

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
template <class P, class Ref, class V = double>
requires PlantFor<P, V>
class BasicSampledSystem {
  using L = Lanes<V>;
  static constexpr auto kW = static_cast<std::size_t>(L::kWidth);

 public:
  using Value = V;
  using StateVec = VecOf<V, 2>;
  static constexpr int kJoints = 1;
  using Evaluation = LoopEvaluation<V, 1, StateVec>;
  using Controller = BasicSampledController<typename P::Model, Ref, V>;

  BasicSampledSystem(const P& plant, const Ref& ref, const ControllerConfig& cc,
                     const CtrlState& initial, const SimSettings& set,
                     const LoopExtras& ex) requires kScalar<V>
      : plant_(plant),
        ref_(ref),
        ctrl_(sampled_controller_config(cc, initial, set, ex), plant.model(), ref),
        m_(samples_per_period(set)) {
    sensor_[0].emplace(ex.measurement);
    sat_.u_max = ex.actuator.u_max;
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
    if constexpr (kScalar<V>) {
      y_ = sensor_[0]->sample(x[0]);
    } else {
      std::array<double, kW> x1;  // NOLINT(cppcoreguidelines-pro-type-member-init): stored in full
      L::store(x[0], x1.data());
      y_ = L::make([&](int w) {
        const auto wi = static_cast<std::size_t>(w);
        return sensor_[wi]->sample(x1[wi]);  // lane by lane: each lane's own stream
      });
    }
    u_cmd_ = ctrl_.update(t, y_);
    u_ = sat_.apply(u_cmd_);
  }
  /// Plant quantities at t, controller quantities held from the last sample.
  [[nodiscard]] Evaluation evaluate(double t, const StateVec& x) const noexcept {
    const V x1 = x[0], x2 = x[1];
    return {
        {make_signals<V>(t, x1, x2, ref_(t), ctrl_.state_used().data(),
                         disturbance_seen(plant_, t, x1, x2, u_), ctrl_.last(), u_, u_cmd_, y_)},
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
      full[static_cast<std::size_t>(kNPlant) + static_cast<std::size_t>(i)] = ctrl_.state()[i];
    }
    for_each_checked_joint(0, ev.signals[0], full.data(), f);
  }

 private:
  P plant_;
  Ref ref_;
  Controller ctrl_;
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
