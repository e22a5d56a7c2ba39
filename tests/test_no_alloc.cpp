// The engine's inner loop (sim/engine.hpp: sample, evaluate, checks, RK4 step, sinks) performs no
// heap allocation for any system it drives: operator new is replaced for this test binary and
// counted around drive(). The systems and sinks are built (and allocate) before the count.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "fxsmc/core/simd.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/plant/lane_plants.hpp"
#include "fxsmc/sim/multi_loop.hpp"
#include "fxsmc/sim/multi_sampled.hpp"
#include "fxsmc/sim/sampled.hpp"
#include "fxsmc/study/run.hpp"

#include "support/alloc_counter.hpp"

using fxsmc::test::g_allocs;

namespace fxsmc {
namespace {

/// Counts the samples it is handed and stores nothing.
template <int N>
struct CountingSink {
  long samples{0};
  bool ended{false};
  void add(int /*lane*/, const std::array<Signals, N>& s, bool good) {
    if (good && std::isfinite(s[0].u)) ++samples;
  }
  void end(int /*lane*/, const SimStatus& /*st*/) { ended = true; }
};

template <class Sys>
void expect_no_allocation(Sys& sys, const typename Sys::StateVec& x0, const SimSettings& set) {
  CountingSink<Sys::kJoints> sink;
  MetricsSink<Sys::kJoints> met(1, set.step, MetricsSettings{}, true,
                                static_cast<std::size_t>(step_count(set) + 1));
  const long before = g_allocs.load();
  const auto st = drive(sys, x0, set, nullptr, sink, met);
  EXPECT_EQ(g_allocs.load() - before, 0);
  EXPECT_TRUE(st[0].ok()) << st[0].describe();
  EXPECT_EQ(sink.samples, step_count(set) + 1);
  EXPECT_TRUE(sink.ended);
}

SimSettings one_second(const RunConfig& cfg) {
  SimSettings s = cfg.sim;
  s.t_final = 1.0;
  return s;
}

TEST(Engine, ContinuousLoopDoesNotAllocate) {
  const RunConfig cfg = load_config(FXSMC_SOURCE_DIR "/configs/paper/ffsmc.toml");
  const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  ContinuousSystem<Manipulator, SinusoidReference> sys(
      ClosedLoop<Manipulator, SinusoidReference>(plant, cfg.reference, cfg.controller),
      cfg.sim.step, cfg.extras);
  expect_no_allocation(sys, initial_state(cfg), one_second(cfg));
}

TEST(Engine, SampledLoopWithLevantAndSensorDoesNotAllocate) {
  const RunConfig cfg =
      load_config(FXSMC_SOURCE_DIR "/configs/robustness/ffsmc_levant_sampled.toml");
  const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  const State x0 = initial_state(cfg);
  SampledSystem<Manipulator, SinusoidReference> sys(plant, cfg.reference, cfg.controller,
                                                    ctrl_part(x0), cfg.sim, cfg.extras);
  expect_no_allocation(sys, Eigen::Vector2d(x0[kX1], x0[kX2]), one_second(cfg));
}

TEST(Engine, ExpressionPlantLoopDoesNotAllocate) {
  const RunConfig cfg =
      load_config(FXSMC_SOURCE_DIR "/configs/examples/manipulator_expression.toml");
  const ExpressionPlant plant = make_expression_plant(cfg.expression_plant, expression_probe(cfg));
  const ExpressionReference ref = make_expression_reference(cfg.expression_reference, 0.0);
  ContinuousSystem<ExpressionPlant, ExpressionReference> sys(
      ClosedLoop<ExpressionPlant, ExpressionReference>(plant, ref, cfg.controller), cfg.sim.step,
      cfg.extras);
  expect_no_allocation(sys, initial_state(cfg), one_second(cfg));
}

// [plant.truth] (docs/plants.md, "Model error"): the truth's f, g, d(t, x, u) in the same loop.
TEST(Engine, ModelErrorLoopsDoNotAllocate) {
  const RunConfig m = load_config(FXSMC_SOURCE_DIR "/configs/paper/ffsmc.toml",
                                  {"plant.truth.J=0.8", "plant.truth.B=1.5"});
  const Manipulator arm(m.plant, m.controller.gains.c[0]);
  ASSERT_TRUE(arm.has_truth());
  ContinuousSystem<Manipulator, SinusoidReference> sys(
      ClosedLoop<Manipulator, SinusoidReference>(arm, m.reference, m.controller), m.sim.step,
      m.extras);
  expect_no_allocation(sys, initial_state(m), one_second(m));
  const RunConfig e = load_config(FXSMC_SOURCE_DIR "/configs/examples/dc_motor.toml",
                                  {"plant.truth.g=\"1.1*Kt/J\"", "plant.truth.f=\"-(1.2*B/J)*x2\"",
                                   "plant.truth.d=\"0.1*(Kt/J)*u + TL*sin(2*t)/J\""});
  const ExpressionPlant plant = make_expression_plant(e.expression_plant, expression_probe(e));
  ASSERT_TRUE(plant.has_truth());
  const ExpressionReference ref = make_expression_reference(e.expression_reference, 0.0);
  ContinuousSystem<ExpressionPlant, ExpressionReference> esys(
      ClosedLoop<ExpressionPlant, ExpressionReference>(plant, ref, e.controller), e.sim.step,
      e.extras);
  expect_no_allocation(esys, initial_state(e), one_second(e));
}

TEST(Engine, TwoLinkLoopDoesNotAllocate) {
  const RunConfig cfg = load_config(FXSMC_SOURCE_DIR "/configs/examples/two_link.toml");
  const TwoLinkArm arm(cfg.two_link.params, {1e-4, 1e-4});
  using Sys = MultiSystem<TwoLinkArm, SinusoidReference>;
  Sys sys(Sys::Loop(arm, cfg.two_link.reference, {cfg.controller, cfg.controller}), cfg.sim.step);
  Sys::StateVec x = Sys::StateVec::Zero();
  for (int i = 0; i < 2; ++i)
    x.segment<kNx>(Sys::Loop::base(i)) =
        initial_state(cfg.two_link.initial[static_cast<std::size_t>(i)]);
  expect_no_allocation(sys, x, one_second(cfg));
}

// The multi-joint loops with what they allocate at construction: a Levant source and a noisy
// sensor per joint (continuous), and the sampled controllers per joint (MultiSampledSystem).
TEST(Engine, TwoLinkLevantAndSampledLoopsDoNotAllocate) {
  const RunConfig cfg =
      load_config(FXSMC_SOURCE_DIR "/configs/examples/two_link.toml",
                  {"simulation.derivatives=\"levant\"", "measurement.noise=\"gaussian\"",
                   "measurement.noise_std=1e-5",
                   // stated (issue 30: another plant than the paper's): the value it ran with
                   "levant.lipschitz=1e4"});
  const TwoLinkArm arm(cfg.two_link.params, {1e-4, 1e-4});
  using Sys = MultiSystem<TwoLinkArm, SinusoidReference>;
  Sys sys(Sys::Loop(arm, cfg.two_link.reference, {cfg.controller, cfg.controller}), cfg.sim.step,
          cfg.extras.measurement, cfg.extras.levant);
  Sys::StateVec x = Sys::StateVec::Zero();
  std::array<CtrlState, 2> c0;
  Eigen::Vector4d z0;
  for (int i = 0; i < 2; ++i) {
    const State xi = initial_state(cfg.two_link.initial[static_cast<std::size_t>(i)]);
    x.segment<kNx>(Sys::Loop::base(i)) = xi;
    c0[static_cast<std::size_t>(i)] = ctrl_part(xi);
    z0[i] = xi[kX1];
    z0[2 + i] = xi[kX2];
  }
  expect_no_allocation(sys, x, one_second(cfg));

  RunConfig sc = cfg;
  sc.sim.mode = ControllerMode::kSampled;
  using SSys = MultiSampledSystem<TwoLinkArm, SinusoidReference>;
  SSys ssys(arm, sc.two_link.reference, {sc.controller, sc.controller}, c0, sc.sim, sc.extras);
  expect_no_allocation(ssys, z0, one_second(sc));
}

// The batched sampled path (study/batch_kernel.hpp): the lane-templated sampled system, every
// derivative source under both switching modes, each lane's sensor (noise, quantisation) and
// saturation, in SSE2 lanes (the baseline ISA of this binary; the kernels of the other levels are
// the same template).
TEST(Engine, BatchedSampledLoopDoesNotAllocate) {
  using V = BatchPair<xsimd::batch<double, xsimd::sse2>>;
  using L = Lanes<V>;
  constexpr int kW = L::kWidth;
  for (const char* src : {"backward-difference", "observer", "levant", "known-input"}) {
    for (const char* sw : {"explicit", "implicit"}) {
      const RunConfig cfg =
          load_config(FXSMC_SOURCE_DIR "/configs/paper/ffsmc.toml",
                      {"simulation.controller_mode=\"sampled\"",
                       std::string("simulation.derivatives=\"") + src + "\"",
                       "levant.lipschitz=1e4", std::string("simulation.switching=\"") + sw + "\"",
                       "measurement.noise=\"gaussian\"", "measurement.noise_std=1e-6",
                       "measurement.counts_per_rev=1048576", "actuator.u_max=150.0"});
      const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
      const BasicManipulator<V> lanes([&](int) -> const Manipulator& { return plant; });
      const State x0 = initial_state(cfg);
      const SampledControllerConfig scfg =
          sampled_controller_config(cfg.controller, ctrl_part(x0), cfg.sim, cfg.extras);
      const Sensor sensor(cfg.extras.measurement);
      BasicSampledSystem<BasicManipulator<V>, SinusoidReference, V> sys(
          lanes, cfg.reference, [&](int) -> const SampledControllerConfig& { return scfg; },
          [&](int) -> const Sensor& { return sensor; }, [&](int) { return 150.0; },
          samples_per_period(cfg.sim));
      LaneVec<V, 2> x;
      x[0] = V(x0[kX1]);
      x[1] = V(x0[kX2]);
      const SimSettings set = one_second(cfg);
      CountingSink<1> sink;
      MetricsSink<1> met(kW, set.step, MetricsSettings{}, true,
                         static_cast<std::size_t>(step_count(set) + 1));
      const long before = g_allocs.load();
      const auto st = drive(sys, x, set, nullptr, sink, met);
      EXPECT_EQ(g_allocs.load() - before, 0) << src << " / " << sw;
      for (int w = 0; w < kW; ++w) EXPECT_TRUE(st[static_cast<std::size_t>(w)].ok()) << src;
      EXPECT_EQ(sink.samples, kW * (step_count(set) + 1)) << src << " / " << sw;
    }
  }
}

FXSMC_ALLOC_COUNTER_SELF_TEST(NoAlloc)

}  // namespace
}  // namespace fxsmc
