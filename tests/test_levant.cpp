// Levant's robust exact differentiator (control/levant.hpp): coefficients from the recursive
// table, finite-time exactness without noise, the accuracy laws of Levant (2003) in tau and in the
// noise bound eps, and the closed-loop derivative source's q' rule.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "fxsmc/control/levant.hpp"
#include "fxsmc/core/error.hpp"
#include "support/compare.hpp"

namespace fxsmc {
namespace {

using test::near;

// f = sin t + 0.5 cos(2 t): |f'''| <= 1 + 4 = 5, so L = 6 is admissible.
double f0(double t) { return std::sin(t) + 0.5 * std::cos(2.0 * t); }
double f1(double t) { return std::cos(t) - std::sin(2.0 * t); }
double f2(double t) { return -std::sin(t) - 2.0 * std::cos(2.0 * t); }
constexpr double kL = 6.0;

struct Err {
  double e1{0}, e2{0};
  double t_conv1{-1};  // first time after which |z1 - f'| <= 1e-2 stays true
};

/// Runs the order-2 differentiator on f (+ uniform noise of bound eps) with period tau; max errors
/// over t in [t_from, t_end]; z(i) after the update at t_k estimates f^(i)(t_k + tau).
Err run(double tau, double eps, double t_from, double t_end, LevantDiscretisation disc,
        unsigned seed = 7) {
  LevantParams p;
  p.order = 2;
  p.lipschitz = kL;
  p.discretisation = disc;
  LevantDifferentiator d(p, tau);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> noise(-eps, eps);
  Err e;
  const long n = std::lround(t_end / tau);
  double last_bad = 0.0;
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * tau;
    d.update(f0(t) + (eps > 0 ? noise(rng) : 0.0));
    const double tn = t + tau;
    const double a1 = std::abs(d.z(1) - f1(tn)), a2 = std::abs(d.z(2) - f2(tn));
    if (a1 > 1e-2) last_bad = tn;
    if (tn >= t_from) {
      e.e1 = std::max(e.e1, a1);
      e.e2 = std::max(e.e2, a2);
    }
  }
  e.t_conv1 = last_bad;
  return e;
}

TEST(Levant, CoefficientsAreTheNonRecursiveImageOfLevants2003Table) {
  // n = 2 from lambda_2 = 2, lambda_1 = 1.5, lambda_0 = 1.1: k0 = lambda_2,
  // k1 = lambda_1 lambda_2^(1/2), k2 = lambda_0.
  EXPECT_TRUE(near(LevantDifferentiator::coefficient(2, 0), 2.0, 1e-15));
  EXPECT_TRUE(near(LevantDifferentiator::coefficient(2, 1), 1.5 * std::sqrt(2.0), 1e-14));
  EXPECT_TRUE(near(LevantDifferentiator::coefficient(2, 2), 1.1, 1e-15));
  // n = 1 (super-twisting): k0 = lambda_1 = 1.5, k1 = lambda_0 = 1.1.
  EXPECT_TRUE(near(LevantDifferentiator::coefficient(1, 0), 1.5, 1e-15));
  EXPECT_TRUE(near(LevantDifferentiator::coefficient(1, 1), 1.1, 1e-15));
  // n = 3: k1 = lambda_2 lambda_3^(2/3).
  EXPECT_TRUE(near(LevantDifferentiator::coefficient(3, 1), 2.0 * std::pow(3.0, 2.0 / 3.0), 1e-14));
}

TEST(Levant, RejectsBadParameters) {
  LevantParams p;
  p.order = 0;
  EXPECT_THROW(LevantDifferentiator(p, 1e-3), ConfigError);
  p.order = 6;
  EXPECT_THROW(LevantDifferentiator(p, 1e-3), ConfigError);
  p.order = 2;
  p.lipschitz = 0.0;
  EXPECT_THROW(LevantDifferentiator(p, 1e-3), ConfigError);
  p.lipschitz = 1.0;
  EXPECT_THROW(LevantDifferentiator(p, 0.0), ConfigError);
  p.order = 1;
  EXPECT_THROW(LevantSource(p, 1e-3), ConfigError);  // s2 needs x1''
}

TEST(Levant, ExactInFiniteTimeWithoutNoise) {
  // Starts with z1 = z2 = 0 while f'(0) = 1, f''(0) = -2: converges in finite time, afterwards
  // the error is the discretisation floor: homogeneous mu L tau^2 for f' (tau = 1e-4: < 1e-5);
  // explicit Euler drops the tau^2/2 z2 term of z0, an O(tau) error in f' (< 1e-3).
  for (auto disc : {LevantDiscretisation::kEuler, LevantDiscretisation::kHomogeneous}) {
    const Err e = run(1e-4, 0.0, 5.0, 20.0, disc);
    EXPECT_LT(e.t_conv1, 5.0) << to_string(disc);
    EXPECT_LT(e.e1, disc == LevantDiscretisation::kHomogeneous ? 1e-5 : 1e-3) << to_string(disc);
    EXPECT_LT(e.e2, 1e-2) << to_string(disc);
  }
}

TEST(Levant, DiscretisationErrorScalesAsTauToTheNPlusOneMinusI) {
  // Levant (2003): |z_i - f^(i)| <= mu_i L tau^(n+1-i): slope 2 for f', 1 for f'' (n = 2), kept
  // by the homogeneous discretisation (Livne & Levant 2014). Explicit Euler loses the tau^2/2 z2
  // term in z0, so its f' error is O(tau): slope 1.
  for (auto disc : {LevantDiscretisation::kEuler, LevantDiscretisation::kHomogeneous}) {
    const Err a = run(1e-3, 0.0, 10.0, 30.0, disc);
    const Err b = run(1e-4, 0.0, 10.0, 30.0, disc);
    const double s1 = std::log10(a.e1 / b.e1), s2 = std::log10(a.e2 / b.e2);
    const double s1_law = disc == LevantDiscretisation::kHomogeneous ? 2.0 : 1.0;
    EXPECT_TRUE(near(s1, s1_law, 0.5)) << to_string(disc) << " e1 " << a.e1 << " -> " << b.e1;
    EXPECT_TRUE(near(s2, 1.0, 0.5)) << to_string(disc) << " e2 " << a.e2 << " -> " << b.e2;
  }
}

TEST(Levant, NoiseErrorScalesAsEpsToTheTwoThirdsAndOneThird) {
  // Noise-dominated regime ((eps/L)^(1/3) >> tau): |z1 - f'| ~ L^(1/3) eps^(2/3) and
  // |z2 - f''| ~ L^(2/3) eps^(1/3). Fitted log-log slope over eps = 1e-8 .. 1e-5 must be within
  // 0.12 of 2/3 and 1/3; the constant (error / law) must be of order one (0.05 .. 20).
  const std::vector<double> eps = {1e-8, 1e-7, 1e-6, 1e-5};
  std::vector<double> lx, l1, l2;
  for (double e : eps) {
    const Err r = run(1e-5, e, 10.0, 20.0, LevantDiscretisation::kHomogeneous);
    lx.push_back(std::log10(e));
    l1.push_back(std::log10(r.e1));
    l2.push_back(std::log10(r.e2));
    const double c1 = r.e1 / (std::cbrt(kL) * std::pow(e, 2.0 / 3.0));
    const double c2 = r.e2 / (std::pow(kL, 2.0 / 3.0) * std::cbrt(e));
    EXPECT_GT(c1, 0.05) << e;
    EXPECT_LT(c1, 20.0) << e;
    EXPECT_GT(c2, 0.05) << e;
    EXPECT_LT(c2, 20.0) << e;
  }
  const auto slope = [&](const std::vector<double>& y) {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < lx.size(); ++i) {
      mx += lx[i];
      my += y[i];
    }
    mx /= static_cast<double>(lx.size());
    my /= static_cast<double>(lx.size());
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < lx.size(); ++i) {
      sxy += (lx[i] - mx) * (y[i] - my);
      sxx += (lx[i] - mx) * (lx[i] - mx);
    }
    return sxy / sxx;
  };
  EXPECT_TRUE(near(slope(l1), 2.0 / 3.0, 0.12));
  EXPECT_TRUE(near(slope(l2), 1.0 / 3.0, 0.12));
}

