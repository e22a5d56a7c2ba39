// data_file(): the CLI's data files, found relative to the executable (data_dir.hpp).
#include "data_dir.hpp"

#include <filesystem>
#include <system_error>

#ifndef FXSMC_DATA_FROM_BIN
#define FXSMC_DATA_FROM_BIN "../share/fxsmc"
#endif
#ifndef FXSMC_DATA_DIR_INSTALL
#define FXSMC_DATA_DIR_INSTALL "/usr/local/share/fxsmc"
#endif

namespace fxsmc::cli {

std::string data_file(std::string_view rel) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path dir = ec || !exe.has_parent_path() ? fs::path(FXSMC_DATA_DIR_INSTALL)
                                                    : exe.parent_path() / FXSMC_DATA_FROM_BIN;
  return (dir / rel).lexically_normal().string();
}

}  // namespace fxsmc::cli
