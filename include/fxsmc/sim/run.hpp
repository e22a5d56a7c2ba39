/// @file
/// One configured run: build the paper's plant and reference from a RunConfig, simulate,
/// compute metrics and bounds.
#pragma once

#include "fxsmc/control/bounds.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/metrics/metrics.hpp"
#include "fxsmc/sim/simulator.hpp"

namespace fxsmc {

struct RunOutput {
  SimResult sim;
  Metrics metrics;
  Bounds bounds;
};

[[nodiscard]] RunOutput run(const RunConfig& cfg);

/// What a sweep keeps of one run: the status and the metrics, streamed (no time series stored).
struct RunSummary {
  SimStatus status;
  Metrics metrics;
};

/// The same run as run(cfg) through simulate_observe + MetricsAccumulator: the metrics equal
/// run(cfg).metrics. keep_spectrum = false drops the chattering hf_share (NaN) and stores nothing.
[[nodiscard]] RunSummary run_summary(const RunConfig& cfg, bool keep_spectrum = true);

/// Metrics over the prefix t <= t_final of an existing run (Table 2 at several t_f).
[[nodiscard]] Metrics metrics_up_to(const SimResult& sim, double t_final, const MetricsSettings& ms);

}  // namespace fxsmc
