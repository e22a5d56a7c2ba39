/// @file
/// One configured run, composed once: the system the configuration describes (plant, reference,
/// controller mode; sim/closed_loop.hpp, sim/sampled.hpp, sim/multi_loop.hpp), driven by the
/// engine (sim/engine.hpp) into the sinks the caller wants. run(), run_multi(), run_summary() and
/// the Python plant adapter are this composition with different sinks, so every command agrees
/// to the bit on status, t_f, partial and every metric.
#pragma once

#include <Eigen/Core>
#include <type_traits>

#include "fxsmc/control/bounds.hpp"
#include "fxsmc/core/stop.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/metrics/metrics.hpp"
#include "fxsmc/metrics/run_result.hpp"
#include "fxsmc/sim/closed_loop.hpp"
#include "fxsmc/sim/engine.hpp"
#include "fxsmc/sim/sampled.hpp"

namespace fxsmc {

/// eq. (8) broken during a run: a ConfigError on plant.g naming t, x1 and the value (nothing is
/// returned, so nothing is written).
[[noreturn]] void throw_g_vanished(const RunConfig& cfg, const SimStatus& st);

/// A non-finite value in a run of cfg: when an expression of cfg produced it, st.signal gains
/// "after <key = text returned nan at ...>". `plant_cause`: what the run's copies of its
/// expression plant recorded (ExpressionPlant::first_non_finite), "" for other plants; when it
/// is "", the reference's expressions are evaluated again over the stage times of the bad step.
void name_non_finite_expression(const RunConfig& cfg, const std::string& plant_cause,
                                SimStatus& st);

/// name_non_finite_expression for a run of a built-in plant, from the copies that ran it: the
/// system's `plant` and its controller's `model` (each Expr copy keeps its own fault record).
/// Other plants (C++, Python) are left as they are.
template <class P, class M>
void name_non_finite_run(const RunConfig& cfg, const P& plant, const M& model, SimStatus& st) {
  if (st.reason != SimStatus::Reason::kNonFinite) return;
  if constexpr (std::is_same_v<P, ExpressionPlant>) {
    name_non_finite_expression(cfg, plant.first_non_finite({&model}), st);
  } else if constexpr (std::is_same_v<P, Manipulator>) {
    name_non_finite_expression(cfg, {}, st);
  }
}

/// Drives the single-joint system of cfg with `plant` (the reference from [reference], the mode
/// from simulation.controller_mode) into `sinks`. Returns the status, a non-finite value of a
/// built-in plant's run named in it (name_non_finite_run).
template <Plant P, class... Sinks>
SimStatus drive_config(const P& plant, const RunConfig& cfg, const StopSource* stop,
                       Sinks&... sinks) {
  const State x0 = initial_state(cfg);
  const auto go = [&](const auto& ref) -> SimStatus {
    using R = std::decay_t<decltype(ref)>;
    if (cfg.sim.mode == ControllerMode::kSampled) {
      SampledSystem<P, R> sys(plant, ref, cfg.controller, ctrl_part(x0), cfg.sim, cfg.extras);
      SimStatus st = drive(sys, Eigen::Vector2d(x0[kX1], x0[kX2]), cfg.sim, stop, sinks...)[0];
      name_non_finite_run(cfg, sys.plant(), sys.controller().model(), st);
      return st;
    }
    ContinuousSystem<P, R> sys(ClosedLoop<P, R>(plant, ref, cfg.controller), cfg.sim.step,
                               cfg.extras);
    SimStatus st = drive(sys, x0, cfg.sim, stop, sinks...)[0];
    name_non_finite_run(cfg, sys.loop().plant(), sys.loop().controller().model(), st);
    return st;
  };
  if (cfg.reference_kind == ReferenceKind::kExpression) {
    return go(make_expression_reference(cfg.expression_reference, cfg.sim.t0));
  }
  return go(cfg.reference);
}

/// The stored run of cfg with `plant` (any Plant: built-in, expression, C++ or Python).
template <Plant P>
[[nodiscard]] RunOutput run_with_plant(const P& plant, const RunConfig& cfg,
                                       const StopSource* stop = nullptr) {
  const auto n = static_cast<std::size_t>(step_count(cfg.sim) + 1);
  LogSink<1> log(1, n);
  MetricsSink<1> met(1, cfg.sim.step, cfg.metrics, true, n);
  RunOutput out;
  out.sim.step = cfg.sim.step;
  out.sim.status = drive_config(plant, cfg, stop, log, met);
  if (out.sim.status.reason == SimStatus::Reason::kGVanished) throw_g_vanished(cfg, out.sim.status);
  out.sim.log = std::move(log.log(0, 0));
  out.metrics = met.metrics(0, 0);
  out.bounds = compute_bounds(cfg.controller.method, cfg.controller.gains);
  return out;
}

/// Single-joint plants (plant.model = "manipulator" | "expression"). Throws ConfigError naming
/// plant.g, t, x1 and the value when g(t, x1) comes too close to 0 during the run (eq. 8).
[[nodiscard]] RunOutput run(const RunConfig& cfg, const StopSource* stop = nullptr);

/// Joints of the plant of cfg: 2 for plant.model = "two-link", the controlled joints of the
/// URDF for "urdf" (resolved when the configuration was read), else 1.
[[nodiscard]] int joint_count(const RunConfig& cfg) noexcept;

/// A multi-joint run (plant.model = "two-link" or "urdf"): one result per joint.
[[nodiscard]] MultiRunOutput run_multi(const RunConfig& cfg, const StopSource* stop = nullptr);

/// `fxsmc simulate`: the run of cfg (single joint) streamed into DIR: timeseries.csv as the run
/// goes (io/output.hpp CsvStreamSink, memory independent of the run's length), metrics.json and,
/// with cfg.output.mat, timeseries.mat, committed together. Returns the status, metrics and
/// bounds; sim.log stays empty. Throws Interrupted on a stop request and ConfigError when eq. (8)
/// fails; nothing is written then.
[[nodiscard]] RunOutput run_to_folder(const RunConfig& cfg, const std::string& dir,
                                      const StopSource* stop = nullptr);

/// The same run as run(cfg) / run_multi(cfg), streamed: status and metrics (per joint), nothing
/// stored. keep_spectrum = false drops the chattering hf_share (NaN).
[[nodiscard]] RunSummary run_summary(const RunConfig& cfg, bool keep_spectrum = true,
                                     const StopSource* stop = nullptr);

}  // namespace fxsmc
