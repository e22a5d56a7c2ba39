// `fxsmc plot`: draws Figs 3-9 by running scripts/fxsmc_plot.py (matplotlib) with /usr/bin/python3.
#pragma once

#include <string>
#include <vector>

namespace fxsmc::cli {

struct PlotOptions {
  std::vector<std::string> dirs;  ///< run folders, or folders whose sub-folders are runs
  std::string out;                ///< figure folder; empty: DIR/figures (one DIR only)
  int dpi{100};
  std::string formats{"png,svg"};
  std::string only;  ///< comma-separated subset of fig3..fig9; empty: all
};

struct PlotResult {
  int rc{0};  ///< 0 drawn; kExitBadInput; kExitError (python/matplotlib missing, script failed)
  std::string message;  ///< why it failed and how to get the figures (empty when rc == 0)
};

/// The interpreter: $FXSMC_PYTHON, else /usr/bin/python3 (Debian's, with matplotlib).
std::string plot_python();
/// The script: $FXSMC_PLOT_SCRIPT, else the source tree's scripts/fxsmc_plot.py, else ./scripts/.
std::string find_plot_script();
/// Runs the script (posix_spawn, argument vector: no shell, no quoting). Never throws.
PlotResult run_plot(const PlotOptions& o);

}  // namespace fxsmc::cli
