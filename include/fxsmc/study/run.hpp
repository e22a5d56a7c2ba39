/// @file
/// One configured run, composed once (study/system.hpp): the plant, reference and system the
/// configuration describes, driven by the engine (sim/engine.hpp) into the sinks the caller
/// wants. run(), run_multi(), run_summary(), run_to_folder() and run_with_plant() are views of
/// run_configured() with different sinks, so every command agrees to the bit on status, t_f,
/// partial and every metric. None of them throws on how a run ended: the status says it (ok,
/// diverged, g-failure, interrupted, with where it stopped) and the front ends (apps/, python/,
/// web/wasm) decide what to raise and which exit code to use.
#pragma once

#include <stdexcept>
#include <string>
#include <type_traits>

#include "fxsmc/control/bounds.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/core/stop.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/metrics/metrics.hpp"
#include "fxsmc/metrics/run_result.hpp"
#include "fxsmc/study/system.hpp"

namespace fxsmc {

/// eq. (8) broken during a run (status g-failure), as a violation of plant.g naming t, x1 and the
/// value: what the front ends print.
[[nodiscard]] Violation g_failure_violation(const RunConfig& cfg, const SimStatus& st);

/// The one sentence a front end prints for a run that stopped early: describe() for a diverged
/// or interrupted run, g_failure_violation()'s message for a g-failure.
[[nodiscard]] std::string stop_message(const RunConfig& cfg, const SimStatus& st);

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

/// The views of an outcome: one joint with its samples, several joints with theirs, the summary.
[[nodiscard]] RunOutput single_output(RunOutcome&& o);
[[nodiscard]] MultiRunOutput multi_output(RunOutcome&& o);
[[nodiscard]] RunSummary summary_of(RunOutcome&& o);

/// name_non_finite_run for a single-joint system (study/system.hpp): from its own copies of the
/// plant and of the controller's model.
template <class P, class R>
void name_non_finite_run(const RunConfig& cfg, const SampledSystem<P, R>& sys, SimStatus& st) {
  name_non_finite_run(cfg, sys.plant(), sys.controller().model(), st);
}
template <class P, class R, class Pow>
void name_non_finite_run(const RunConfig& cfg, const BasicContinuousSystem<P, R, double, Pow>& sys,
                         SimStatus& st) {
  name_non_finite_run(cfg, sys.loop().plant(), sys.loop().controller().model(), st);
}

/// The run of cfg: its plant built by visit_plant, its system by with_system / with_arm_system,
/// driven once into the sinks `req` asks for. Every run function below is this one.
[[nodiscard]] RunOutcome run_configured(const RunConfig& cfg, const RunRequest& req,
                                        const StopSource* stop = nullptr);

/// The single-joint run of cfg around `plant` with power policy Pow (core/power_group.hpp):
/// with_system, drive_into the sinks `req` asks for, a non-finite value named from the system's
/// own copies, the bounds.
template <class Pow, Plant P>
[[nodiscard]] RunOutcome run_plant_with(const P& plant, const RunConfig& cfg, const RunRequest& req,
                                        const StopSource* stop) {
  RunOutcome o;
  with_system<Pow>(plant, cfg, [&](auto& sys, const auto& x0) {
    drive_into(sys, x0, cfg, req, stop, o);
    name_non_finite_run(cfg, sys, o.status);
  });
  o.bounds = {compute_bounds(cfg.controller.method, cfg.controller.gains)};
  return o;
}

/// The single-run SIMD engine (req.engine = kSimd; src/study/onerun.cpp): run_plant_with the
/// packed powers of the widest instruction set this CPU has (simd_level(), capped as the batch
/// engine's), or NativePowers where the build has none (WebAssembly, non-x86).
[[nodiscard]] RunOutcome run_plant_simd(const Manipulator& plant, const RunConfig& cfg,
                                        const RunRequest& req, const StopSource* stop);
[[nodiscard]] RunOutcome run_plant_simd(const ExpressionPlant& plant, const RunConfig& cfg,
                                        const RunRequest& req, const StopSource* stop);
/// Why the single-run SIMD engine does not apply to cfg ("" when it does): it covers one joint
/// of a built-in plant in continuous mode.
[[nodiscard]] std::string onerun_mismatch(const RunConfig& cfg);
/// The engine a run of `engine` actually uses, as echoed (metrics.json "engine", the summary
/// line): "scalar", "simd (avx2)", or "scalar (simd: no SIMD instructions in this build)".
[[nodiscard]] std::string onerun_engine_note(EngineKind engine);

/// The single-joint run of cfg around `plant` (any Plant: built-in, expression, C++ or Python)
/// on the engine req.engine names. run_configured() runs the built-in single-joint plants
/// through it.
template <Plant P>
[[nodiscard]] RunOutcome run_plant(const P& plant, const RunConfig& cfg, const RunRequest& req,
                                   const StopSource* stop) {
  if constexpr (std::is_same_v<P, Manipulator> || std::is_same_v<P, ExpressionPlant>) {
    if (req.engine == EngineKind::kSimd) return run_plant_simd(plant, cfg, req, stop);
  } else {
    if (req.engine == EngineKind::kSimd) {
      throw std::invalid_argument(
          "engine simd: the single-run SIMD engine covers the built-in plants; a C++ or Python "
          "plant runs on engine scalar");
    }
  }
  return run_plant_with<NativePowers>(plant, cfg, req, stop);
}

/// The stored run of cfg with `plant` in place of the configuration's plant: the same system,
/// sinks and outcome as run().
template <Plant P>
[[nodiscard]] RunOutput run_with_plant(const P& plant, const RunConfig& cfg,
                                       const StopSource* stop = nullptr) {
  return single_output(run_plant(plant, cfg, {true, true, nullptr, nullptr}, stop));
}

/// Single-joint plants (plant.model = "manipulator" | "expression"): every sample, the metrics
/// and the bounds. A run that stopped early (status) keeps what it computed.
/// engine: kScalar (the reference) or kSimd (the single-run SIMD engine; onerun_mismatch()).
[[nodiscard]] RunOutput run(const RunConfig& cfg, const StopSource* stop = nullptr,
                            EngineKind engine = EngineKind::kScalar);

/// Joints of the plant of cfg: 2 for plant.model = "two-link", the controlled joints of the
/// URDF for "urdf" (resolved when the configuration was read), else 1.
[[nodiscard]] int joint_count(const RunConfig& cfg) noexcept;

/// A multi-joint run (plant.model = "two-link" or "urdf"): one result per joint.
[[nodiscard]] MultiRunOutput run_multi(const RunConfig& cfg, const StopSource* stop = nullptr);

/// `fxsmc simulate`: the run of cfg (single joint) streamed into DIR: timeseries.csv as the run
/// goes (io/output.hpp CsvStreamSink, memory independent of the run's length), metrics.json and,
/// with cfg.output.mat, timeseries.mat, committed together for every status but interrupted
/// (nothing is written then). Returns the status, metrics and bounds; sim.log stays empty.
[[nodiscard]] RunOutput run_to_folder(const RunConfig& cfg, const std::string& dir,
                                      const StopSource* stop = nullptr,
                                      EngineKind engine = EngineKind::kScalar);

/// The same run as run(cfg) / run_multi(cfg), streamed: status and metrics (per joint), nothing
/// stored. keep_spectrum = false drops the chattering hf_share (NaN).
[[nodiscard]] RunSummary run_summary(const RunConfig& cfg, bool keep_spectrum = true,
                                     const StopSource* stop = nullptr,
                                     EngineKind engine = EngineKind::kScalar);

}  // namespace fxsmc
