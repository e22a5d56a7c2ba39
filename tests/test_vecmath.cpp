// The vector exp, log, sin and cos of core/vecmath.hpp against glibc (issue 31 item 1): for each
// function and range, 10^6 random arguments; asserted: the result is within 1 ulp of glibc's
// (the ulp distance of the two doubles, an integer, is <= 1) and its error against the long double
// libm (expl, logl, sinl, cosl: 11 more bits) is below 1 ulp. Special values (0, subnormals, inf,
// NaN, the overflow and underflow thresholds, huge sin/cos arguments) and lane independence (a
// lane's bits do not depend on the other lanes) are checked too.
//
// One source, compiled up to three times (tests/CMakeLists.txt): the test program for baseline
// x86-64 (xsimd::sse2, no FMA), and when FXSMC_VM_TEST_PART is defined an object built with
// -mavx2 -mfma (xsimd::fma3<avx2>) or -mavx512f (xsimd::avx512f) that exports one function; the
// program runs those parts only where the CPU has the instructions (__builtin_cpu_supports).
// Every part is built with -ffp-contract=off, as the batch kernels are.
#if defined(FXSMC_VM_TEST_PART) && FXSMC_VM_TEST_PART == 2
#define __kernel_rem_pio2 fxsmc_vmtest_avx2_kernel_rem_pio2
#define __ieee754_rem_pio2 fxsmc_vmtest_avx2_ieee754_rem_pio2
#elif defined(FXSMC_VM_TEST_PART) && FXSMC_VM_TEST_PART == 3
#define __kernel_rem_pio2 fxsmc_vmtest_avx512_kernel_rem_pio2
#define __ieee754_rem_pio2 fxsmc_vmtest_avx512_ieee754_rem_pio2
#endif
#include <xsimd/xsimd.hpp>

#include <cstddef>

#include "fxsmc/core/vecmath.hpp"

namespace fxsmc::vmtest {
enum class Fn { kExp, kLog, kSin, kCos };
/// out[i] = f(in[i]) with the part's batch type, n a multiple of 8.
using Apply = void (*)(Fn f, const double* in, double* out, std::size_t n);
/// The same through xsimd (the sin/cos fallback's reference).
using ApplyXsimd = void (*)(Fn f, const double* in, double* out, std::size_t n);
struct Part {
  const char* name;
  int lanes;
  Apply apply;
  ApplyXsimd xs;
};
Part part_avx2();
Part part_avx512();

template <class A>
struct PartOf {
  using B = xsimd::batch<double, A>;
  static void apply(Fn f, const double* in, double* out, std::size_t n) {
    for (std::size_t i = 0; i < n; i += B::size) {
      const B x = B::load_unaligned(in + i);
      B y;
      switch (f) {
        case Fn::kExp:
          y = vecmath::exp(x);
          break;
        case Fn::kLog:
          y = vecmath::log(x);
          break;
        case Fn::kSin:
          y = vecmath::sin(x);
          break;
        case Fn::kCos:
          y = vecmath::cos(x);
          break;
      }
      y.store_unaligned(out + i);
    }
  }
  static void xs(Fn f, const double* in, double* out, std::size_t n) {
    for (std::size_t i = 0; i < n; i += B::size) {
      const B x = B::load_unaligned(in + i);
      const B y = f == Fn::kSin ? xsimd::sin(x) : f == Fn::kCos ? xsimd::cos(x) : x;
      y.store_unaligned(out + i);
    }
  }
};
}  // namespace fxsmc::vmtest

