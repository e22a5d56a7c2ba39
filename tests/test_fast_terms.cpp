// The optimised, shared-|rho| evaluations (issue 6) against the literal transcription of
// eq. (12)-(15): std::pow once per exponent, written here independently of the library.
// Stated tolerance: 1e-14 + 1e-15 |ln|rho|| relative. The analysis (docs/performance.md): at most
// ~5 ulp (~1.1e-15) from the arithmetic (pow <= 0.52 ulp, |rho|^k <= 1 rounding, the division
// 0.5 ulp, sqrt exact), plus the rounding of the exponent itself: |rho|^2 / |rho|^fl(p/q) is
// |rho|^(2 - fl(p/q)), not |rho|^fl(m/n); the two exponents differ by ~1 ulp, which scales the
// result by ~|ln|rho|| 2.2e-16.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fxsmc/control/surfaces.hpp"
#include "fxsmc/core/math.hpp"

namespace fxsmc {
namespace {

double tol(double rho) {
  return 1e-14 + 1e-15 * (rho == 0.0 ? 0.0 : std::abs(std::log(std::abs(rho))));
}

double rp(double x, double e) {
  return x == 0.0 ? 0.0 : (x > 0 ? std::pow(x, e) : -std::pow(-x, e));
}

void expect_rel(double got, double want, const char* what, double rho) {
  if (std::isinf(want)) {  // overflow in both
    EXPECT_EQ(got, want) << what << " at rho = " << rho;
    return;
  }
  const double scale = std::max(std::abs(want), 1e-300);
  EXPECT_LE(std::abs(got - want) / scale, tol(rho))
      << what << " at rho = " << rho << ": " << got << " vs " << want;
}

std::vector<double> bases() {
  std::vector<double> v{0.0,  1e-310, 1e-200, 1e-12, 9.99e-10, 1e-9,  1.01e-9, 3e-6,
                        0.37, 1.0,    2.5,    17.0,  1e3,      1e100, 1e200};
  const std::size_t n = v.size();
  for (std::size_t i = 1; i < n; ++i) v.push_back(-v[i]);
  return v;
}

struct Exps {
  int p, q, m, n;
};

void check_surfaces(const Exps& e, bool fixed_time) {
  Gains g;
  g.p.fill(e.p);
  g.q.fill(e.q);
  g.m.fill(e.m);
  g.n.fill(e.n);
  const Surfaces s(g, fixed_time);
  const double pq = static_cast<double>(e.p) / e.q, mn = static_cast<double>(e.m) / e.n;
  for (int j = 0; j < 4; ++j) {
    const double a = g.a[j], b = fixed_time ? g.b[j] : 0.0, eps = g.singularity_eps;
    for (double rho : bases()) {
      const double ab = a * rp(rho, pq) + b * rp(rho, mn);                              // eq. (12)
      const double slope = a * pq * std::pow(std::max(std::abs(rho), eps), pq - 1.0) +  // eq. (13)
                           (rho == 0.0 ? 0.0 : b * mn * std::pow(std::abs(rho), mn - 1.0));
      const Surfaces::Terms t = s.terms(j, rho);
      expect_rel(t.ab, ab, "terms().ab", rho);
      expect_rel(s.AB(j, rho), ab, "AB", rho);
      expect_rel(t.slope, slope, "terms().slope", rho);
      // and the library's own literal members agree with the same hand values
      expect_rel(s.A(j, rho) + s.B(j, rho), ab, "A + B", rho);
      expect_rel(s.dA(j, rho, 1.0) + s.dB(j, rho, 1.0), slope, "dA + dB", rho);
    }
  }
}

TEST(FastTerms, SurfacesTable1ExponentsSumToTwo) { check_surfaces({101, 103, 105, 103}, true); }
TEST(FastTerms, SurfacesOtherIntegerSum) { check_surfaces({1, 3, 5, 3}, true); }
TEST(FastTerms, SurfacesGenericExponents) { check_surfaces({101, 103, 107, 103}, true); }
TEST(FastTerms, SurfacesFiniteTimeOnlyA) { check_surfaces({101, 103, 105, 103}, false); }

TEST(FastTerms, PowPairMatchesTwoPowCalls) {
  for (double e1 : {0.5, 0.3, 0.9}) {
    for (double x : bases()) {
      const PowPair p = abs_pow_pair(x, e1, 1.1);
      const double lo = x == 0.0 ? 0.0 : std::pow(std::abs(x), e1);
      const double hi = x == 0.0 ? 0.0 : std::pow(std::abs(x), 1.1);
      expect_rel(p.lo, lo, "PowPair.lo", x);
      expect_rel(p.hi, hi, "PowPair.hi", x);
    }
  }
}

}  // namespace
}  // namespace fxsmc
