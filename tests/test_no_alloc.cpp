// The simulation inner loop (RHS + RK4 step) performs no heap allocation: operator new is
// replaced for this test binary and counted around the loop.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "fxsmc/io/config.hpp"
#include "fxsmc/sim/run.hpp"

#include "support/alloc_counter.hpp"

using fxsmc::test::g_allocs;

namespace fxsmc {
namespace {

TEST(ClosedLoop, InnerLoopDoesNotAllocate) {
  const RunConfig cfg = load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/ffsmc.toml");
  const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  const ClosedLoop<Manipulator, SinusoidReference> loop(plant, cfg.reference, cfg.controller);
  State x = initial_state(cfg);
  BackwardDifference bd(1e-3);
  const long before = g_allocs.load();
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 1e-3;
    const DerivativeEstimate held = bd.push(x[kX1], -std::sin(t), x[kNPlant + kPInt]);
    x = rk4_step([&](double tt, const State& xx) { return loop.rhs(tt, xx, held); }, t, x, 1e-3);
  }
  EXPECT_EQ(g_allocs.load() - before, 0);
  EXPECT_TRUE(x.allFinite());
}

TEST(NoAlloc, CounterSeesAllocations) {
  const long before = g_allocs.load();
  std::vector<double> v(static_cast<std::size_t>(g_allocs.load() % 7 + 3));
  v[0] = 1.0;
  EXPECT_EQ(v[0], 1.0);
  EXPECT_EQ(g_allocs.load() - before, 1);  // the counter itself works
}

}  // namespace
}  // namespace fxsmc
