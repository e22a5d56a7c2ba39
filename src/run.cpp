#include "fxsmc/sim/run.hpp"

#include <cmath>

namespace fxsmc {

RunOutput run(const RunConfig& cfg) {
  const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  const ClosedLoop<Manipulator, SinusoidReference> loop(plant, cfg.reference, cfg.controller);
  RunOutput out;
  out.sim = simulate(loop, initial_state(cfg), cfg.sim);
  out.metrics = compute_metrics(out.sim.log, cfg.sim.step, cfg.metrics);
  out.bounds = compute_bounds(cfg.controller.method, cfg.controller.gains);
  return out;
}

Metrics metrics_up_to(const SimResult& sim, double t_final, const MetricsSettings& ms) {
  std::vector<Signals> prefix;
  for (const Signals& s : sim.log) {
    if (s.t > t_final + 0.5 * sim.step) break;
    prefix.push_back(s);
  }
  return compute_metrics(prefix, sim.step, ms);
}

}  // namespace fxsmc
