#include "fxsmc/io/links.hpp"

#include <fmt/format.h>

#include <iterator>

#include "fxsmc/plant/urdf_robot.hpp"

namespace fxsmc {

LinksFile links_file(const RunConfig& cfg, const MultiRunOutput& out) {
  // The run's true robot (mass_scale 1; masses do not move frames), from the file the run parsed
  // (UrdfRobot caches it: no second parse).
  const UrdfRobot robot = UrdfRobot::load(urdf_robot_spec(cfg));
  LinksFile f;
  f.names = robot.link_names();
  f.parents = robot.link_parents();
  f.csv.push_back('t');  // (not = "t": GCC 12 -Wrestrict false positive)
  for (const std::string& l : f.names) f.csv += fmt::format(",{0}_x,{0}_y,{0}_z", l);
  f.csv += '\n';
  const std::size_t nj = out.sim.logs.size();
  const std::size_t n = nj == 0 ? 0 : out.sim.logs[0].size();
  std::vector<double> q(nj);
  std::vector<double> xyz(3 * f.names.size());
  // The rows of timeseries.csv (io/output.cpp multi_csv): samples 0, every, 2 every, ...
  for (std::size_t k = 0; k < n; k += static_cast<std::size_t>(cfg.output.decimation)) {
    for (std::size_t j = 0; j < nj; ++j) q[j] = out.sim.logs[j][k].x1;
    robot.link_positions(q.data(), xyz.data());
    fmt::format_to(std::back_inserter(f.csv), "{}", out.sim.logs[0][k].t);
    for (const double v : xyz) fmt::format_to(std::back_inserter(f.csv), ",{}", v);
    f.csv += '\n';
  }
  return f;
}

}  // namespace fxsmc
