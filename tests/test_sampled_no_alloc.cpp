// The SampledController's update path (and the Sensor) performs no heap allocation: operator new
// is replaced for this test binary and counted around 10000 updates per derivative source.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/plant/manipulator.hpp"
#include "fxsmc/sim/measurement.hpp"
#include "fxsmc/sim/rk4.hpp"

#include "support/alloc_counter.hpp"

using fxsmc::test::g_allocs;

namespace fxsmc {
namespace {

TEST(SampledController, UpdateDoesNotAllocate) {
  const ManipulatorParams mp{};
  const ManipulatorModel model(mp, 1e-4);
  MeasurementParams sp;
  sp.noise = NoiseKind::kGaussian;
  sp.noise_std = 1e-6;          // mild, so that every source stays finite (backward differences
  sp.counts_per_rev = 1 << 20;  // diverge with a 4096-count encoder, docs/robustness.md)
  // (no delay here: a one-sample delay makes the backward-difference loop diverge,
  // docs/robustness.md; the delay line is counted on its own below)
  for (DerivativeSource src : {DerivativeSource::kBackwardDifference, DerivativeSource::kObserver,
                               DerivativeSource::kLevant}) {
    SampledControllerConfig cfg;
    cfg.controller.derivatives = src;
    cfg.sample_time = 1e-3;
    cfg.initial[kXh1] = 0.0;
    SampledController<ManipulatorModel, SinusoidReference> ctrl(cfg, model, SinusoidReference{});
    Sensor sensor(sp);
    static_assert(noexcept(ctrl.update(0.0, 0.0)));
    const long before = g_allocs.load();
    const Manipulator plant(mp, 1e-4);
    Eigen::Vector2d x(2.0, -1.0);
    double acc = 0.0;
    for (int k = 0; k < 10000; ++k) {
      const double t = k * 1e-3;
      const double u = ctrl.update(t, sensor.sample(x[0]));
      acc += u;
      x = rk4_step(
          [&](double tt, const Eigen::Vector2d& z) {
            return Eigen::Vector2d(z[1], plant.accel(tt, z[0], z[1], u));
          },
          t, x, 1e-3);
    }
    EXPECT_EQ(g_allocs.load() - before, 0) << to_string(src);
    EXPECT_TRUE(std::isfinite(acc)) << to_string(src);
  }
}

TEST(Sensor, SampleDoesNotAllocate) {
  MeasurementParams sp;
  sp.noise = NoiseKind::kGaussian;
  sp.noise_std = 1e-4;
  sp.counts_per_rev = 4096;
  sp.delay_samples = 3;
  Sensor s(sp);
  double acc = 0.0;
  const long before = g_allocs.load();
  for (int k = 0; k < 10000; ++k) acc += s.sample(std::sin(1e-3 * k));
  EXPECT_EQ(g_allocs.load() - before, 0);
  EXPECT_TRUE(std::isfinite(acc));
}

FXSMC_ALLOC_COUNTER_SELF_TEST(NoAlloc)

}  // namespace
}  // namespace fxsmc
