// libFuzzer target over the configuration parser (issue 7): fuzz/config_harness.hpp. The only
// acceptable failure is ConfigError: any other exception, a crash or a sanitizer report is a bug
// (add the input to tests/data/fuzz_regressions/). A configuration that validates is run for a
// few steps so the numeric core sees the accepted values too.
#include <cstddef>
#include <cstdint>
#include <string>

#include "config_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fxsmc::fuzz::config_harness(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
