// Regression inputs of the configuration fuzzer (fuzz/fuzz_config.cpp) and its seed corpus:
// parse_config either accepts the input or throws ConfigError; nothing else (no other exception,
// and, in the asan-ubsan build, no sanitizer report).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "../fuzz/config_harness.hpp"
#include "support/compare.hpp"

namespace fxsmc {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> inputs() {
  std::vector<std::string> files;
  for (const char* dir :
       {"tests/data/fuzz_regressions", "fuzz/corpus/config", "tests/data/bad_configs"}) {
    const fs::path d = fs::path(FXSMC_SOURCE_DIR) / dir;
    if (!fs::exists(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      if (e.is_regular_file() && e.path().extension() != ".md")
        files.push_back(fs::relative(e.path(), FXSMC_SOURCE_DIR).string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

using fuzz::config_harness;

class FuzzInput : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzInput, ParsesOrIsRejectedWithConfigError) {
  const std::string text = test::slurp((fs::path(FXSMC_SOURCE_DIR) / GetParam()).string());
  EXPECT_NO_THROW(config_harness(text));
}

INSTANTIATE_TEST_SUITE_P(Files, FuzzInput, ::testing::ValuesIn(inputs()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           for (char& ch : n) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace fxsmc
