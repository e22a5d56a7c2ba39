#include "fxsmc/sim/run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "fxsmc/core/error.hpp"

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
  out.metrics = metrics_of(out.sim, cfg.metrics);
  out.bounds = compute_bounds(cfg.controller.method, cfg.controller.gains);
  return out;
}

/// Streaming form of run_loop: samples go to the accumulator, none is stored (continuous mode;
/// the sampled mode keeps its log and feeds it afterwards).
template <Plant P, class Ref>
RunSummary summarize_loop(const P& plant, const Ref& ref, const RunConfig& cfg,
                          bool keep_spectrum) {
  MetricsAccumulator acc(cfg.sim.step, cfg.metrics, keep_spectrum);
  RunSummary out;
  if (cfg.sim.mode == ControllerMode::kSampled) {
    const SimResult r =
        simulate_sampled(plant, ref, cfg.controller, initial_state(cfg), cfg.sim, cfg.extras);
    for (const Signals& s : r.log) acc.add(s);
    out.status = r.status;
  } else {
    const ClosedLoop<P, Ref> loop(plant, ref, cfg.controller);
    acc.reserve(static_cast<std::size_t>(step_count(cfg.sim) + 1));
    out.status = simulate_observe(
        loop, initial_state(cfg), cfg.sim, [&acc](const Signals& s) { acc.add(s); }, cfg.extras);
  }
  out.metrics = acc.finish();
  return out;
}

/// eq. (8) broken during the run: a configuration error on plant.g (nothing is written).
[[noreturn]] void throw_g_vanished(const RunConfig& cfg, const SimStatus& st) {
  const std::string value = cfg.plant_kind == PlantKind::kExpression
                                ? "\"" + cfg.expression_plant.g + "\""
                                : format_value(st.value);
  Violation v{"plant.g", value,
              fmt::format("reached g = {:.6g} at t = {:.6g} s, x1 = {:.6g}; |g| must stay above "
                          "plant.g_min = {} and "
                          "keep its sign (eq. 8: g invertible). The run was stopped at that step",
                          st.value, st.t, st.x1, format_value(cfg.sim.g_min)),
              cfg.source};
  throw ConfigError({v});
}

/// Plant selection ([plant] model: the built-in manipulator of eq. (31)-(36), or an expression
/// plant, docs/plants.md) and reference selection ([reference] model). Both are types: `f` is
/// compiled for each pair and called as f(plant, reference).
template <class F>
auto with_plant_and_reference(const RunConfig& cfg, F&& f) {
  const auto with_ref = [&](const auto& plant) {
    if (cfg.reference_kind == ReferenceKind::kExpression) {
      return f(plant, make_expression_reference(cfg.expression_reference, cfg.sim.t0));
    }
    return f(plant, cfg.reference);
  };
  if (cfg.plant_kind == PlantKind::kExpression) {
    return with_ref(make_expression_plant(cfg.expression_plant, expression_probe(cfg)));
  }
  return with_ref(Manipulator(cfg.plant, cfg.controller.gains.c[0]));
}

}  // namespace

RunOutput run(const RunConfig& cfg) {
  if (is_multi_joint(cfg))
    throw std::invalid_argument("run(): a multi-joint configuration needs run_multi()");
  RunOutput out = with_plant_and_reference(
      cfg, [&cfg](const auto& plant, const auto& ref) { return run_loop(plant, ref, cfg); });
  if (out.sim.status.reason == SimStatus::Reason::kGVanished) throw_g_vanished(cfg, out.sim.status);
  return out;
}

RunConfig joint_config(const RunConfig& cfg, int i) {
  const auto k = static_cast<std::size_t>(i);
  RunConfig j = cfg;
  j.controller.gains = cfg.two_link.gains[k];
  j.initial = cfg.two_link.initial[k];
  j.reference = cfg.two_link.reference[k];
  j.reference_kind = ReferenceKind::kPaper;
  return j;
}

MultiRunOutput run_multi(const RunConfig& cfg) {
  if (!is_multi_joint(cfg))
    throw std::invalid_argument("run_multi(): not a multi-joint configuration");
  constexpr int kN = TwoLinkArm::kJoints;
  // One controller per joint: the joint's gains, the common method and derivative source.
  std::array<ControllerConfig, kN> cc;
  for (int i = 0; i < kN; ++i) {
    cc[static_cast<std::size_t>(i)] = cfg.controller;
    cc[static_cast<std::size_t>(i)].gains = cfg.two_link.gains[static_cast<std::size_t>(i)];
  }
  // c1 of each joint enters that joint's delta2 (eq. 36).
  const TwoLinkArm arm(cfg.two_link.params,
                       {cfg.two_link.gains[0].c[0], cfg.two_link.gains[1].c[0]});
  using Loop = MultiClosedLoop<TwoLinkArm, SinusoidReference>;
  const Loop loop(arm, cfg.two_link.reference, cc);
  Loop::MState x0;
  for (int i = 0; i < kN; ++i) {
    x0.segment<kNx>(Loop::base(i)) =
        initial_state(cfg.two_link.initial[static_cast<std::size_t>(i)]);
  }
  MultiRunOutput out;
  out.sim = simulate_multi(loop, x0, cfg.sim);
  for (int i = 0; i < kN; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out.metrics.push_back(compute_metrics(out.sim.logs[k], cfg.sim.step, cfg.metrics));
    out.bounds.push_back(compute_bounds(cfg.controller.method, cfg.two_link.gains[k]));
    out.nominal_inertia.push_back(arm.nominal_inertia(i));
  }
  return out;
}

RunSummary run_summary(const RunConfig& cfg, bool keep_spectrum) {
  if (is_multi_joint(cfg))
    throw std::invalid_argument(
        "run_summary(): multi-joint configurations are not supported by sweeps");
  return with_plant_and_reference(cfg, [&cfg, keep_spectrum](const auto& plant, const auto& ref) {
    return summarize_loop(plant, ref, cfg, keep_spectrum);
  });
}

namespace {
/// Metrics of log[0, n); `partial` when the run diverged inside that span (log[n - 1] or later
/// is the bad sample, which is then left out).
Metrics metrics_of_prefix(const SimResult& sim, std::size_t n, const MetricsSettings& ms) {
  const bool partial = sim.status.diverged() && n >= sim.log.size();
  if (partial) n = sim.log.size() - 1;  // drop the bad sample (it may be inf / NaN)
  const std::vector<Signals> prefix(sim.log.begin(),
                                    sim.log.begin() + static_cast<std::ptrdiff_t>(n));
  Metrics m = compute_metrics(prefix, sim.step, ms);
  if (partial) {
    m.partial = true;
    m.conv_xtilde1 = m.conv_xtilde2 = m.conv_e1 = m.conv_e2 = m.conv_Z = m.conv_dtilde =
        std::nullopt;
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