#if defined(FXSMC_VM_TEST_PART)
namespace fxsmc::vmtest {
#if FXSMC_VM_TEST_PART == 2
Part part_avx2() {
  using P = PartOf<xsimd::fma3<xsimd::avx2>>;
  return {"avx2+fma", 4, &P::apply, &P::xs};
}
#elif FXSMC_VM_TEST_PART == 3
Part part_avx512() {
  using P = PartOf<xsimd::avx512f>;
  return {"avx512f", 8, &P::apply, &P::xs};
}
#endif
}  // namespace fxsmc::vmtest
#else

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace fxsmc::vmtest {
namespace {

std::vector<Part> parts() {
  using P = PartOf<xsimd::sse2>;
  std::vector<Part> p{{"sse2", 2, &P::apply, &P::xs}};
#ifdef FXSMC_VM_TEST_HAVE_AVX2
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) p.push_back(part_avx2());
#endif
#ifdef FXSMC_VM_TEST_HAVE_AVX512
  if (__builtin_cpu_supports("avx512f")) p.push_back(part_avx512());
#endif
  return p;
}

double glibc(Fn f, double x) {
  switch (f) {
    case Fn::kExp:
      return std::exp(x);
    case Fn::kLog:
      return std::log(x);
    case Fn::kSin:
      return std::sin(x);
    case Fn::kCos:
      return std::cos(x);
  }
  return 0.0;
}
long double reference(Fn f, double x) {
  const auto l = static_cast<long double>(x);
  switch (f) {
    case Fn::kExp:
      return expl(l);
    case Fn::kLog:
      return logl(l);
    case Fn::kSin:
      return sinl(l);
    case Fn::kCos:
      return cosl(l);
  }
  return 0.0L;
}

/// The distance of two finite doubles in ulps (the number of doubles between them).
std::int64_t ulp_distance(double a, double b) {
  const auto ord = [](double v) {
    const auto i = std::bit_cast<std::int64_t>(v);
    return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
  };
  const std::int64_t d = ord(a) - ord(b);
  return d < 0 ? -d : d;
}

/// |y - ref| in ulps of the double nearest ref (the subnormals' ulp is 2^-1074).
double ulp_error(double y, long double ref) {
  const auto r = static_cast<double>(ref);
  const int e = r == 0.0 ? -1074 : std::max(std::ilogb(r) - 52, -1074);
  return static_cast<double>(std::fabs(static_cast<long double>(y) - ref) / std::ldexp(1.0L, e));
}

const char* name(Fn f) {
  switch (f) {
    case Fn::kExp:
      return "exp";
    case Fn::kLog:
      return "log";
    case Fn::kSin:
      return "sin";
    case Fn::kCos:
      return "cos";
  }
  return "?";
}

struct Range {
  Fn f;
  const char* what;
  std::vector<double> (*draw)(std::mt19937_64& g, std::size_t n);
};

// Arguments per range (a multiple of 8): 10^6 (the acceptance) in the release build; the
// sanitizer build (-O0, FXSMC_SANITIZED) checks the same code's memory and UB on 2^14, since
// its arithmetic is what the release run measured.
#if defined(FXSMC_SANITIZED)
constexpr std::size_t kN = 16'384;
#else
constexpr std::size_t kN = 1'000'000;
#endif

std::vector<double> uniform(std::mt19937_64& g, std::size_t n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> v(n);
  for (double& x : v) x = u(g);
  return v;
}
std::vector<double> log_uniform(std::mt19937_64& g, std::size_t n, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  std::vector<double> v(n);
  for (double& x : v) x = std::exp(u(g));
  return v;
}
std::vector<double> subnormals(std::mt19937_64& g, std::size_t n) {
  // (0, 2^-1022): uniform in the representation, so every binade of the subnormals is drawn.
  std::uniform_int_distribution<std::uint64_t> u(1, (std::uint64_t{1} << 52) - 1);
  std::vector<double> v(n);
  for (double& x : v) x = std::bit_cast<double>(u(g));
  return v;
}

const std::vector<Range>& ranges() {
  static const std::vector<Range> r{
      {Fn::kExp, "[-745, 709.78] (down into the subnormals)",
       [](std::mt19937_64& g, std::size_t n) { return uniform(g, n, -745.0, 709.78); }},
      {Fn::kExp, "[-30, 5] (e log|x| of the laws' powers)",
       [](std::mt19937_64& g, std::size_t n) { return uniform(g, n, -30.0, 5.0); }},
      {Fn::kExp, "[-1, 1]", [](std::mt19937_64& g, std::size_t n) { return uniform(g, n, -1, 1); }},
      {Fn::kLog, "(0, 2^-1022) (subnormals)",
       [](std::mt19937_64& g, std::size_t n) { return subnormals(g, n); }},
      {Fn::kLog, "[1e-300, 1e300] (log-uniform)",
       [](std::mt19937_64& g, std::size_t n) { return log_uniform(g, n, 1e-300, 1e300); }},
      {Fn::kLog, "[1e-12, 1e3] (log-uniform: the laws' |x|)",
       [](std::mt19937_64& g, std::size_t n) { return log_uniform(g, n, 1e-12, 1e3); }},
      {Fn::kLog, "[0.5, 2]",
       [](std::mt19937_64& g, std::size_t n) { return uniform(g, n, 0.5, 2); }},
      {Fn::kSin, "[-pi, pi]",
       [](std::mt19937_64& g, std::size_t n) { return uniform(g, n, -M_PI, M_PI); }},
      {Fn::kSin, "[-1e3, 1e3]",
       [](std::mt19937_64& g, std::size_t n) { return uniform(g, n, -1e3, 1e3); }},
      {Fn::kSin, "[-1e6, 1e6] (the reduction's whole range)",
       [](std::mt19937_64& g, std::size_t n) { return uniform(g, n, -1e6, 1e6); }},
      {Fn::kCos, "[-pi, pi]",
       [](std::mt19937_64& g, std::size_t n) { return uniform(g, n, -M_PI, M_PI); }},
      {Fn::kCos, "[-1e3, 1e3]",
       [](std::mt19937_64& g, std::size_t n) { return uniform(g, n, -1e3, 1e3); }},
      {Fn::kCos, "[-1e6, 1e6] (the reduction's whole range)",
       [](std::mt19937_64& g, std::size_t n) { return uniform(g, n, -1e6, 1e6); }},
  };
  return r;
}

// Tolerance: within 1 ulp of glibc (which is within 0.5x ulp of the truth), i.e. one of the two
// doubles next to it, and less than 1 ulp from the long double result. Measured maxima are
// printed (docs/vector-math.md records them).
TEST(VecMath, WithinOneUlpOfGlibcOnEachRange) {
  std::mt19937_64 g(20261224);
  for (const Range& r : ranges()) {
    const std::vector<double> x = r.draw(g, kN);
    std::vector<double> gl(kN);
    std::vector<long double> ref(kN);
    for (std::size_t i = 0; i < kN; ++i) {
      gl[i] = glibc(r.f, x[i]);
      ref[i] = reference(r.f, x[i]);
    }
    std::vector<double> y(kN);
    for (const Part& p : parts()) {
      p.apply(r.f, x.data(), y.data(), kN);
      std::int64_t worst_d = 0;
      double worst_e = 0.0;
      double at = 0.0;
      for (std::size_t i = 0; i < kN; ++i) {
        const std::int64_t d = ulp_distance(y[i], gl[i]);
        const double e = ulp_error(y[i], ref[i]);
        worst_d = std::max(worst_d, d);
        if (e > worst_e) {
          worst_e = e;
          at = x[i];
        }
      }
      std::printf("%-8s %s on %s: max %.3f ulp (at %.17g), max %lld ulp from glibc\n", p.name,
                  name(r.f), r.what, worst_e, at, static_cast<long long>(worst_d));
      EXPECT_LE(worst_d, 1) << p.name << " " << name(r.f) << " on " << r.what;
      EXPECT_LT(worst_e, 1.0) << p.name << " " << name(r.f) << " on " << r.what << " at " << at;
    }
  }
}

/// f(x) as glibc's: NaN for NaN, the same infinity or zero (sign included), else within 1 ulp.
void expect_like_glibc(const Part& p, Fn f, const std::vector<double>& xs) {
  std::vector<double> x = xs;
  while (x.size() % 8 != 0) x.push_back(1.0);
  std::vector<double> y(x.size());
  p.apply(f, x.data(), y.data(), x.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double want = glibc(f, x[i]);
    const std::string at = std::string(p.name) + " " + name(f) + "(" + std::to_string(x[i]) +
                           " = " + std::to_string(std::bit_cast<std::uint64_t>(x[i])) + ")";
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(y[i])) << at << " = " << y[i];
    } else if (std::isinf(want) || want == 0.0) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(y[i]), std::bit_cast<std::uint64_t>(want))
          << at << " = " << y[i] << ", glibc " << want;
    } else {
      EXPECT_LE(ulp_distance(y[i], want), 1) << at << " = " << y[i] << ", glibc " << want;
    }
  }
}

