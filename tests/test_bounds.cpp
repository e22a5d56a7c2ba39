#include "fxsmc/control/bounds.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "fxsmc/core/math.hpp"
#include "fxsmc/sim/rk4.hpp"

namespace fxsmc {
namespace {

using V1 = Eigen::Matrix<double, 1, 1>;

// Settling time of y' = -alpha y^a - beta y^b from y0, simulated with RK4 on an adaptive step
// h_k = min(h_max, 0.02 |y| / |y'|) (the system is stiff for large |y|); stops at |y| <= tol.
double settle(double alpha, double a, double beta, double b, double y0, double h_max, double tol) {
  const auto f = [&](double, const V1& y) {
    return V1(-alpha * sig(y[0], a) - beta * sig(y[0], b));
  };
  V1 y(y0);
  double t = 0;
  while (std::abs(y[0]) > tol) {
    const double h = std::min(h_max, 0.02 * std::abs(y[0]) / std::abs(f(t, y)[0]));
    y = rk4_step(f, t, y, h);
    t += h;
  }
  return t;
}

TEST(Bounds, ExactBoundIsPiForTheIssueCase) {
  // y' = -y^0.5 - y^1.5: integral of dy/(y^0.5 + y^1.5) over (0, inf) = pi.
  EXPECT_NEAR(exact_fixed_time_bound(1, 0.5, 1, 1.5), std::numbers::pi, 1e-14);
}

TEST(Bounds, ExactBoundMatchesQuadrature) {
  // Composite Simpson in s = ln y over [-L, L] plus the leading-order tails
  // y_lo^(1-a)/(alpha (1-a)) and y_hi^(1-b)/(beta (b-1)); exponents near 1 (101/103) need large L.
  const auto quad = [](double alpha, double a, double beta, double b) {
    const int n = 2000000;
    const double L = 3000, hs = 2 * L / n;
    double acc = 0;
    for (int i = 0; i <= n; ++i) {
      const double s = -L + i * hs;
      // y / (alpha y^a + beta y^b) = 1 / (alpha e^{(a-1)s} + beta e^{(b-1)s}), no overflow
      const double g = 1.0 / (alpha * std::exp((a - 1) * s) + beta * std::exp((b - 1) * s));
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      acc += w * g;
    }
    const double tails =
        std::exp((1 - a) * -L) / (alpha * (1 - a)) + std::exp((1 - b) * L) / (beta * (b - 1));
    return acc * hs / 3 + tails;
  };
  for (const auto& [al, a, be, b] : {std::array<double, 4>{1, 0.5, 1, 1.5},
                                     {7, 101.0 / 103, 7, 105.0 / 103},
                                     {0.3, 0.2, 2.0, 3.0},
                                     {1e-4, 0.5, 8.7e-5, 1.1}}) {
    const double exact = exact_fixed_time_bound(al, a, be, b);
    // relative 1e-6: Simpson error (h_s = 3e-3) and the tail approximation are far below it
    EXPECT_NEAR(quad(al, a, be, b) / exact, 1.0, 1e-6) << al << " " << a << " " << be << " " << b;
  }
}

TEST(Bounds, Lemma4SystemSettlesInsideItsBoundFromSeveralInitialConditions) {
  // y' = -alpha y^(p/q) - beta y^(m/n) with p/q = 1/3, m/n = 5/3.
  const double alpha = 2, beta = 3;
  const OddRatio pq{1, 3}, mn{5, 3};
  const double printed = eq7_bound_as_printed(alpha, pq, beta, mn);
  const double corrected = eq7_bound_corrected(alpha, pq, beta, mn);
  const double exact = exact_fixed_time_bound(alpha, pq.value(), beta, mn.value());
  EXPECT_LE(exact, corrected);
  double prev = 0;
  for (double y0 : {-1e6, -10.0, 0.1, 1.0, 100.0, 1e6}) {
    const double ts = settle(alpha, pq.value(), beta, mn.value(), y0, 1e-3, 1e-9);
    EXPECT_LE(ts, exact) << "y0 = " << y0;
    EXPECT_LE(ts, printed) << "y0 = " << y0;
    if (y0 > 0) {
      EXPECT_GE(ts, prev);  // grows with |y0| but never past the bound
      prev = ts;
    }
  }
}

TEST(Bounds, Eq7AsPrintedCanBeViolated) {
  // eq. (7) pairs 1/alpha with m/(m-n) and 1/beta with q/(q-p); integrating eq. (6) gives
  // 1/(alpha (1-p/q)) + 1/(beta (m/n-1)). With p/q = 19/21, m/n = 5/3, alpha = 1, beta = 100:
  // printed = (1)(5/2) + (1/100)(21/2) = 2.605 s, below the exact sup (6.06 s), and a
  // simulation from y0 = 1e3 exceeds it.
  const OddRatio pq{19, 21}, mn{5, 3};
  const double alpha = 1, beta = 100;
  const double printed = eq7_bound_as_printed(alpha, pq, beta, mn);
  const double exact = exact_fixed_time_bound(alpha, pq.value(), beta, mn.value());
  EXPECT_NEAR(printed, 2.5 + 0.105, 1e-12);
  EXPECT_GT(exact, printed);
  const double ts = settle(alpha, pq.value(), beta, mn.value(), 1e3, 1e-3, 1e-9);
  EXPECT_GT(ts, printed);  // eq. (7) as printed is not an upper bound here
  EXPECT_LE(ts, exact);
  EXPECT_LE(ts, eq7_bound_corrected(alpha, pq, beta, mn));
}

TEST(Bounds, SimulationApproachesTheExactBoundFromBelow) {
  const double exact = exact_fixed_time_bound(1, 0.5, 1, 1.5);
  double prev = 0;
  for (double y0 : {1e1, 1e3, 1e5, 1e7}) {
    const double ts = settle(1, 0.5, 1, 1.5, y0, 1e-3, 1e-9);
    EXPECT_LT(ts, exact);
    EXPECT_GT(ts, prev);
    prev = ts;
  }
  // from y0 = 1e7 the missing tail is 2/sqrt(1e7) ~ 6e-4 s, plus ~2 sqrt(1e-9) below tol
  EXPECT_GT(prev, exact - 2e-3);
}

TEST(Bounds, PaperTable1Ffsmc) {
  Gains g;  // Table 1, FFSMC column (the defaults)
  const Bounds b = compute_bounds(Method::kFfsmc, g);
  EXPECT_DOUBLE_EQ(b.omega1, 1e-4);
  EXPECT_EQ(b.omega1_from, "c2");
  EXPECT_NEAR(b.rho3, std::pow(4.0, -0.1) * 1e-4, 1e-18);
  // T1 = 1/(1e-4 * 0.5) + 1/(4^-0.1 1e-4 * 0.1), Lemma 3
  EXPECT_NEAR(b.T1, 2e4 + 1.0 / (std::pow(4.0, -0.1) * 1e-5), 1e-6);
  // eq. (24) term for a = b = 7: (1/7)(105/2) + (1/7)(103/2)
  EXPECT_NEAR(b.T2_terms[0], (105.0 / 2 + 103.0 / 2) / 7, 1e-12);
  EXPECT_NEAR(b.T, b.T1 + b.T2, 1e-9);
  EXPECT_LT(b.T1_exact, b.T1);
  EXPECT_FALSE(compute_bounds(Method::kFtsmc, g).applicable);
}

}  // namespace
}  // namespace fxsmc

namespace fxsmc {
namespace {

TEST(Bounds, DirectIntegrationOfEq6MatchesTheClosedFormAndGrowsWithY0) {
  // y' = -y^0.5 - y^1.5 from y0: T(y0) = 2 atan(sqrt(y0)) (substitute y = v^2), sup = pi.
  for (double y0 : {0.01, 1.0, 100.0, 1e6}) {
    EXPECT_NEAR(settling_time_quadrature(1, 0.5, 1, 1.5, y0), 2 * std::atan(std::sqrt(y0)), 1e-9)
        << y0;
  }
  EXPECT_NEAR(settling_time_quadrature(1, 0.5, 1, 1.5, HUGE_VAL), std::numbers::pi, 1e-9);
  // Table 1 exponents (101/103, 105/103): the integral equals the closed-form sup
  const double a = 101.0 / 103, b = 105.0 / 103;
  EXPECT_NEAR(settling_time_quadrature(7, a, 7, b, HUGE_VAL) / exact_fixed_time_bound(7, a, 7, b),
              1.0, 1e-8);
  EXPECT_LT(settling_time_quadrature(7, a, 7, b, 1e3), settling_time_quadrature(7, a, 7, b, 1e6));
}

}  // namespace
}  // namespace fxsmc
