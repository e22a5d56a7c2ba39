/// @file
/// links.csv of a URDF run (plant.model = "urdf"; docs/robots.md, "A robot you can see"): where
/// each link's frame was over time, for `fxsmc plot`'s motion figure and GIF. Forward kinematics
/// of the run's own (true) robot, from the simulated joint angles q of the stored samples, after
/// the run (the inner loop is not touched), at the rows of timeseries.csv.
#pragma once

#include <string>
#include <vector>

#include "fxsmc/io/config.hpp"
#include "fxsmc/metrics/run_result.hpp"

namespace fxsmc {

/// links.csv and the chain it draws.
struct LinksFile {
  /// Header `t,<link>_x,<link>_y,<link>_z,...` (m, world frame; links in UrdfRobot::link_names()
  /// order, a link after its parent), then one row per row of timeseries.csv (every
  /// output.every-th sample; a stopped run's rows up to the stop).
  std::string csv;
  std::vector<std::string> names;  ///< the links, in column order
  std::vector<int> parents;        ///< each link's parent in `names` (-1: fixed to the world)
};

/// The links file of the URDF run `out` of cfg (cfg.plant_kind == PlantKind::kUrdf).
[[nodiscard]] LinksFile links_file(const RunConfig& cfg, const MultiRunOutput& out);

}  // namespace fxsmc