TEST(VecMath, SpecialValues) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double dmin = std::numeric_limits<double>::min();
  const double dmax = std::numeric_limits<double>::max();
  // (sin/cos beyond 1e6 are xsimd's: LargeTrigArgumentsAreXsimds.)
  for (const Part& p : parts()) {
    expect_like_glibc(p, Fn::kExp,
                      {0.0,
                       -0.0,
                       tiny,
                       -tiny,
                       dmin,
                       1.0,
                       -1.0,
                       inf,
                       -inf,
                       nan,
                       -nan,
                       709.78,
                       709.782712893384,
                       709.7827128933841,
                       710.0,
                       1e300,
                       dmax,
                       -708.0,
                       -708.4,
                       -708.39641853226408,
                       -709.0,
                       -720.0,
                       -744.4400719213812,
                       -745.0,
                       -745.1332191019411,
                       -745.1332191019412,
                       -745.2,
                       -746.0,
                       -1e300,
                       -dmax,
                       1e-300,
                       0.5 * M_LN2,
                       -0.5 * M_LN2});
    expect_like_glibc(p, Fn::kLog,
                      {0.0,
                       -0.0,
                       tiny,
                       2.0 * tiny,
                       dmin,
                       0.5 * dmin,
                       dmax,
                       inf,
                       -inf,
                       nan,
                       -1.0,
                       -tiny,
                       1.0,
                       std::nextafter(1.0, 2.0),
                       std::nextafter(1.0, 0.0),
                       M_SQRT2,
                       std::nextafter(M_SQRT2, 0.0),
                       M_SQRT1_2,
                       2.0,
                       0.5,
                       M_E,
                       1e-300,
                       1e300});
    for (const Fn f : {Fn::kSin, Fn::kCos}) {
      expect_like_glibc(p, f, {0.0,          -0.0,
                               tiny,         -tiny,
                               dmin,         1e-300,
                               inf,          -inf,
                               nan,          M_PI,
                               -M_PI,        M_PI_2,
                               -M_PI_2,      M_PI_4,
                               3.0 * M_PI_4, 1e6,
                               -1e6,         355.0,
                               103993.0,     104348.0,
                               833719.0,     411557987.0 / 262000.0});
    }
  }
}

