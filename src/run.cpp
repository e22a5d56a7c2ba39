#include "fxsmc/sim/run.hpp"

#include <cmath>

namespace fxsmc {

namespace {

/// One plant/reference pair through the configured simulation mode.
template <Plant P, class Ref>
RunOutput run_loop(const P& plant, const Ref& ref, const RunConfig& cfg) {
  const ClosedLoop<P, Ref> loop(plant, ref, cfg.controller);
  RunOutput out;
  // Simulation mode: controller evaluated in every RK4 stage ("continuous").
  out.sim = simulate(loop, initial_state(cfg), cfg.sim);
  out.metrics = compute_metrics(out.sim.log, cfg.sim.step, cfg.metrics);
  out.bounds = compute_bounds(cfg.controller.method, cfg.controller.gains);
  return out;
}

/// Streaming form of run_loop: samples go to the accumulator, none is stored.
template <Plant P, class Ref>
RunSummary summarize_loop(const P& plant, const Ref& ref, const RunConfig& cfg, bool keep_spectrum) {
  const ClosedLoop<P, Ref> loop(plant, ref, cfg.controller);
  MetricsAccumulator acc(cfg.sim.step, cfg.metrics, keep_spectrum);
  acc.reserve(static_cast<std::size_t>(step_count(cfg.sim) + 1));
  RunSummary out;
  out.status = simulate_observe(loop, initial_state(cfg), cfg.sim, [&acc](const Signals& s) { acc.add(s); });
  out.metrics = acc.finish();
  return out;
}

}  // namespace

RunOutput run(const RunConfig& cfg) {
  // Plant selection ([plant] model): the built-in manipulator of eq. (31)-(36).
  const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  return run_loop(plant, cfg.reference, cfg);
}

RunSummary run_summary(const RunConfig& cfg, bool keep_spectrum) {
  // Plant selection: the same as run() above (keep the two in step).
  const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  return summarize_loop(plant, cfg.reference, cfg, keep_spectrum);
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
