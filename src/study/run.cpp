#include "fxsmc/study/run.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "drive_arm.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/sim/multi_loop.hpp"
#include "run_urdf.hpp"

namespace fxsmc {

void throw_g_vanished(const RunConfig& cfg, const SimStatus& st) {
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

/// A non-finite value in the run: when an expression of cfg produced it (from finite variables),
/// the status names that key, its text, t and the variables (the engine only sees the state go
/// bad). The plant's expressions record their first fault as they run (plant_cause, from the
/// run's copies); the reference depends on t alone and is evaluated again over the stage times
/// of the bad step.
void name_non_finite_expression(const RunConfig& cfg, const std::string& plant_cause,
                                SimStatus& st) {
  if (st.reason != SimStatus::Reason::kNonFinite) return;
  std::string cause = plant_cause;
  if (cause.empty() && cfg.reference_kind == ReferenceKind::kExpression) {
    const ExpressionReference ref = make_expression_reference(cfg.expression_reference, cfg.sim.t0);
    for (const double t : {st.t - cfg.sim.step, st.t - 0.5 * cfg.sim.step, st.t}) (void)ref(t);
    cause = ref.first_non_finite();
  }
  if (!cause.empty()) st.signal += " after " + cause;
}

namespace {

/// The built-in single-joint plant of cfg ([plant] model: the manipulator of eq. (31)-(36), or an
/// expression plant, docs/plants.md), handed to f (drive_config names a non-finite value).
template <class F>
auto with_builtin_plant(const RunConfig& cfg, F&& f) {
  if (cfg.plant_kind == PlantKind::kExpression) {
    return f(make_expression_plant(cfg.expression_plant, expression_probe(cfg)));
  }
  return f(Manipulator(cfg.plant, cfg.controller.gains.c[0]));
}

using TwoLinkSystem = MultiSystem<TwoLinkArm, SinusoidReference>;
constexpr int kTwoLinkJoints = TwoLinkSystem::kJoints;

/// The arm of cfg; c1 of each joint enters that joint's delta2 (eq. 36).
TwoLinkArm two_link_arm(const RunConfig& cfg) {
  return TwoLinkArm(cfg.two_link.params, {cfg.two_link.gains[0].c[0], cfg.two_link.gains[1].c[0]});
}

/// The two-link arm of cfg, one controller per joint (the joint's gains, the common method and
/// derivative source), driven into `sinks`.
template <class... Sinks>
SimStatus drive_two_link(const RunConfig& cfg, const StopSource* stop, Sinks&... sinks) {
  std::array<ControllerConfig, kTwoLinkJoints> cc;
  for (std::size_t i = 0; i < cc.size(); ++i) {
    cc[i] = cfg.controller;
    cc[i].gains = cfg.two_link.gains[i];
  }
  std::array<State, kTwoLinkJoints> x0;
  for (std::size_t i = 0; i < x0.size(); ++i) x0[i] = initial_state(cfg.two_link.initial[i]);
  return drive_arm(two_link_arm(cfg), cfg.two_link.reference, cc, x0, cfg, stop, sinks...);
}

}  // namespace

int joint_count(const RunConfig& cfg) noexcept {
  if (cfg.plant_kind == PlantKind::kUrdf) return static_cast<int>(cfg.urdf.names.size());
  return is_multi_joint(cfg) ? kTwoLinkJoints : 1;
}

RunOutput run(const RunConfig& cfg, const StopSource* stop) {
  if (is_multi_joint(cfg))
    throw std::invalid_argument("run(): a multi-joint configuration needs run_multi()");
  return with_builtin_plant(cfg,
                            [&](const auto& plant) { return run_with_plant(plant, cfg, stop); });
}

MultiRunOutput run_multi(const RunConfig& cfg, const StopSource* stop) {
  if (!is_multi_joint(cfg))
    throw std::invalid_argument("run_multi(): not a multi-joint configuration");
  if (cfg.plant_kind == PlantKind::kUrdf) return run_multi_urdf(cfg, stop);
  const auto n = static_cast<std::size_t>(step_count(cfg.sim) + 1);
  LogSink<kTwoLinkJoints> log(1, n);
  MetricsSink<kTwoLinkJoints> met(1, cfg.sim.step, cfg.metrics, true, n);
  MultiRunOutput out;
  out.sim.step = cfg.sim.step;
  out.sim.status = drive_two_link(cfg, stop, log, met);
  const TwoLinkArm arm = two_link_arm(cfg);
  for (int i = 0; i < kTwoLinkJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out.sim.logs.push_back(std::move(log.log(0, i)));
    out.metrics.push_back(met.metrics(0, i));
    out.bounds.push_back(compute_bounds(cfg.controller.method, cfg.two_link.gains[k]));
    out.nominal_inertia.push_back(arm.nominal_inertia(i));
    out.nominal_damping.push_back(cfg.two_link.params.damping[k]);
  }
  return out;
}

RunOutput run_to_folder(const RunConfig& cfg, const std::string& dir, const StopSource* stop) {
  if (is_multi_joint(cfg))
    throw std::invalid_argument("run_to_folder(): a multi-joint configuration needs run_multi()");
  const bool oracle = cfg.controller.derivatives == DerivativeSource::kOracle;
  const int every = cfg.output.decimation;
  const auto n = static_cast<std::size_t>(step_count(cfg.sim) + 1);
  MetricsSink<1> met(1, cfg.sim.step, cfg.metrics, true, n);
  CsvStreamSink csv(dir + "/timeseries.csv", every, oracle);
  MatColumnsSink mat(cfg.output.mat ? every : 0,
                     cfg.output.mat ? n / static_cast<std::size_t>(every) + 1 : 0);
  RunOutput out;
  out.sim.step = cfg.sim.step;
  out.sim.status = with_builtin_plant(
      cfg, [&](const auto& plant) { return drive_config(plant, cfg, stop, met, csv, mat); });
  if (out.sim.status.interrupted()) throw Interrupted(stop != nullptr ? stop->signal() : 0);
  if (out.sim.status.reason == SimStatus::Reason::kGVanished) throw_g_vanished(cfg, out.sim.status);
  out.metrics = met.metrics(0, 0);
  out.bounds = compute_bounds(cfg.controller.method, cfg.controller.gains);
  FileSet files;
  csv.stage(files);
  if (cfg.output.mat) files.add(dir + "/timeseries.mat", mat.bytes(oracle));
  files.add(dir + "/metrics.json", run_json(cfg, out).dump(2) + "\n");
  files.commit(stop);
  return out;
}

RunSummary run_summary(const RunConfig& cfg, bool keep_spectrum, const StopSource* stop) {
  const auto n = keep_spectrum ? static_cast<std::size_t>(step_count(cfg.sim) + 1) : 0;
  if (cfg.plant_kind == PlantKind::kUrdf) return run_summary_urdf(cfg, keep_spectrum, stop);
  RunSummary out;
  if (is_multi_joint(cfg)) {
    MetricsSink<kTwoLinkJoints> met(1, cfg.sim.step, cfg.metrics, keep_spectrum, n);
    out.status = drive_two_link(cfg, stop, met);
    for (int i = 0; i < kTwoLinkJoints; ++i) out.joints.push_back(met.metrics(0, i));
  } else {
    MetricsSink<1> met(1, cfg.sim.step, cfg.metrics, keep_spectrum, n);
    out.status = with_builtin_plant(
        cfg, [&](const auto& plant) { return drive_config(plant, cfg, stop, met); });
    out.joints.push_back(met.metrics(0, 0));
  }
  out.metrics = out.joints.front();
  return out;
}

}  // namespace fxsmc