TEST(Levant, HomogeneousStepsMatchTheFormulaByHand) {
  // Livne & Levant (2014) discretisation, written out by hand for n = 2, L = 1.
  LevantParams p;
  p.order = 2;
  p.lipschitz = 1.0;
  const double tau = 0.01;
  LevantDifferentiator d(p, tau);
  d.reset(1.0);
  d.update(1.0);  // e = 0: z0 <- 1 + tau*0 + tau^2/2*0, z1 <- 0, z2 <- -k2 L sign(0) = 0
  EXPECT_TRUE(near(d.z(0), 1.0, 1e-15));
  EXPECT_TRUE(near(d.z(1), 0.0, 1e-15));
  EXPECT_TRUE(near(d.z(2), 0.0, 1e-15));
  // One step from e = z0 - f = 0.5 by hand (n = 2, L = 1, homogeneous):
  d.update(0.5);
  const double k0 = 2.0, k1 = 1.5 * std::sqrt(2.0), k2 = 1.1, e = 0.5;
  EXPECT_TRUE(near(d.z(0), 1.0 - tau * k0 * std::pow(e, 2.0 / 3.0), 1e-15));
  EXPECT_TRUE(near(d.z(1), 0.0 - tau * k1 * std::pow(e, 1.0 / 3.0), 1e-15));
  EXPECT_TRUE(near(d.z(2), 0.0 - tau * k2, 1e-15));
  // Next step includes the Taylor terms tau z1 + tau^2/2 z2 in z0 and tau z2 in z1.
  const double z0 = d.z(0), z1 = d.z(1), z2 = d.z(2);
  d.update(z0);  // e = 0
  EXPECT_TRUE(near(d.z(0), z0 + tau * z1 + 0.5 * tau * tau * z2, 1e-15));
  EXPECT_TRUE(near(d.z(1), z1 + tau * z2, 1e-15));
  EXPECT_TRUE(near(d.z(2), z2, 1e-15));
}

