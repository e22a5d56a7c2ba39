#include "fxsmc/sim/rk4.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

namespace fxsmc {
namespace {

using V1 = Eigen::Matrix<double, 1, 1>;
using V2 = Eigen::Matrix<double, 2, 1>;

// x' = 3t^2 + 2t + 1 has x(t) = t^3 + t^2 + t: RK4 is Simpson's rule in t, exact for cubics.
TEST(Rk4, ExactForCubicInTime) {
  const auto f = [](double t, const V1&) { return V1(3 * t * t + 2 * t + 1); };
  V1 x = V1::Zero();
  const double h = 0.25;
  for (int k = 0; k < 8; ++k) x = rk4_step(f, k * h, x, h);
  const double t = 2.0;
  EXPECT_NEAR(x[0], t * t * t + t * t + t, 16 * std::numeric_limits<double>::epsilon() * 14.0);
}

double harmonic_error(double h) {
  // x'' = -x, x(0) = 1, x'(0) = 0 -> x = cos t; integrate to t = 2 with t_k = k h.
  const auto f = [](double, const V2& x) { return V2(x[1], -x[0]); };
  V2 x(1.0, 0.0);
  const long n = std::lround(2.0 / h);
  for (long k = 0; k < n; ++k) x = rk4_step(f, static_cast<double>(k) * h, x, h);
  return std::abs(x[0] - std::cos(2.0));
}

// Observed order: error(h)/error(h/2) ~ 2^4 = 16 (odeint's halving check), accepted in [14, 18].
TEST(Rk4, FourthOrderOnHarmonicOscillator) {
  for (double h : {0.1, 0.05, 0.025}) {
    const double ratio = harmonic_error(h) / harmonic_error(h / 2);
    EXPECT_GT(ratio, 14.0) << "h = " << h;
    EXPECT_LT(ratio, 18.0) << "h = " << h;
  }
}

TEST(Euler, FirstOrderOnHarmonicOscillator) {
  const auto err = [](double h) {
    const auto f = [](double, const V2& x) { return V2(x[1], -x[0]); };
    V2 x(1.0, 0.0);
    const long n = std::lround(2.0 / h);
    for (long k = 0; k < n; ++k) x = euler_step(f, static_cast<double>(k) * h, x, h);
    return std::abs(x[0] - std::cos(2.0));
  };
  const double ratio = err(0.001) / err(0.0005);
  EXPECT_GT(ratio, 1.8);
  EXPECT_LT(ratio, 2.2);
}

TEST(Rk4, ParseNames) {
  Integrator i{};
  EXPECT_TRUE(parse_integrator("rk4", i));
  EXPECT_EQ(i, Integrator::kRk4);
  EXPECT_TRUE(parse_integrator("euler", i));
  EXPECT_EQ(i, Integrator::kEuler);
  EXPECT_FALSE(parse_integrator("ode45", i));
}

}  // namespace
}  // namespace fxsmc
