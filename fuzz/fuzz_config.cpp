// libFuzzer target over the configuration parser (issue 7). Input: TOML text; leading lines
// "#--set KEY=VALUE" (TOML comments, so seeds stay valid files) are also applied as --set
// overrides. The only acceptable failure is ConfigError: any other exception, a crash or a
// sanitizer report is a bug (add the input to tests/data/fuzz_regressions/). A configuration
// that validates is run for a few steps so the numeric core sees the accepted values too.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/study/run.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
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
    fxsmc::RunConfig cfg = fxsmc::parse_config(text, "fuzz.toml", sets);
    cfg.sim.t_final = cfg.sim.t0 + 16 * cfg.sim.step;  // a few steps of whatever was accepted
    fxsmc::validate(cfg);
    (void)fxsmc::run(cfg);
  } catch (const fxsmc::ConfigError&) {
    // Rejected input: the expected outcome for most inputs.
  }
  return 0;
}
