// Test helpers: tolerance-aware comparison that reports both values (Drake's CompareMatrices idea).
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fxsmc::test {

enum class Tol { kAbs, kRel };

inline ::testing::AssertionResult near(double actual, double expected, double tol,
                                       Tol kind = Tol::kAbs) {
  const double err = kind == Tol::kAbs
                         ? std::abs(actual - expected)
                         : std::abs(actual - expected) / std::max(std::abs(expected), 1e-300);
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "actual " << actual << " vs expected " << expected << ": "
         << (kind == Tol::kAbs ? "abs" : "rel") << " error " << err << " > " << tol;
}

/// Runs a shell command, returns its exit status (0..255).
inline int shell(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 255;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A path in the temporary folder that does not exist (removed if it did): fxsmc_AREA_NAME_PID,
/// unique per test and process (ctest runs the tests in parallel).
inline std::filesystem::path fresh_temp(const std::string& area, const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("fxsmc_" + area + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p;
}

}  // namespace fxsmc::test