TEST(Levant, SourceDifferentiatesWEqualsE1MinusIntIntP) {
  // q' = W'' with W = (x1 - x1d) - PP, PP = int P dt by the trapezoid rule; outputs z(k) before
  // the update with the sample at t_k. Steps written out by hand (n = 2, L_q = 100, homogeneous).
  LevantParams p;
  p.order = 2;
  p.lipschitz = 1e4;
  p.lipschitz_q = 100.0;
  const double h = 1e-3;
  LevantSource src(p, h);
  const DerivativeEstimate e0 = src.push(0.2, 0.1, 5.0);  // W0 = 0.1: reset, e = 0, no change
  EXPECT_EQ(e0.q_dot, 0.0);
  EXPECT_EQ(e0.x1_dot, 0.0);  // z(0) = (x1_0, 0, 0)
  EXPECT_EQ(src.q_differentiator().z(0), 0.1);
  const DerivativeEstimate e1 = src.push(0.2, 0.1, 5.004);  // PP = h/2 (5 + 5.004)
  EXPECT_EQ(e1.q_dot, 0.0);
  const double w1 = 0.1 - 0.5 * h * (5.0 + 5.004), e = 0.1 - w1;
  const double k0 = 2.0, k2 = 1.1;
  EXPECT_TRUE(near(src.q_differentiator().z(0),
                   0.1 - h * k0 * std::cbrt(100.0) * std::pow(e, 2.0 / 3.0), 1e-14));
  EXPECT_TRUE(near(src.q_differentiator().z(2), -h * k2 * 100.0, 1e-14));
  const DerivativeEstimate e2 = src.push(0.2, 0.1, 5.008);
  EXPECT_TRUE(near(e2.q_dot, -h * k2 * 100.0, 1e-14));
  EXPECT_EQ(e2.x1_ddot_per_u, 0.0);
}

}  // namespace
}  // namespace fxsmc
