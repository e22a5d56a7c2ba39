// Where the CLI finds its data files: the plotting scripts (`fxsmc plot`, `settle`, `tune`) and
// the paper's configurations (`fxsmc reproduce`).
#pragma once

#include <string>
#include <string_view>

namespace fxsmc::cli {

/// The data file or folder `rel` (e.g. "scripts/fxsmc_plot.py", "configs/paper"), found relative
/// to the running executable (/proc/self/exe, symlinks resolved):
/// <exe dir>/FXSMC_DATA_FROM_BIN/<rel>, where FXSMC_DATA_FROM_BIN is ../share/fxsmc in the
/// default GNU layout. Installed, P/bin/fxsmc finds P/share/fxsmc/<rel> (`cmake --install`); in
/// the build tree, build/bin/fxsmc finds build/share/fxsmc/<rel>, which CMake fills with links
/// to the source files. Only when /proc/self/exe cannot be read: the configured install prefix's
/// FXSMC_DATA_DIR_INSTALL/<rel>. Never the current folder, never the source tree. The path is
/// returned whether or not it exists (callers name it in their error).
std::string data_file(std::string_view rel);

}  // namespace fxsmc::cli
