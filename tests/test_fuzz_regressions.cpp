// Regression inputs of the configuration fuzzer (fuzz/fuzz_config.cpp) and its seed corpus:
// parse_config either accepts the input or throws ConfigError; nothing else (no other exception,
// and, in the asan-ubsan build, no sanitizer report).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/study/run.hpp"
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

/// The fuzz target's logic, minus libFuzzer: leading "#--set K=V" lines are overrides.
void harness(const std::string& text) {
  std::vector<std::string> sets;
  const std::string tag = "#--set ";
  for (std::size_t at = 0; text.compare(at, tag.size(), tag) == 0;) {
    const std::size_t end = text.find('\n', at);
    sets.push_back(text.substr(
        at + tag.size(), end == std::string::npos ? std::string::npos : end - at - tag.size()));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  try {
    RunConfig cfg = parse_config(text, "fuzz.toml", sets);
    cfg.sim.t_final = cfg.sim.t0 + 16 * cfg.sim.step;
    validate(cfg);
    (void)run(cfg);
  } catch (const ConfigError&) {
  }
}

class FuzzInput : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzInput, ParsesOrIsRejectedWithConfigError) {
  const std::string text = test::slurp((fs::path(FXSMC_SOURCE_DIR) / GetParam()).string());
  EXPECT_NO_THROW(harness(text));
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
