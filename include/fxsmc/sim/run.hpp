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

/// Metrics of a finished run. A diverged run's metrics cover the samples before the bad one
/// and are marked partial (Metrics::partial, no convergence times).
[[nodiscard]] Metrics metrics_of(const SimResult& sim, const MetricsSettings& ms);

/// Metrics over the prefix t <= t_final of an existing run (Table 2 at several t_f).
[[nodiscard]] Metrics metrics_up_to(const SimResult& sim, double t_final, const MetricsSettings& ms);

}  // namespace fxsmc
