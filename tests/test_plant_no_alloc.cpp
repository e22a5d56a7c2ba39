// The inner loop (RHS + RK4 step) of an expression plant and of the two-link arm performs no
// heap allocation: operator new is replaced for this test binary and counted around the loop.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "fxsmc/io/config.hpp"
#include "fxsmc/sim/run.hpp"

#include "support/alloc_counter.hpp"

using fxsmc::test::g_allocs;

namespace fxsmc {
namespace {

TEST(ExpressionPlantLoop, DoesNotAllocate) {
  const RunConfig cfg =
      load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/examples/manipulator_expression.toml");
  const ExpressionPlant plant = make_expression_plant(cfg.expression_plant, expression_probe(cfg));
  const ExpressionReference ref = make_expression_reference(cfg.expression_reference, 0.0);
  const ClosedLoop<ExpressionPlant, ExpressionReference> loop(plant, ref, cfg.controller);
  State x = initial_state(cfg);
  BackwardDifference bd(1e-3);
  const long before = g_allocs.load();
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 1e-3;
    const DerivativeEstimate held = bd.push(x[kX1], loop.reference()(t).x2d, x[kNPlant + kPInt]);
    x = rk4_step([&](double tt, const State& xx) { return loop.rhs(tt, xx, held); }, t, x, 1e-3);
  }
  EXPECT_EQ(g_allocs.load() - before, 0);
  EXPECT_TRUE(x.allFinite());
}

TEST(TwoLinkLoop, DoesNotAllocate) {
  const RunConfig cfg =
      load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/examples/two_link.toml");
  const TwoLinkArm arm(cfg.two_link.params, {1e-4, 1e-4});
  using Loop = MultiClosedLoop<TwoLinkArm, SinusoidReference>;
  const Loop loop(arm, cfg.two_link.reference, {cfg.controller, cfg.controller});
  Loop::MState x = Loop::MState::Zero();
  for (int i = 0; i < 2; ++i)
    x.segment<kNx>(Loop::base(i)) =
        initial_state(cfg.two_link.initial[static_cast<std::size_t>(i)]);
  BackwardDifference b0(1e-3), b1(1e-3);
  const long before = g_allocs.load();
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 1e-3;
    const Loop::Held held{
        b0.push(x[kX1], loop.reference(0)(t).x2d, x[kNPlant + kPInt]),
        b1.push(x[kNx + kX1], loop.reference(1)(t).x2d, x[kNx + kNPlant + kPInt])};
    x = rk4_step([&](double tt, const Loop::MState& xx) { return loop.rhs(tt, xx, held); }, t, x,
                 1e-3);
  }
  EXPECT_EQ(g_allocs.load() - before, 0);
  EXPECT_TRUE(x.allFinite());
}

}  // namespace
}  // namespace fxsmc
