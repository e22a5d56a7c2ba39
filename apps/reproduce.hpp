// The `reproduce` and `bounds` commands' formatting (kept out of main for testability).
#pragma once

#include <string>
#include <vector>

#include "fxsmc/control/bounds.hpp"
#include "fxsmc/io/config.hpp"

namespace fxsmc::cli {

struct ReproduceOptions {
  std::string out;
  double t_final{10.0};
  std::vector<double> extra_tf{1.0, 2.0, 5.0};
  std::string config_dir;
  std::vector<std::string> sets;
  bool mat{true};      ///< write */timeseries.mat (MATLAB) besides the CSV
  bool figures{true};  ///< draw figures/fig3..fig9 (matplotlib); report.md is always written
  bool force{false};   ///< --force: write into a non-empty folder without the fxsmc marker
};

int cmd_reproduce(const ReproduceOptions& o);
std::string format_bounds(const RunConfig& cfg, const Bounds& b);
/// `hint` (--configs) when given, else data_file("configs/paper") (data_dir.hpp: the copy beside
/// the executable, never ./configs/paper).
std::string find_paper_configs(const std::string& hint);

}  // namespace fxsmc::cli
