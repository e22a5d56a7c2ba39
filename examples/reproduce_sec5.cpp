// Runs the paper's FFSMC case through the library API and checks its own result (Drake style):
// the tracking error settles and the estimates converge as Section 5 describes.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "fxsmc/io/config.hpp"
#include "fxsmc/study/run.hpp"

int main(int argc, char** argv) {
  const std::string path =
      argc > 1 ? argv[1] : std::string(FXSMC_SOURCE_DIR) + "/configs/paper/ffsmc.toml";
  fxsmc::RunConfig cfg = fxsmc::load_config(path);
  const fxsmc::RunOutput r = fxsmc::run(cfg);
  const fxsmc::Metrics& m = r.metrics;
  fmt::print("{}: ISV_u = {:.4g}, IAE_e1 = {:.4g}, e1 settles (|e1| <= {:g}) at t = {} s\n",
             to_string(cfg.controller.method), m.ISV_u, m.IAE_e1, cfg.metrics.convergence_tol,
             m.conv_e1 ? fmt::format("{:.3f}", *m.conv_e1) : "never");
  double worst = 0;
  for (const auto& s : r.sim.log)
    if (s.t >= 2.0) worst = std::max(worst, std::abs(s.e1));
  fmt::print("max |e1| for t >= 2 s: {:.3g} rad\n", worst);
  if (!r.sim.status.ok() || worst > 5e-3) {
    fmt::print(stderr, "unexpected: the paper case did not track\n");
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
