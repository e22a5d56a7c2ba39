// Each law against values computed by hand from its equation, written independently here
// (std::pow with explicit signs, not the library helpers).
#include "fxsmc/control/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

#include "fxsmc/plant/manipulator.hpp"
#include "support/compare.hpp"

namespace fxsmc {
namespace {

using namespace test;  // tests/support: kCli, kSrc, fs, the process and compare helpers
// Relative tolerance: the hand computation and the library call pow() on the same numbers in a
// different order; 1e-12 leaves room for a few hundred ulp of cancellation.
constexpr double kRel = 1e-12;

double rp(double x, double num, double den) {  // real odd power x^(num/den)
  return x >= 0 ? std::pow(x, num / den) : -std::pow(-x, num / den);
}
double sgn(double x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

struct Point {
  double t = 0.3, x1 = 0.7;
  double xh1 = 0.5, xh11 = -0.2, xh2 = -0.4, u1 = 0.3, h = 0.1, P = -0.05, Xi = 0.02;
  double x1_dot = -0.6, x1_ddot = -1.5, q_dot = 0.25;
};

struct Hand {
  double u, dhat, s1, s2, sigma, xi, Z;
  double xh1_dot, xh11_dot, xh2_dot, u1_dot, h_dot, P_dot, Xi_dot;
};

// eq. (12)-(15) for FFSMC (fixed = true) or eq. (25)-(28) (fixed = false); direct = OFSMC law.
Hand by_hand(const Point& p, double a[4], double b[4], double iota[2], double r[2], bool fixed,
             bool direct, bool observer) {
  const double c1 = 1e-4, c2 = 1e-4, c3 = 1e-4, c4 = 1e-4, c5 = 1e-4, b1 = 0.5, b2 = 1.1, eta = 1;
  const double th1 = -2.0, th2 = -10.0;  // -B/J, -MGL/J
  const double F = fixed ? 1.0 : 0.0;
  const double x1d = std::cos(p.t), x2d = -std::sin(p.t), x2dd = -std::cos(p.t);
  const double x1dot = observer ? p.xh2 : p.x1_dot;
  const double e1 = p.x1 - x1d, e1d = x1dot - x2d;
  const double s1 = e1d + a[0] * rp(e1, 101, 103) + F * b[0] * rp(e1, 105, 103);
  const double dA1 = a[0] * (101.0 / 103.0) * std::pow(std::abs(e1), 101.0 / 103.0 - 1) * e1d +
                     F * b[0] * (105.0 / 103.0) * std::pow(std::abs(e1), 105.0 / 103.0 - 1) * e1d;
  const double AB2 = a[1] * rp(s1, 101, 103) + F * b[1] * rp(s1, 105, 103);
  const double xt1 = p.xh1 - p.x1;
  const double AB3 = a[2] * rp(xt1, 101, 103) + F * b[2] * rp(xt1, 105, 103);
  const double xh1_dot = -AB3 + p.xh11;
  const double sigma = xh1_dot - x1dot + AB3;
  const double q = e1d - p.P, Z = p.h - q, xi = Z + p.Xi;
  const double h1 =
      -(r[0] * std::pow(std::abs(xi), b1) + F * r[1] * std::pow(std::abs(xi), b2)) * sgn(xi);
  const double AB4 = a[3] * rp(Z, 101, 103) + F * b[3] * rp(Z, 105, 103);
  const double qdot = observer ? -c1 * p.xh2 : p.q_dot;
  const double dhat = h1 - AB4 + qdot;
  const double fh = th1 * p.xh2 + th2 * std::sin(p.x1);
  const double d1 = std::abs(th1) * (std::abs(p.xh2) + eta);
  const double d2 = std::abs(th1) * (std::abs(c1 * p.xh2) + d1 + 1.1);
  const double usw =
      direct ? -(d1 + iota[0] * std::pow(std::abs(s1), b1) + iota[1] * std::pow(std::abs(s1), b2)) *
                   sgn(s1)
             : p.u1;
  const double u = 1.0 * (-fh + x2dd - dA1 - AB2 - dhat + usw);
  const double xh2_dot = -c1 * p.xh2 + fh + u;
  const double e1dd = observer ? xh2_dot - x2dd : p.x1_ddot - x2dd;
  const double s2 = e1dd + dA1 + AB2;
  const double w = std::abs(p.xh2) + eta;
  const double Q = -2 * (std::abs(dhat) + d1) - std::abs(c1 * p.xh2) -
                   c2 * std::pow(std::abs(sigma), b1) - c3 * std::pow(w, b1) -
                   F * (c4 * std::pow(std::abs(sigma), b2) + c5 * std::pow(w, b2));
  Hand hnd{};
  hnd.u = u;
  hnd.dhat = dhat;
  hnd.s1 = s1;
  hnd.s2 = s2;
  hnd.sigma = sigma;
  hnd.xi = xi;
  hnd.Z = Z;
  hnd.xh1_dot = xh1_dot;
  hnd.xh11_dot = Q * sgn(sigma) + fh + u;
  hnd.xh2_dot = xh2_dot;
  hnd.u1_dot = direct ? 0.0
                      : (-d2 - iota[0] * std::pow(std::abs(s2), b1) -
                         F * iota[1] * std::pow(std::abs(s2), b2)) *
                            sgn(s2);
  hnd.h_dot = dhat;
  hnd.P_dot = fh + u - x2dd;
  hnd.Xi_dot = AB4;
  return hnd;
}

struct Case {
  Method method;
  DerivativeSource src;
};

class LawsByHand : public ::testing::TestWithParam<Case> {};

TEST_P(LawsByHand, MatchEquations) {
  const Case c = GetParam();
  ControllerConfig cfg;
  cfg.method = c.method;
  cfg.derivatives = c.src;
  double a[4] = {}, b[4] = {}, iota[2] = {}, r[2] = {};
  if (c.method == Method::kFfsmc) {
    double A[4] = {7, 7, 30, 10};
    std::copy(A, A + 4, a);
    std::copy(A, A + 4, b);
    iota[0] = iota[1] = r[0] = r[1] = 0.1;
  }
  if (c.method == Method::kFtsmc) {
    double A[4] = {14, 14, 30, 10};
    std::copy(A, A + 4, a);
    std::copy(A, A + 4, b);
    iota[0] = iota[1] = r[0] = r[1] = 0.1;
  }
  if (c.method == Method::kOfsmc) {
    double A[4] = {35, 35, 30, 10};
    std::copy(A, A + 4, a);
    std::copy(A, A + 4, b);
    iota[0] = iota[1] = r[0] = r[1] = 1.0;
  }
  for (int j = 0; j < 4; ++j) {
    cfg.gains.a[j] = a[j];
    cfg.gains.b[j] = b[j];
  }
  cfg.gains.iota = {iota[0], iota[1]};
  cfg.gains.r = {r[0], r[1]};
  const ManipulatorModel model(ManipulatorParams{}, cfg.gains.c[0]);
  const ObserverController<ManipulatorModel> ctrl(cfg, model);
  const Point p;
  CtrlState cs;
  cs << p.xh1, p.xh11, p.xh2, p.u1, p.h, p.P, p.Xi;
  DerivativeEstimate est;
  est.x1_dot = p.x1_dot;
  est.x1_ddot = p.x1_ddot;
  est.q_dot = p.q_dot;
  const RefSample ref{std::cos(p.t), -std::sin(p.t), -std::cos(p.t)};
  const ControlSignals o = ctrl.evaluate(Measurement{p.t, p.x1}, ref, cs, est);
  const Hand hh =
      by_hand(p, a, b, iota, r, traits_of(c.method).fixed_time,
              !traits_of(c.method).integrated_switching, c.src == DerivativeSource::kObserver);
  EXPECT_TRUE(near(o.u, hh.u, kRel, Tol::kRel)) << "u, eq. (13)";
  EXPECT_TRUE(near(o.dhat, hh.dhat, kRel, Tol::kRel)) << "dhat, eq. (15)";
  EXPECT_TRUE(near(o.s1, hh.s1, kRel, Tol::kRel)) << "s1, eq. (12)";
  EXPECT_TRUE(near(o.s2, hh.s2, kRel, Tol::kRel)) << "s2, eq. (12)";
  EXPECT_TRUE(near(o.sigma, hh.sigma, kRel, Tol::kRel)) << "sigma, eq. (12)";
  EXPECT_TRUE(near(o.xi, hh.xi, kRel, Tol::kRel)) << "xi, eq. (12)";
  EXPECT_TRUE(near(o.Z, hh.Z, kRel, Tol::kRel)) << "Z";
  EXPECT_TRUE(near(o.rate[kXh1], hh.xh1_dot, kRel, Tol::kRel)) << "xhat1', eq. (14)";
  EXPECT_TRUE(near(o.rate[kXh11], hh.xh11_dot, kRel, Tol::kRel)) << "xhat11', eq. (14)";
  EXPECT_TRUE(near(o.rate[kXh2], hh.xh2_dot, kRel, Tol::kRel)) << "xhat2', eq. (14)";
  EXPECT_TRUE(near(o.rate[kU1], hh.u1_dot, kRel, Tol::kAbs)) << "u1', eq. (13)";
  EXPECT_TRUE(near(o.rate[kH], hh.h_dot, kRel, Tol::kRel)) << "h' = dhat";
  EXPECT_TRUE(near(o.rate[kPInt], hh.P_dot, kRel, Tol::kRel)) << "p";
  EXPECT_TRUE(near(o.rate[kXiInt], hh.Xi_dot, kRel, Tol::kRel)) << "A4 + B4";
}

INSTANTIATE_TEST_SUITE_P(
    AllVariants, LawsByHand,
    ::testing::Values(Case{Method::kFfsmc, DerivativeSource::kBackwardDifference},
                      Case{Method::kFtsmc, DerivativeSource::kBackwardDifference},
                      Case{Method::kOfsmc, DerivativeSource::kBackwardDifference},
                      Case{Method::kFfsmc, DerivativeSource::kObserver},
                      Case{Method::kFtsmc, DerivativeSource::kObserver},
                      Case{Method::kOfsmc, DerivativeSource::kObserver}),
    [](const ::testing::TestParamInfo<Case>& i) {
      std::string n =
          std::string(to_string(i.param.method)) + "_" + std::string(to_string(i.param.src));
      std::replace(n.begin(), n.end(), '-', '_');
      return n;
    });

// The controller's inputs cannot carry the true x2 or d: the measurement holds t and x1 only,
// and the model it is built from has no disturbance member.
template <class M>
concept HasDisturbance = requires(const M& m) {
  m.d(0.0, 0.0, 0.0);
};
template <class M>
concept HasAccel = requires(const M& m) {
  m.accel(0.0, 0.0, 0.0, 0.0);
};

TEST(ControllerInterface, CannotReceiveTrueStateOrDisturbance) {
  static_assert(sizeof(Measurement) == 2 * sizeof(double), "Measurement must hold only t and x1");
  static_assert(!HasDisturbance<ManipulatorModel>, "the designer's model must not expose d");
  static_assert(!HasAccel<ManipulatorModel>, "the designer's model must not expose the true x2'");
  static_assert(HasDisturbance<Manipulator>, "the plant (simulator side) does");
  using Ctrl = ObserverController<ManipulatorModel>;
  static_assert(requires(const Ctrl& c, Measurement y, RefSample r, CtrlState s,
                         DerivativeEstimate e) { c.evaluate(y, r, s, e); });
  // The model type held by the controller is the designer's model, not the plant.
  static_assert(std::is_same_v<std::remove_cvref_t<decltype(std::declval<Ctrl>().model())>,
                               ManipulatorModel>);
  SUCCEED();
}

TEST(BackwardDifference, StartUpRuleAndExactnessOnQuadratic) {
  // x1 = 1 + 2t + 3t^2 sampled at h: first difference = 2 + 3(2t - h), second = 6 exactly.
  const double h = 0.01;
  BackwardDifference bd(h);
  const auto x = [](double t) { return 1 + 2 * t + 3 * t * t; };
  const DerivativeEstimate e0 = bd.push(x(0), 0.0, 0.0);
  EXPECT_EQ(e0.x1_dot, 0.0);  // no history: 0 (start-up rule)
  EXPECT_EQ(e0.x1_ddot, 0.0);
  const DerivativeEstimate e1 = bd.push(x(h), 0.0, 0.0);
  EXPECT_NEAR(e1.x1_dot, 2 + 3 * h, 1e-9);  // (x(h) - x(0))/h; round-off ~ eps/h
  EXPECT_EQ(e1.x1_ddot, 0.0);
  EXPECT_EQ(e1.q_dot, 0.0);
  const DerivativeEstimate e2 = bd.push(x(2 * h), 0.0, 0.0);
  EXPECT_NEAR(e2.x1_ddot, 6.0, 1e-6);  // round-off ~ eps/h^2
  EXPECT_NEAR(e2.q_dot, 6.0, 1e-6);    // q = x1' - x2d - P with x2d = P = 0
}

}  // namespace
}  // namespace fxsmc
