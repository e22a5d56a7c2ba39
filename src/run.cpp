#include "fxsmc/sim/run.hpp"

#include <cmath>

#include "fxsmc/sim/sampled.hpp"

namespace fxsmc {

namespace {

/// One plant/reference pair through the configured simulation mode.
template <Plant P, class Ref>
RunOutput run_loop(const P& plant, const Ref& ref, const RunConfig& cfg) {
  const ClosedLoop<P, Ref> loop(plant, ref, cfg.controller);
  RunOutput out;
  // Simulation mode: "continuous" evaluates the controller in every RK4 stage (Simulink parity);
  // "sampled" runs the deployable SampledController at sample_time with u held (sim/sampled.hpp).
  if (cfg.sim.mode == ControllerMode::kSampled) {
    out.sim = simulate_sampled(plant, ref, cfg.controller, initial_state(cfg), cfg.sim, cfg.extras);
  } else {
    out.sim = simulate(loop, initial_state(cfg), cfg.sim, cfg.extras);
  }
  out.metrics = compute_metrics(out.sim.log, cfg.sim.step, cfg.metrics);
  out.bounds = compute_bounds(cfg.controller.method, cfg.controller.gains);
  return out;
}

}  // namespace

RunOutput run(const RunConfig& cfg) {
  // Plant selection ([plant] model): the built-in manipulator of eq. (31)-(36).
  const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  return run_loop(plant, cfg.reference, cfg);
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
