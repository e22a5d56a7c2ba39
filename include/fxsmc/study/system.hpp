/// @file
/// The one builder of a configured run (issue 27). A configuration becomes a plant here
/// (visit_plant: one exhaustive switch over plant.model, no fallback), a system here
/// (with_system for one joint, with_arm_system for an arm: reference, controller mode, sensors,
/// actuator), and is driven once into the sinks its caller asked for (RunSinks, drive_into).
/// run_configured() (study/run.hpp) composes the three for every built-in plant; run_with_plant()
/// does the same for a user's C++ or Python plant. Every command, binding and the browser reach the
/// engine through these, so they agree to the bit on status, t_f, partial and every metric.
#pragma once

#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "fxsmc/core/stop.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/metrics/metrics.hpp"
#include "fxsmc/metrics/run_result.hpp"
#include "fxsmc/sim/closed_loop.hpp"
#include "fxsmc/sim/engine.hpp"
#include "fxsmc/sim/multi_loop.hpp"
#include "fxsmc/sim/multi_sampled.hpp"
#include "fxsmc/sim/sampled.hpp"
#include "fxsmc/study/batch.hpp"
#include "fxsmc/study/watch.hpp"

namespace fxsmc {

/// The two-link arm of cfg; c1 of each joint enters that joint's delta2 (eq. 36).
[[nodiscard]] TwoLinkArm two_link_arm(const RunConfig& cfg);

/// The plant of cfg, built here and nowhere else: f(plant) with the Manipulator (eq. 31-36), the
/// ExpressionPlant or the TwoLinkArm of cfg; plant.model = "urdf" calls urdf() instead (the URDF
/// arm's type depends on its joint count; study/run_urdf.cpp builds it). The switch has no default:
/// a PlantKind without a case here does not compile (-Werror=switch).
template <class F, class U>
decltype(auto) visit_plant(const RunConfig& cfg, F&& f, U&& urdf) {
  switch (cfg.plant_kind) {
    case PlantKind::kManipulator:
      return f(Manipulator(cfg.plant, cfg.controller.gains.c[0]));
    case PlantKind::kExpression:
      return f(make_expression_plant(cfg.expression_plant, expression_probe(cfg)));
    case PlantKind::kTwoLink:
      return f(two_link_arm(cfg));
    case PlantKind::kUrdf:
      return urdf();
  }
  throw std::logic_error("visit_plant: plant.model out of range");
}

/// The sinks a run feeds, each optional (nullptr: not wanted). One RunSinks type per joint count
/// serves every run function, so drive() is instantiated once per system type. csv and mat are
/// single-joint sinks (N == 1).
template <int N>
struct RunSinks {
  LogSink<N>* log{nullptr};
  MetricsSink<N>* metrics{nullptr};
  CsvStreamSink* csv{nullptr};
  MatColumnsSink* mat{nullptr};
  WatchSink<N>* watch{nullptr};  ///< the run's own bounds after the transient (study/watch.hpp)

