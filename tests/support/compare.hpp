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
#include <vector>

namespace fxsmc::test {

namespace fs = std::filesystem;
/// The CLI under test and the source tree (tests/CMakeLists.txt defines both for every test).
/// Not `inline`: an inline variable's dynamic initialisation is only partially ordered (clang
/// runs it after a test file's own `const std::string kX = kSrc + ...`), a static one is ordered
/// within its file, before everything below the include.
static const std::string kCli = FXSMC_CLI;         // NOLINT(cert-err58-cpp)
static const std::string kSrc = FXSMC_SOURCE_DIR;  // NOLINT(cert-err58-cpp)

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

/// The cells of one CSV line (RFC 4180 quoting: "a, b" is one cell, "" inside quotes is ").
inline std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      cells.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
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
