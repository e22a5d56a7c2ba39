/// @file
/// What one configured run produces: the stored samples, the metrics and the bounds, for one
/// joint (RunOutput), several joints (MultiRunOutput), or the streamed summary a sweep keeps
/// (RunSummary). Built by the study layer (study/run.hpp), written by io/output.hpp.
#pragma once

#include <vector>

#include "fxsmc/control/bounds.hpp"
#include "fxsmc/metrics/metrics.hpp"
#include "fxsmc/sim/multi_loop.hpp"
#include "fxsmc/sim/simulator.hpp"

namespace fxsmc {

struct RunOutput {
  SimResult sim;
  Metrics metrics;
  Bounds bounds;
};

/// A multi-joint run (plant.model = "two-link" or "urdf"): one result per joint.
struct MultiRunOutput {
  MultiSimResult sim;
  std::vector<Metrics> metrics;         ///< per joint
  std::vector<Bounds> bounds;           ///< per joint (each joint's gains)
  std::vector<double> nominal_inertia;  ///< Jbar_i of the nominal model, kg m^2
  std::vector<double> nominal_damping;  ///< B_i of the nominal model, N m s/rad
};

/// What a sweep keeps of one run: the status and the metrics, streamed (no time series stored).
struct RunSummary {
  SimStatus status;
  Metrics metrics;              ///< joint 1 (the only joint of a single-joint plant)
  std::vector<Metrics> joints;  ///< every joint, joints[0] == metrics
};

}  // namespace fxsmc