  void add(int lane, const std::array<Signals, N>& s, bool good) {
    if (log != nullptr) log->add(lane, s, good);
    if (metrics != nullptr) metrics->add(lane, s, good);
    if (watch != nullptr) watch->add(lane, s, good);
    if constexpr (N == 1) {
      if (csv != nullptr) csv->add(lane, s, good);
      if (mat != nullptr) mat->add(lane, s, good);
    }
  }
  void end(int lane, const SimStatus& st) {
    if (log != nullptr) log->end(lane, st);
    if (metrics != nullptr) metrics->end(lane, st);
    if constexpr (N == 1) {
      if (csv != nullptr) csv->end(lane, st);
      if (mat != nullptr) mat->end(lane, st);
    }
  }
};

/// What a caller wants kept of a run.
struct RunRequest {
  bool log{false};               ///< every sample of every joint (RunOutcome::logs)
  bool keep_spectrum{true};      ///< false: the chattering hf_share is NaN (nothing stored)
  CsvStreamSink* csv{nullptr};   ///< single joint: timeseries.csv streamed (fxsmc simulate)
  MatColumnsSink* mat{nullptr};  ///< single joint: timeseries.mat columns
  /// The engine of the run: kScalar (the reference) or kSimd, the single-run SIMD engine (one
  /// joint, continuous mode: study/onerun.hpp; the laws' powers packed in lanes).
  EngineKind engine{EngineKind::kScalar};
};

/// Drives `sys` from x0 into the sinks `req` asks for; fills out.status, out.metrics and, when
/// asked, out.logs (one entry per joint).
template <class Sys>
void drive_into(Sys& sys, const typename Sys::StateVec& x0, const RunConfig& cfg,
                const RunRequest& req, const StopSource* stop, RunOutcome& out) {
  constexpr int kN = Sys::kJoints;
  const auto n = static_cast<std::size_t>(step_count(cfg.sim) + 1);
  LogSink<kN> log(1, req.log ? n : 0);
  MetricsSink<kN> met(1, cfg.sim.step, cfg.metrics, req.keep_spectrum, req.keep_spectrum ? n : 0);
  WatchSink<kN> watch(cfg);
  RunSinks<kN> sinks{req.log ? &log : nullptr, &met, nullptr, nullptr, &watch};
  if constexpr (kN == 1) {
    sinks.csv = req.csv;
    sinks.mat = req.mat;
  }
  out.step = cfg.sim.step;
  out.status = drive(sys, x0, cfg.sim, stop, sinks)[0];
  out.status.warnings = feasibility_warnings(cfg);  // no quiet "ok" (issue 30)
  watch.report(out.status);
  out.metrics.clear();
  out.logs.clear();
  for (int i = 0; i < kN; ++i) {
    out.metrics.push_back(met.metrics(0, i));
    if (req.log) out.logs.push_back(std::move(log.log(0, i)));
  }
}

/// The single-joint system of cfg around `plant` (any Plant: built-in, expression, C++ or
/// Python): the reference of [reference], the mode of simulation.controller_mode, [measurement]
/// and [actuator]; f(sys, x0) drives it. Pow: the power policy of the continuous system's laws
/// (core/power_group.hpp; the sampled system always takes NativePowers). CV: the controller's
/// value type, double (every run) or float (study/float_check.hpp: the sampled system with the
/// float controller in the loop, sim/sampled.hpp; the manipulator's model in float as the
/// exported firmware builds it, other plants' through RoundedModel; the sinusoid's trigonometry
/// in CV, SinusoidReferenceIn: the logged x1d of that loop is the float controller's, within
/// 1e-7 of the double one; sampled mode only).
template <class Pow = NativePowers, class CV = double, Plant P, class F>
void with_system(const P& plant, const RunConfig& cfg, F&& f) {
  const State x0 = initial_state(cfg);
  const auto go = [&](const auto& ref) {
    using R = std::decay_t<decltype(ref)>;
    if constexpr (!std::is_same_v<CV, double>) {
      if (cfg.sim.mode != ControllerMode::kSampled) {
        throw std::invalid_argument(
            "with_system: a float controller runs in simulation.controller_mode = \"sampled\"");
      }
      using Sys = BasicSampledSystem<P, R, double, CV>;
      if constexpr (std::is_same_v<P, Manipulator>) {
        const typename Sys::ControllerModel model(cfg.plant, cfg.controller.gains.c[0]);
        Sys sys(plant, model, ref, cfg.controller, ctrl_part(x0), cfg.sim, cfg.extras);
        f(sys, Eigen::Vector2d(x0[kX1], x0[kX2]));
      } else {
        Sys sys(plant, ref, cfg.controller, ctrl_part(x0), cfg.sim, cfg.extras);
        f(sys, Eigen::Vector2d(x0[kX1], x0[kX2]));
      }
    } else {
      if (cfg.sim.mode == ControllerMode::kSampled) {
        SampledSystem<P, R> sys(plant, ref, cfg.controller, ctrl_part(x0), cfg.sim, cfg.extras);
        f(sys, Eigen::Vector2d(x0[kX1], x0[kX2]));
        return;
      }
      BasicContinuousSystem<P, R, double, Pow> sys(
          BasicClosedLoop<P, R, double, Pow>(plant, ref, cfg.controller), cfg.sim.step, cfg.extras);
      f(sys, x0);
    }
  };
  switch (cfg.reference_kind) {
    case ReferenceKind::kExpression:
      go(make_expression_reference(cfg.expression_reference, cfg.sim.t0));
      return;
    case ReferenceKind::kPaper:
      if constexpr (std::is_same_v<CV, double>) {
        go(cfg.reference);
      } else {
        go(SinusoidReferenceIn<CV>{cfg.reference});  // its trigonometry in CV, as exported
      }
      return;
  }
  throw std::logic_error("with_system: reference.model out of range");
}

/// The multi-joint system of `arm` (plant.model = "two-link" and "urdf"): joint i's reference
/// refs[i], controller cc[i] and initial state x0[i] (the single-joint layout of eq. 34), in the
/// mode of simulation.controller_mode. Continuous: sim/multi_loop.hpp with a sensor and a
/// derivative source per joint and the actuator's saturation; sampled: sim/multi_sampled.hpp.
/// f(sys, x0) drives it.
template <MultiPlant Arm, class F>
void with_arm_system(const Arm& arm, const std::array<SinusoidReference, Arm::kJoints>& refs,
                     const std::array<ControllerConfig, Arm::kJoints>& cc,
                     const std::array<State, Arm::kJoints>& x0, const RunConfig& cfg, F&& f) {
  constexpr int kN = Arm::kJoints;
  if (cfg.sim.mode == ControllerMode::kSampled) {
    using SSys = MultiSampledSystem<Arm, SinusoidReference>;
    std::array<CtrlState, kN> c0;
    typename SSys::StateVec z0;
    for (int i = 0; i < kN; ++i) {
      const State& xi = x0[static_cast<std::size_t>(i)];
      c0[static_cast<std::size_t>(i)] = ctrl_part(xi);
      z0[i] = xi[kX1];
      z0[kN + i] = xi[kX2];
    }
    SSys sys(arm, refs, cc, c0, cfg.sim, cfg.extras);
    f(sys, z0);
    return;
  }
  using Sys = MultiSystem<Arm, SinusoidReference>;
  using Loop = typename Sys::Loop;
  Loop loop(arm, refs, cc);
  loop.set_saturation(cfg.extras.actuator.u_max);
  Sys sys(loop, cfg.sim.step, cfg.extras.measurement, cfg.extras.levant);
  typename Loop::MState x;
  for (int i = 0; i < kN; ++i) {
    x.template segment<kNx>(Loop::base(i)) = x0[static_cast<std::size_t>(i)];
  }
  f(sys, x);
}

}  // namespace fxsmc