// Beyond the reduction's range (|x| > 1e6) sin and cos are xsimd's, lane by lane: the same bits.
TEST(VecMath, LargeTrigArgumentsAreXsimds) {
  std::mt19937_64 g(7);
  std::vector<double> x = log_uniform(g, 4096, 1e6, 1e300);
  for (std::size_t i = 0; i < x.size(); i += 3) x[i] = -x[i];
  x[1] = std::nextafter(1e6, 2e6);
  x[2] = 6381956970095103.0 * 0x1p797;  // the hardest case of the reduction (K.C. Ng)
  x[4] = std::numeric_limits<double>::max();
  std::vector<double> y(x.size());
  std::vector<double> z(x.size());
  for (const Part& p : parts()) {
    for (const Fn f : {Fn::kSin, Fn::kCos}) {
      p.apply(f, x.data(), y.data(), x.size());
      p.xs(f, x.data(), z.data(), x.size());
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (std::abs(x[i]) <= 1e6) continue;
        EXPECT_EQ(std::bit_cast<std::uint64_t>(y[i]), std::bit_cast<std::uint64_t>(z[i]))
            << p.name << " " << name(f) << "(" << x[i] << ")";
      }
    }
  }
}

// A lane's bits never depend on its neighbours (results.csv must not depend on how runs were
// grouped): each argument alone in a register of fillers (a large trig argument, NaN, a subnormal,
// 0, an overflowing exp argument) gives the bits it gives among random neighbours.
TEST(VecMath, LanesAreIndependent) {
  std::mt19937_64 g(11);
  const std::vector<double> fillers{
      1e300, std::numeric_limits<double>::quiet_NaN(), 4e-320, 0.0, -800.0, 710.0, 1.5};
  for (const Part& p : parts()) {
    const auto w = static_cast<std::size_t>(p.lanes);
    for (const Fn f : {Fn::kExp, Fn::kLog, Fn::kSin, Fn::kCos}) {
      const std::vector<double> x =
          f == Fn::kLog ? log_uniform(g, 512, 1e-310, 1e10) : uniform(g, 512, -750.0, 750.0);
      std::vector<double> y(x.size());
      p.apply(f, x.data(), y.data(), x.size());
      std::vector<double> one(w);
      std::vector<double> out(w);
      for (std::size_t i = 0; i < x.size(); ++i) {
        for (const double fill : fillers) {
          for (std::size_t pos = 0; pos < w; ++pos) {
            std::fill(one.begin(), one.end(), fill);
            one[pos] = x[i];
            p.apply(f, one.data(), out.data(), w);
            ASSERT_EQ(std::bit_cast<std::uint64_t>(out[pos]), std::bit_cast<std::uint64_t>(y[i]))
                << p.name << " " << name(f) << "(" << x[i] << ") in lane " << pos << " beside "
                << fill;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace fxsmc::vmtest
#endif
