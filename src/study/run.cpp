#include "fxsmc/study/run.hpp"

#include <fmt/format.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/json.hpp"
#include "fxsmc/io/schema.hpp"
#include "fxsmc/sim/multi_loop.hpp"
#include "fxsmc/study/arm_controller.hpp"
#include "run_urdf.hpp"

namespace fxsmc {

Violation g_failure_violation(const RunConfig& cfg, const SimStatus& st) {
  const std::string value = cfg.plant_kind == PlantKind::kExpression
                                ? "\"" + cfg.expression_plant.g + "\""
                                : format_value(st.value);
  return {"plant.g", value,
          fmt::format("reached g = {:.6g} at t = {:.6g} s, x1 = {:.6g}; |g| must stay above "
                      "plant.g_min = {} and "
                      "keep its sign (eq. 8: g invertible). The run was stopped at that step",
                      st.value, st.t, st.x1, format_value(cfg.sim.g_min)),
          cfg.source};
}

std::string stop_message(const RunConfig& cfg, const SimStatus& st) {
  if (st.reason == SimStatus::Reason::kGVanished) return g_failure_violation(cfg, st).message();
  // A URDF robot that diverges: the signal names the joint (x2_3: joint 3); the defaults that
  // track on the studied arms are in docs/robots.md (issue 29), and the message names the
  // settings of this run that differ from them.
  if (cfg.plant_kind == PlantKind::kUrdf && st.diverged()) {
    std::vector<std::string> off;
    if (cfg.urdf.nominal != UrdfNominal::kComputedTorque) {
      off.push_back(fmt::format("plant.nominal = \"{}\"", to_string(cfg.urdf.nominal)));
    }
    const Gains t1 = table1_gains(cfg.controller.method);
    const auto n = std::max<std::size_t>(cfg.urdf.names.size(), 1);
    for (std::size_t j = 0; j < n && j < cfg.joint_gains.size(); ++j) {
      const Gains& g = cfg.urdf.names.empty() ? cfg.controller.gains : cfg.joint_gains[j];
      const std::string who =
          cfg.urdf.names.empty() ? "gains" : fmt::format("joint{}.gains", j + 1);
      if (g.c[0] != kUrdfObserverC1) off.push_back(fmt::format("{}.c[0] = {}", who, g.c[0]));
      if (g.a[0] != kUrdfSurfaceGainScale * t1.a[0] || g.a[1] != kUrdfSurfaceGainScale * t1.a[1]) {
        off.push_back(fmt::format("{}.a[0..1] = {}, {}", who, g.a[0], g.a[1]));
      }
    }
    if (cfg.urdf.nominal_scale != 1.0) {
      off.push_back(
          fmt::format("plant.nominal_scale = {} (a model error)", cfg.urdf.nominal_scale));
    }
    std::string m = st.describe() +
                    "; the defaults track on the studied arms (plant.nominal = "
                    "\"computed-torque\", gains.c[0] = 5, gains.a[0..1] twice Table 1's: "
                    "docs/robots.md, \"Defaults that track\")";
    if (!off.empty()) {
      m += "; this run differs in ";
      for (std::size_t i = 0; i < off.size(); ++i) m += (i > 0 ? ", " : "") + off[i];
    }
    if (cfg.urdf.nominal != UrdfNominal::kComputedTorque) {
      m += "; with \"" + std::string(to_string(cfg.urdf.nominal)) +
           "\" see \"Where decentralised control stops working\"";
    }
    return m;
  }
  return st.describe();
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

TwoLinkArm two_link_arm(const RunConfig& cfg) {
  return TwoLinkArm(cfg.two_link.params, {cfg.joint_gains[0].c[0], cfg.joint_gains[1].c[0]});
}

RunOutput single_output(RunOutcome&& o) {
  RunOutput r;
  r.sim.status = std::move(o.status);
  r.sim.step = o.step;
  if (!o.logs.empty()) r.sim.log = std::move(o.logs.front());
  r.metrics = o.metrics.front();
  r.bounds = o.bounds.front();
  return r;
}

MultiRunOutput multi_output(RunOutcome&& o) {
  MultiRunOutput r;
  r.sim.status = std::move(o.status);
  r.sim.step = o.step;
  r.sim.logs = std::move(o.logs);
  r.metrics = std::move(o.metrics);
  r.bounds = std::move(o.bounds);
  r.nominal = std::move(o.nominal);
  return r;
}

RunSummary summary_of(RunOutcome&& o) {
  RunSummary r;
  r.status = std::move(o.status);
  r.joints = std::move(o.metrics);
  r.metrics = r.joints.front();
  return r;
}

namespace {

constexpr int kTwoLinkJoints = TwoLinkArm::kJoints;

/// The system of the two-link arm of cfg, one controller per joint (the joint's gains, the common
/// method and derivative source): f(sys, x0) as with_arm_system.
template <class F>
void with_two_link_system(const TwoLinkArm& arm, const RunConfig& cfg, F&& f) {
  std::array<ControllerConfig, kTwoLinkJoints> cc;
  for (std::size_t i = 0; i < cc.size(); ++i) {
    cc[i] = cfg.controller;
    cc[i].gains = cfg.joint_gains[i];
  }
  std::array<State, kTwoLinkJoints> x0;
  for (std::size_t i = 0; i < x0.size(); ++i) x0[i] = initial_state(cfg.two_link.initial[i]);
  with_arm_system(arm, cfg.two_link.reference, cc, x0, cfg, std::forward<F>(f));
}

void run_two_link(const TwoLinkArm& arm, const RunConfig& cfg, const RunRequest& req,
                  const StopSource* stop, RunOutcome& out) {
  with_two_link_system(arm, cfg,
                       [&](auto& sys, const auto& x) { drive_into(sys, x, cfg, req, stop, out); });
  for (int i = 0; i < kTwoLinkJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out.bounds.push_back(compute_bounds(cfg.controller.method, cfg.joint_gains[k]));
    out.nominal.push_back(
        {"two-link", arm.nominal_inertia(i), cfg.two_link.params.damping[k], 0.0, 1.0});
  }
}

}  // namespace

RunOutcome run_configured(const RunConfig& cfg, const RunRequest& req, const StopSource* stop) {
  if (req.engine == EngineKind::kSimd) {
    if (const std::string why = onerun_mismatch(cfg); !why.empty()) {
      throw std::invalid_argument("engine simd (--engine simd): " + why +
                                  "; use engine scalar (the default)");
    }
  }
  RunOutcome out;
  visit_plant(
      cfg,
      [&](const auto& plant) {
        using P = std::decay_t<decltype(plant)>;
        if constexpr (std::is_same_v<P, TwoLinkArm>) {
          run_two_link(plant, cfg, req, stop, out);
        } else {
          out = run_plant(plant, cfg, req, stop);
        }
      },
      [&] { out = run_configured_urdf(cfg, req, stop); });
  return out;
}

std::unique_ptr<ArmController> make_arm_controller(const RunConfig& cfg) {
  if (!is_multi_joint(cfg))
    throw std::invalid_argument("make_arm_controller(): not a multi-joint configuration");
  if (cfg.sim.mode != ControllerMode::kSampled)
    throw std::invalid_argument("make_arm_controller(): simulation.controller_mode is not sampled");
  std::unique_ptr<ArmController> out;
  visit_plant(
      cfg,
      [&](const auto& plant) {
        using P = std::decay_t<decltype(plant)>;
        if constexpr (std::is_same_v<P, TwoLinkArm>) {
          with_two_link_system(
              plant, cfg, [&](auto& sys, const auto& /*x0*/) { out = arm_controller_of(sys); });
        }
      },
      [&] { out = make_urdf_arm_controller(cfg); });
  if (!out) throw std::logic_error("make_arm_controller(): no sampled controller was built");
  return out;
}

int joint_count(const RunConfig& cfg) noexcept {
  if (cfg.plant_kind == PlantKind::kUrdf) return static_cast<int>(cfg.urdf.names.size());
  return is_multi_joint(cfg) ? kTwoLinkJoints : 1;
}

RunOutput run(const RunConfig& cfg, const StopSource* stop, EngineKind engine) {
  if (is_multi_joint(cfg))
    throw std::invalid_argument("run(): a multi-joint configuration needs run_multi()");
  return single_output(run_configured(cfg, {true, true, nullptr, nullptr, engine}, stop));
}

MultiRunOutput run_multi(const RunConfig& cfg, const StopSource* stop) {
  if (!is_multi_joint(cfg))
    throw std::invalid_argument("run_multi(): not a multi-joint configuration");
  return multi_output(run_configured(cfg, {true, true, nullptr, nullptr}, stop));
}

RunOutput run_to_folder(const RunConfig& cfg, const std::string& dir, const StopSource* stop,
                        EngineKind engine) {
  if (is_multi_joint(cfg))
    throw std::invalid_argument("run_to_folder(): a multi-joint configuration needs run_multi()");
  const bool oracle = cfg.controller.derivatives == DerivativeSource::kOracle;
  const int every = cfg.output.decimation;
  const auto n = static_cast<std::size_t>(step_count(cfg.sim) + 1);
  CsvStreamSink csv(dir + "/timeseries.csv", every, oracle);
  MatColumnsSink mat(cfg.output.mat ? every : 0,
                     cfg.output.mat ? n / static_cast<std::size_t>(every) + 1 : 0);
  RunOutput out = single_output(
      run_configured(cfg, {false, true, &csv, cfg.output.mat ? &mat : nullptr, engine}, stop));
  if (out.sim.status.interrupted()) return out;  // nothing is written: the caller was stopped
  FileSet files;
  csv.stage(files);
  if (cfg.output.mat) files.add(dir + "/timeseries.mat", mat.bytes(oracle));
  nlohmann::json j = run_json(cfg, out);
  // --engine simd: the engine the run actually used (absent: the scalar engine, the default).
  if (engine != EngineKind::kScalar) j["engine"] = onerun_engine_note(engine);
  files.add(dir + "/metrics.json", j.dump(2) + "\n");
  files.commit(stop);
  return out;
}

RunSummary run_summary(const RunConfig& cfg, bool keep_spectrum, const StopSource* stop,
                       EngineKind engine) {
  return summary_of(run_configured(cfg, {false, keep_spectrum, nullptr, nullptr, engine}, stop));
}

}  // namespace fxsmc
