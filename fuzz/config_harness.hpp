// The configuration fuzzer's logic without libFuzzer, shared by fuzz/fuzz_config.cpp and the
// regression test over the saved inputs (tests/test_fuzz_regressions.cpp). Input: TOML text;
// leading lines "#--set KEY=VALUE" (TOML comments, so seeds stay valid files) are also applied as
// --set overrides. A ConfigError is the expected rejection; anything else escapes to the caller.
#pragma once

#include <string>
#include <vector>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/study/run.hpp"

namespace fxsmc::fuzz {

inline void config_harness(const std::string& text) {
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
    cfg.sim.t_final = cfg.sim.t0 + 16 * cfg.sim.step;  // a few steps of whatever was accepted
    validate(cfg);
    (void)run(cfg);
  } catch (const ConfigError&) {
    // Rejected input: the expected outcome for most inputs.
  }
}

}  // namespace fxsmc::fuzz
