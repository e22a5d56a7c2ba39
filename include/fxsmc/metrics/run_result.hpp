/// @file
/// What one configured run produces: the stored samples, the metrics and the bounds, for one
/// joint (RunOutput), several joints (MultiRunOutput), or the streamed summary a sweep keeps
/// (RunSummary). Built by the study layer (study/run.hpp), written by io/output.hpp.
#pragma once

#include <string>
#include <vector>

#include "fxsmc/control/bounds.hpp"
#include "fxsmc/metrics/metrics.hpp"
#include "fxsmc/sim/multi_loop.hpp"
#include "fxsmc/sim/simulator.hpp"

namespace fxsmc {

/// What joint i's controller was given (the nominal model that ran), for the output echo
/// (metrics.json "nominal_model"): the manipulator form f_i = -(B_i / J_i) x2, g_i = 1 / J_i of
/// eq. (31) and, for the URDF vector models, the input map that turns v_i into torques.
struct NominalEcho {
  /// "two-link", "fixed", "diagonal" or "computed-torque" (plant.nominal of a URDF robot).
  std::string form;
  double J{1.0};  ///< J_i of the controller's model, kg m^2 (1: v_i = q_i'')
  double B{0.0};  ///< B_i of the controller's model, N m s/rad
  /// The vector models' input map: Bhat_i (the configured damping) and the mass scale of the
  /// nominal skeleton (plant.nominal_scale); unused by "two-link" and "fixed".
  double input_map_damping{0.0};
  double mass_scale{1.0};
};

/// What every run function returns (study/run.hpp run_configured): the status (ok, diverged,
/// g-failure, interrupted) with where it stopped, and per joint the metrics (under the one
/// partial-run rule of finish_run), the bounds, the nominal model that ran and, when asked, every
/// sample. RunOutput, MultiRunOutput and RunSummary are views of it for their callers.
struct RunOutcome {
  SimStatus status;
  double step{0.0};
  std::vector<Metrics> metrics;            ///< per joint
  std::vector<Bounds> bounds;              ///< per joint (each joint's gains)
  std::vector<NominalEcho> nominal;        ///< per joint of a multi-joint plant; else empty
  std::vector<std::vector<Signals>> logs;  ///< per joint, when the caller asked for samples
  [[nodiscard]] bool partial() const noexcept { return status.partial(); }
};

struct RunOutput {
  SimResult sim;
  Metrics metrics;
  Bounds bounds;
};

/// A multi-joint run (plant.model = "two-link" or "urdf"): one result per joint.
struct MultiRunOutput {
  MultiSimResult sim;
  std::vector<Metrics> metrics;      ///< per joint
  std::vector<Bounds> bounds;        ///< per joint (each joint's gains)
  std::vector<NominalEcho> nominal;  ///< per joint: the nominal model that ran
};

/// What a sweep keeps of one run: the status and the metrics, streamed (no time series stored).
struct RunSummary {
  SimStatus status;
  Metrics metrics;              ///< joint 1 (the only joint of a single-joint plant)
  std::vector<Metrics> joints;  ///< every joint, joints[0] == metrics
};

}  // namespace fxsmc
