#include "fxsmc/core/math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fxsmc {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

TEST(Math, SignIsZeroAtZero) {  // eq. (1)
  EXPECT_EQ(sign(0.0), 0.0);
  EXPECT_EQ(sign(-0.0), 0.0);
  EXPECT_EQ(sign(3.0), 1.0);
  EXPECT_EQ(sign(-1e-300), -1.0);
}

TEST(Math, SigIsOddAndFinite) {  // Definition 1: sig^b(a) = |a|^b sign(a)
  EXPECT_EQ(sig(0.0, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(sig(4.0, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(sig(-4.0, 0.5), -2.0);
  EXPECT_DOUBLE_EQ(sig(-8.0, 1.0 / 3.0), -2.0);
  EXPECT_TRUE(std::isnan(std::pow(-8.0, 1.0 / 3.0)));  // why odd_pow exists
}

TEST(Math, OddPowIsTheRealOddRoot) {
  const OddRatio r{101, 103};
  for (double x : {-1e6, -2.0, -1e-12, 0.0, 1e-12, 2.0, 1e6}) {
    const double y = odd_pow(x, r);
    ASSERT_TRUE(std::isfinite(y)) << x;
    // (y)^(103/101) recovers x: relative error a few ulp times the exponent's magnitude.
    if (x != 0.0) {
      EXPECT_NEAR(sig(y, 103.0 / 101.0) / x, 1.0, 64 * kEps) << x;
      EXPECT_EQ(sign(y), sign(x));
    } else {
      EXPECT_EQ(y, 0.0);
    }
  }
  EXPECT_DOUBLE_EQ(odd_pow(-27.0, OddRatio{1, 3}), -3.0);
  EXPECT_DOUBLE_EQ(odd_pow(-2.0, OddRatio{105, 103}), -std::pow(2.0, 105.0 / 103.0));
}

TEST(Math, AbsPowIsZeroAtZero) {
  EXPECT_EQ(abs_pow(0.0, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(abs_pow(-9.0, 0.5), 3.0);
}

TEST(Math, IsOdd) {
  EXPECT_TRUE(is_odd(101));
  EXPECT_TRUE(is_odd(-3));
  EXPECT_FALSE(is_odd(100));
  EXPECT_FALSE(is_odd(0));
}

}  // namespace
}  // namespace fxsmc
