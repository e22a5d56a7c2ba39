// `fxsmc plot`: draws Figs 3-9 by running scripts/fxsmc_plot.py (matplotlib); run_script() is the
// one way every command starts a plotting script (fxsmc_plot.py, plot_settle.py).
#pragma once

#include <string>
#include <vector>

namespace fxsmc::cli {

struct PlotOptions {
  std::vector<std::string> dirs;  ///< run folders, or folders whose sub-folders are runs
  std::string out;                ///< figure folder; empty: DIR/figures (one DIR only)
  int dpi{100};
  std::string formats{"png,svg"};
  std::string only;   ///< comma-separated subset of fig3..fig9; empty: all
  bool force{false};  ///< `fxsmc plot --force`: replace the files of a non-empty figure folder
};

struct PlotResult {
  int rc{0};  ///< 0 drawn; kExitBadInput; kExitError (python/matplotlib missing, script failed)
  std::string message;  ///< why it failed and how to get the figures (empty when rc == 0)
};

/// The interpreter: $FXSMC_PYTHON if set (a path, or a name looked up on PATH), else the
/// compile-time FXSMC_DEFAULT_PYTHON (CMake cache variable) when it is executable, else python3
/// on PATH.
std::string plot_python();

struct ScriptResult {
  bool started{false};  ///< the interpreter ran and exited normally
  int status{-1};       ///< its exit status (when started)
  std::string python;   ///< the interpreter used
  std::string error;    ///< why it did not start or did not exit normally (empty otherwise)
  std::string err;      ///< its stderr, when run_script was asked to capture it
};
/// Runs plot_python() SCRIPT ARGS... (posix_spawn, argument vector: no shell, no quoting) and
/// waits for it; a `script` that is not a file is an error before anything starts. Never throws.
/// capture_err: its stderr goes to a temporary file and comes back in ScriptResult::err.
ScriptResult run_script(const std::string& script, const std::vector<std::string>& args,
                        bool capture_err = false);
/// The script: $FXSMC_PLOT_SCRIPT when set (a file to use instead), else
/// data_file("scripts/fxsmc_plot.py") (data_dir.hpp: beside the executable, never ./scripts/).
std::string find_plot_script();
/// Runs the script with run_script(). Its own error lines ("fxsmc_plot: error: ...") are passed on
/// to stderr as "fxsmc: error: ..."; when it rejected its input (rc kExitBadInput) that line is
/// the whole story and `message` is empty. Never throws.
PlotResult run_plot(const PlotOptions& o);

}  // namespace fxsmc::cli
