#include "run_urdf.hpp"

#include <fmt/format.h>

#include <utility>

#include "drive_arm.hpp"
#include "fxsmc/control/bounds.hpp"
#include "fxsmc/core/error.hpp"

namespace fxsmc {

std::vector<UrdfJoint> urdf_joints(const RunConfig& cfg, const UrdfRobot& robot) {
  const UrdfConfig& u = cfg.urdf;
  std::vector<UrdfJoint> js(static_cast<std::size_t>(robot.dofs()));
  for (int i = 0; i < robot.dofs(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    UrdfJoint& j = js[k];
    j.damping = urdf_at(u.damping, i, robot.urdf_damping()[k]);
    j.coulomb = urdf_at(u.coulomb, i, robot.urdf_friction()[k]);
    if (!u.tau_d.empty()) {
      j.tau_d = Expr(u.tau_d[k], {"t", fmt::format("q_{}", i + 1), fmt::format("dq_{}", i + 1)},
                     cfg.expression_plant.constants);
      j.has_tau_d = true;
    }
    if (!u.delta1.empty()) {
      j.delta1 = Expr(u.delta1[k], {"t", "x1", "xhat2"}, cfg.expression_plant.constants);
      j.has_delta1 = true;
    }
    if (!u.delta2.empty()) {
      j.delta2 = Expr(u.delta2[k], {"t", "x1", "xhat2"}, cfg.expression_plant.constants);
      j.has_delta2 = true;
    }
    j.eta = urdf_at(u.eta, i, j.eta);
    j.d_dot_bound = urdf_at(u.d_dot_bound, i, j.d_dot_bound);
    j.nominal_q = urdf_at(u.nominal_q, i, j.nominal_q);
    j.c1 = cfg.controller.gains.c[0];
    j.lower = robot.urdf_lower()[k];
    j.upper = robot.urdf_upper()[k];
    if (u.limits == UrdfLimits::kSpring) {
      j.limit_k = u.limit_stiffness;
      j.limit_b = u.limit_damping;
    }
  }
  return js;
}

namespace {

/// The arm of cfg with N joints, one controller per joint ([gains] for every joint, the common
/// method and derivative source), driven into `sinks`; jbar and damping receive the nominal
/// models' Jbar_i and B_i.
template <int N, class... Sinks>
SimStatus drive_urdf(const RunConfig& cfg, const UrdfRobot& robot, const StopSource* stop,
                     std::vector<double>& jbar, std::vector<double>& damping, Sinks&... sinks) {
  using Arm = UrdfArm<N>;
  UrdfRobotSpec ns = urdf_robot_spec(cfg);
  ns.mass_scale = cfg.urdf.nominal_scale;
  const Arm arm(robot, UrdfRobot::load(ns), urdf_joints(cfg, robot), cfg.urdf.nominal);
  std::array<ControllerConfig, N> cc;
  std::array<SinusoidReference, N> refs;
  std::array<State, N> x0;
  for (int i = 0; i < N; ++i) {
    const RunConfig jc = joint_config(cfg, i);
    cc[static_cast<std::size_t>(i)] = cfg.controller;
    refs[static_cast<std::size_t>(i)] = jc.reference;
    x0[static_cast<std::size_t>(i)] = initial_state(jc.initial);
    jbar.push_back(arm.nominal_inertia(i));
    damping.push_back(arm.joint(i).damping);
  }
  return drive_arm(arm, refs, cc, x0, cfg, stop, sinks...);
}

/// Calls f(std::integral_constant<int, N>) for the robot's joint count N.
template <class F, int... I>
auto with_joint_count(int n, F&& f, std::integer_sequence<int, I...> /*unused*/) {
  using R = decltype(f(std::integral_constant<int, 1>{}));
  R out{};
  const bool hit =
      ((n == I + 1 ? (out = f(std::integral_constant<int, I + 1>{}), true) : false) || ...);
  if (!hit) {
    throw ConfigError({Violation{"plant.joints", fmt::format("({} joints)", n),
                                 fmt::format("controls more than {} joints", kMaxUrdfJoints), ""}});
  }
  return out;
}
template <class F>
auto with_joint_count(int n, F&& f) {
  return with_joint_count(n, std::forward<F>(f), std::make_integer_sequence<int, kMaxUrdfJoints>{});
}

}  // namespace

std::vector<UrdfJointModel> urdf_joint_models(const RunConfig& cfg) {
  const UrdfRobot robot = UrdfRobot::load(urdf_robot_spec(cfg));
  return with_joint_count(robot.dofs(), [&](auto nc) {
    constexpr int kN = decltype(nc)::value;
    UrdfRobotSpec ns = urdf_robot_spec(cfg);
    ns.mass_scale = cfg.urdf.nominal_scale;
    const UrdfArm<kN> arm(robot, UrdfRobot::load(ns), urdf_joints(cfg, robot), cfg.urdf.nominal);
    std::vector<UrdfJointModel> m;
    m.reserve(static_cast<std::size_t>(kN));
    for (int i = 0; i < kN; ++i) m.push_back(arm.model(i));
    return m;
  });
}

MultiRunOutput run_multi_urdf(const RunConfig& cfg, const StopSource* stop) {
  const UrdfRobot robot = UrdfRobot::load(urdf_robot_spec(cfg));
  return with_joint_count(robot.dofs(), [&](auto nc) {
    constexpr int kN = decltype(nc)::value;
    const auto n = static_cast<std::size_t>(step_count(cfg.sim) + 1);
    LogSink<kN> log(1, n);
    MetricsSink<kN> met(1, cfg.sim.step, cfg.metrics, true, n);
    MultiRunOutput out;
    out.sim.step = cfg.sim.step;
    out.sim.status =
        drive_urdf<kN>(cfg, robot, stop, out.nominal_inertia, out.nominal_damping, log, met);
    for (int i = 0; i < kN; ++i) {
      out.sim.logs.push_back(std::move(log.log(0, i)));
      out.metrics.push_back(met.metrics(0, i));
      out.bounds.push_back(compute_bounds(cfg.controller.method, cfg.controller.gains));
    }
    return out;
  });
}

RunSummary run_summary_urdf(const RunConfig& cfg, bool keep_spectrum, const StopSource* stop) {
  const UrdfRobot robot = UrdfRobot::load(urdf_robot_spec(cfg));
  return with_joint_count(robot.dofs(), [&](auto nc) {
    constexpr int kN = decltype(nc)::value;
    const auto n = keep_spectrum ? static_cast<std::size_t>(step_count(cfg.sim) + 1) : 0;
    MetricsSink<kN> met(1, cfg.sim.step, cfg.metrics, keep_spectrum, n);
    RunSummary out;
    std::vector<double> jbar, damping;
    out.status = drive_urdf<kN>(cfg, robot, stop, jbar, damping, met);
    for (int i = 0; i < kN; ++i) out.joints.push_back(met.metrics(0, i));
    out.metrics = out.joints.front();
    return out;
  });
}

}  // namespace fxsmc
