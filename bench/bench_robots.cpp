// A 10 s run of the 6-DOF PUMA 560 (configs/robots/puma560.toml, computed-torque, h = 1 ms:
// 10 000 steps, 40 000 RHS evaluations) and its cost split (docs/performance.md, robots): the
// whole run, DART's true forward dynamics alone (40 000 calls) and the controllers' model (the
// computed-torque input map: DART's M-hat and h-hat, 40 000 calls). The controllers, observers
// and the engine are the rest.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "fxsmc/io/config.hpp"
#include "fxsmc/plant/urdf_arm.hpp"
#include "fxsmc/study/run.hpp"

using namespace fxsmc;

namespace {

constexpr const char* kPuma = FXSMC_SOURCE_DIR "/configs/robots/puma560.toml";
constexpr int kCalls = 40000;  // 10 s / 1 ms x 4 RK4 stages

void BM_Puma10sRun(benchmark::State& st) {
  const RunConfig cfg = load_config(kPuma);
  for (auto _ : st) {
    const RunSummary s = run_summary(cfg, false);
    benchmark::DoNotOptimize(s.metrics.IAE_e1);
  }
}
BENCHMARK(BM_Puma10sRun)->Unit(benchmark::kMillisecond);

UrdfArm<6> puma_arm() {
  const RunConfig cfg = load_config(kPuma);
  UrdfRobotSpec spec = urdf_robot_spec(cfg);
  const UrdfRobot robot = UrdfRobot::load(spec);
  spec.mass_scale = cfg.urdf.nominal_scale;
  std::vector<UrdfJoint> joints(6);
  return UrdfArm<6>(robot, UrdfRobot::load(spec), joints, UrdfNominal::kComputedTorque);
}

void BM_Puma40kTrueDynamics(benchmark::State& st) {
  const UrdfArm<6> arm = puma_arm();
  Eigen::Matrix<double, 6, 1> q, qd, tau;
  q << 0.1, 0.8, 3.0, 0.2, 0.7, 0.1;
  qd.setConstant(0.5);
  tau.setConstant(1.0);
  for (auto _ : st) {
    for (int k = 0; k < kCalls; ++k) {
      q[0] += 1e-9;
      benchmark::DoNotOptimize(arm.accel(0.0, q, qd, tau));
    }
  }
}
BENCHMARK(BM_Puma40kTrueDynamics)->Unit(benchmark::kMillisecond);

void BM_Puma40kNominalModel(benchmark::State& st) {
  const UrdfArm<6> arm = puma_arm();
  Eigen::Matrix<double, 6, 1> q, qd, v;
  q << 0.1, 0.8, 3.0, 0.2, 0.7, 0.1;
  qd.setConstant(0.5);
  v.setConstant(1.0);
  for (auto _ : st) {
    for (int k = 0; k < kCalls; ++k) {
      q[0] += 1e-9;
      benchmark::DoNotOptimize(arm.input_map(q, qd, v));
    }
  }
}
BENCHMARK(BM_Puma40kNominalModel)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
