// Simulates the paper's FFSMC case through the installed library's public API and checks the
// result: the run is ok, IAE_e1 (eq. 29) is finite and, when given, equals the value
// `fxsmc simulate` wrote for the same configuration (relative tolerance 1e-9).
// Usage: fxsmc_consumer CONFIG [EXPECTED_IAE_E1]
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <string>

#include "fxsmc/io/config.hpp"
#include "fxsmc/study/run.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: fxsmc_consumer CONFIG [EXPECTED_IAE_E1]\n");
    return 2;
  }
  try {
    const fxsmc::RunConfig cfg = fxsmc::load_config(argv[1]);
    const fxsmc::RunOutput r = fxsmc::run(cfg);
    const double iae = r.metrics.IAE_e1;
    fmt::print("consumer: {} status {}, IAE_e1 = {}, {} samples\n", argv[1],
               r.sim.status.ok() ? "ok" : "not ok", iae, r.sim.log.size());
    if (!r.sim.status.ok() || !std::isfinite(iae) || r.sim.log.empty()) {
      fmt::print(stderr, "consumer: FAILED: the run is not ok or IAE_e1 is not finite\n");
      return 1;
    }
    if (argc > 2) {
      const double expected = std::stod(argv[2]);
      if (!(std::abs(iae - expected) <= 1e-9 * std::abs(expected))) {
        fmt::print(stderr, "consumer: FAILED: IAE_e1 = {} but fxsmc simulate gives {}\n", iae,
                   expected);
        return 1;
      }
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "consumer: FAILED: {}\n", e.what());
    return 1;
  }
  return 0;
}
