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
  out.metrics = metrics_of(out.sim, cfg.metrics);
  out.bounds = compute_bounds(cfg.controller.method, cfg.controller.gains);
  return out;
}

}  // namespace

RunOutput run(const RunConfig& cfg) {
  // Plant selection ([plant] model): the built-in manipulator of eq. (31)-(36).
  const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  return run_loop(plant, cfg.reference, cfg);
}

namespace {
/// Metrics of log[0, n); `partial` when the run diverged inside that span (log[n - 1] or later
/// is the bad sample, which is then left out).
Metrics metrics_of_prefix(const SimResult& sim, std::size_t n, const MetricsSettings& ms) {
  const bool partial = sim.status.diverged() && n >= sim.log.size();
  if (partial) n = sim.log.size() - 1;  // drop the bad sample (it may be inf / NaN)
  const std::vector<Signals> prefix(sim.log.begin(), sim.log.begin() + static_cast<std::ptrdiff_t>(n));
  Metrics m = compute_metrics(prefix, sim.step, ms);
  if (partial) {
    m.partial = true;
    m.conv_xtilde1 = m.conv_xtilde2 = m.conv_e1 = m.conv_e2 = m.conv_Z = m.conv_dtilde = std::nullopt;
  }
  return m;
}
}  // namespace

Metrics metrics_of(const SimResult& sim, const MetricsSettings& ms) {
  if (!sim.status.diverged()) return compute_metrics(sim.log, sim.step, ms);
  return metrics_of_prefix(sim, sim.log.size(), ms);
}

Metrics metrics_up_to(const SimResult& sim, double t_final, const MetricsSettings& ms) {
  std::size_t n = 0;
  while (n < sim.log.size() && sim.log[n].t <= t_final + 0.5 * sim.step) ++n;
  return metrics_of_prefix(sim, n, ms);
}

}  // namespace fxsmc
