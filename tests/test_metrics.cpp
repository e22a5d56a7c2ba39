#include "fxsmc/metrics/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fxsmc {
namespace {

std::vector<Signals> sampled(double h, double tf, auto&& fill) {
  std::vector<Signals> log;
  for (long k = 0; k <= std::lround(tf / h); ++k) {
    Signals s;
    s.t = static_cast<double>(k) * h;
    fill(s);
    log.push_back(s);
  }
  return log;
}

TEST(Metrics, IaeAndIsvOfKnownSignals) {
  // e1 = sin t on [0, 3]: IAE = 1 - cos 3; u = 2: ISV = 12. Trapezoid error ~ h^2 T/12 max|f''|.
  const double h = 1e-3;
  const auto log = sampled(h, 3.0, [](Signals& s) {
    s.e1 = std::sin(s.t);
    s.u = 2.0;
    s.xtilde1 = -std::exp(-s.t);
  });
  const Metrics m = compute_metrics(log, h, MetricsSettings{});
  EXPECT_NEAR(m.IAE_e1, 1 - std::cos(3.0), 1e-6);
  EXPECT_NEAR(m.ISV_u, 12.0, 1e-9);
  EXPECT_NEAR(m.IAE_xtilde1, 1 - std::exp(-3.0), 1e-6);
}

TEST(Metrics, ConvergenceTimeIsFirstTimeAfterWhichErrorStaysInside) {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5};
  EXPECT_EQ(*convergence_time(t, {5, 0.5, 0.001, 0.5, 0.001, 0.0}, 0.01), 4.0);
  EXPECT_EQ(*convergence_time(t, {0, 0, 0, 0, 0, 0}, 0.01), 0.0);
  EXPECT_FALSE(convergence_time(t, {0, 0, 0, 0, 0, 1}, 0.01).has_value());
}

TEST(Metrics, ChatteringIndexSmallForSineLargeForSquare) {
  const double h = 1e-3;
  std::vector<double> sine, square;
  for (int k = 0; k < 10000; ++k) {
    const double t = k * h;
    sine.push_back(std::sin(2 * std::numbers::pi * t));
    // a 250 Hz square wave of the same amplitude (switching every 2 samples)
    square.push_back((k / 2) % 2 == 0 ? 1.0 : -1.0);
  }
  const ChatterIndex cs = chatter_index(sine, h, 50.0);
  const ChatterIndex cq = chatter_index(square, h, 50.0);
  EXPECT_NEAR(cs.tv_per_s, 4.0, 0.01);  // a 1 Hz unit sine travels 4 per second
  EXPECT_LT(cs.hf_share, 1e-6);
  EXPECT_GT(cq.hf_share, 0.99);
  EXPECT_GT(cq.tv_per_s, 100 * cs.tv_per_s);
}

}  // namespace
}  // namespace fxsmc
