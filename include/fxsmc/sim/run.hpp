/// @file
/// One configured run: build the paper's plant and reference from a RunConfig, simulate,
/// compute metrics and bounds.
#pragma once

#include "fxsmc/control/bounds.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/metrics/metrics.hpp"
#include "fxsmc/sim/multi_loop.hpp"
#include "fxsmc/sim/simulator.hpp"

namespace fxsmc {

struct RunOutput {
  SimResult sim;
  Metrics metrics;
  Bounds bounds;
};

/// Single-joint plants (plant.model = "manipulator" | "expression"). Throws ConfigError naming
/// plant.g, t, x1 and the value when g(t, x1) comes too close to 0 during the run (eq. 8;
/// nothing is returned, so nothing is written).
[[nodiscard]] RunOutput run(const RunConfig& cfg);

/// A multi-joint run (plant.model = "two-link"): one result per joint.
struct MultiRunOutput {
  MultiSimResult sim;
  std::vector<Metrics> metrics;         ///< per joint
  std::vector<Bounds> bounds;           ///< per joint (each joint's gains)
  std::vector<double> nominal_inertia;  ///< Jbar_i of the nominal model, kg m^2
};
[[nodiscard]] MultiRunOutput run_multi(const RunConfig& cfg);

/// True when cfg describes several joints (run_multi, not run).
[[nodiscard]] inline bool is_multi_joint(const RunConfig& cfg) noexcept {
  return cfg.plant_kind == PlantKind::kTwoLink;
}

/// The single-joint view of joint i of a multi-joint configuration (its gains, initial state),
/// as used for the per-joint output folders.
[[nodiscard]] RunConfig joint_config(const RunConfig& cfg, int i);
/// What a sweep keeps of one run: the status and the metrics, streamed (no time series stored).
struct RunSummary {
  SimStatus status;
  Metrics metrics;
};

/// The same run as run(cfg) through simulate_observe + MetricsAccumulator: the metrics equal
/// run(cfg).metrics. keep_spectrum = false drops the chattering hf_share (NaN) and stores nothing.
[[nodiscard]] RunSummary run_summary(const RunConfig& cfg, bool keep_spectrum = true);
/// Metrics of a finished run. A diverged run's metrics cover the samples before the bad one
/// and are marked partial (Metrics::partial, no convergence times).
[[nodiscard]] Metrics metrics_of(const SimResult& sim, const MetricsSettings& ms);

/// Metrics over the prefix t <= t_final of an existing run (Table 2 at several t_f).
[[nodiscard]] Metrics metrics_up_to(const SimResult& sim, double t_final,
                                    const MetricsSettings& ms);

}  // namespace fxsmc
