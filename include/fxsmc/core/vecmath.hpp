/// @file
/// Vector exp, log, sin and cos of xsimd::batch<double, A> (issue 31 item 1), for any xsimd
/// architecture: Cody-Waite range reduction and the polynomials of fdlibm / SLEEF, written with
/// selects only (no branch on a lane's value, except a skip of the large-argument fallback of
/// sin/cos when no lane needs it). Every operation is lane-wise: a lane's result never depends on
/// the other lanes, so results.csv does not depend on how runs were grouped. The fused
/// multiply-adds are xsimd::fma: one instruction on an FMA architecture, a*b + c rounded twice on
/// SSE2 (the error bounds hold both ways: tests/test_vecmath.cpp checks both against glibc).
///
/// Accuracy (tests/test_vecmath.cpp, >= 10^6 random arguments per range, against glibc and long
/// double libm): within 1 ulp of glibc on the whole ranges. Special values: exp(+-inf) = inf / 0,
/// exp of a NaN is NaN, exp underflows through the subnormals to 0 and overflows to inf past
/// 709.78; log(0) = -inf, log(x < 0) = NaN, log(inf) = inf, log of a subnormal is exact in its
/// exponent; sin/cos of |x| > 2^20 pi/2 / 1.6 (1e6), inf and NaN fall back to xsimd's, lane by
/// lane.
///
/// Included only by the per-architecture units of the batch engine (via core/simd.hpp), tests and
/// the benchmark: the templates are instantiated per batch type, so no copy built with one
/// instruction set is shared with another unit (docs/vector-math.md, the ODR trap).
#pragma once

#include <xsimd/xsimd.hpp>

#include <cstdint>
#include <limits>
#include <type_traits>

namespace fxsmc::vecmath {
namespace detail {

template <class B>
using U64 = xsimd::batch<std::uint64_t, typename B::arch_type>;

template <class B>
[[nodiscard]] inline U64<B> bits(const B& x) noexcept {
  return xsimd::bitwise_cast<U64<B>>(x);
}
template <class B>
[[nodiscard]] inline B from_bits(const U64<B>& u) noexcept {
  return xsimd::bitwise_cast<B>(u);
}
/// a * b + c: one fused instruction where the architecture has it (xsimd 8.1's avx512f arch has
/// no fma kernel of its own and would round twice), else two roundings.
template <class B>
[[nodiscard]] inline B madd(const B& a, const B& b, const B& c) noexcept {
  if constexpr (std::is_base_of_v<xsimd::avx512f, typename B::arch_type>) {
    return _mm512_fmadd_pd(a, b, c);
  } else {
    return xsimd::fma(a, b, c);
  }
}

/// 1.5 * 2^52: x + kShifter rounds x to an integer (round to nearest) whose two's complement
/// sits in the low bits of the sum's representation (|x| < 2^51).
inline constexpr double kShifter = 0x1.8p52;
inline constexpr std::uint64_t kShifterBits = 0x4338000000000000ULL;

// fdlibm e_exp.c / e_log.c: ln 2 = kLn2Hi + kLn2Lo, kLn2Hi with 32 significant bits (k * kLn2Hi is
// exact for |k| < 2^21).
inline constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 0x3fe62e42fee00000
inline constexpr double kLn2Lo = 1.90821492927058770002e-10;  // 0x3dea39ef35793c76
inline constexpr double kLog2e = 1.4426950408889634074;

/// 2^q for an integer q in [-1022, 1023] given as its two's complement.
template <class B>
[[nodiscard]] inline B pow2(const U64<B>& q) noexcept {
  return from_bits<B>((q + U64<B>(1023)) << 52);
}

/// a + b = s + e exactly (Knuth's TwoSum: no condition on the magnitudes).
template <class B>
inline void two_sum(const B& a, const B& b, B& s, B& e) noexcept {
  s = a + b;
  const B bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

}  // namespace detail

/// e^x. Cody-Waite reduction x = q ln2 + r, |r| <= ln2/2 (q = round(x / ln2); ln 2 in two parts,
/// fdlibm), e^r = 1 + r + r^2 P(r) with SLEEF 3's degree-10 minimax P (xexp, Shibata & Petrogalli,
/// IEEE TPDS 2020), then 2^q through the exponent field (two factors where e^x is subnormal or
/// near overflow).
template <class B>
[[nodiscard]] B exp(const B& x) noexcept {
  using namespace detail;
  using U = U64<B>;
  const B xc = xsimd::min(xsimd::max(x, B(-746.0)), B(710.0));  // q stays in [-1077, 1025]
  const B t = madd(xc, B(kLog2e), B(kShifter));
  const B q = t - B(kShifter);
  B r = madd(q, B(-kLn2Hi), xc);  // exact
  r = madd(q, B(-kLn2Lo), r);
  B p = B(2.08860621107283687536e-9);
  p = madd(p, r, B(2.51112930892876518610e-8));
  p = madd(p, r, B(2.75573911234900471893e-7));
  p = madd(p, r, B(2.75572362911928827629e-6));
  p = madd(p, r, B(2.4801587159235472998e-5));
  p = madd(p, r, B(1.98412698960509205564e-4));
  p = madd(p, r, B(1.38888888889774492207e-3));
  p = madd(p, r, B(8.33333333331652721664e-3));
  p = madd(p, r, B(4.16666666666665047591e-2));
  p = madd(p, r, B(1.66666666666666851703e-1));
  p = madd(p, r, B(0.5));
  const B y = B(1.0) + madd(p, r * r, r);
  const U qi = bits(t) - U(kShifterBits);  // q, two's complement
  // |x| < 708: e^x is normal, 2^q is one factor added to y's exponent.
  const auto normal = xsimd::abs(xc) < B(708.0);
  B res = from_bits<B>(bits(y) + (qi << 52));
  if (!xsimd::all(normal)) {
    // 2^q = 2^q1 2^q2, q1 = floor(q / 2) (a logical shift of q + 2048 > 0), q2 = q - q1: both
    // factors normal; the last product rounds once into the subnormals (or overflows to inf).
    const U q1 = ((qi + U(2048)) >> 1) - U(1024);
    const B big = (y * pow2<B>(q1)) * pow2<B>(qi - q1);
    res = xsimd::select(normal, res, big);
  }
  return xsimd::select(xsimd::isnan(x), x + x, res);  // NaN stays NaN (the clamp dropped it)
}

/// Natural logarithm: fdlibm e_log.c (Sun Microsystems, 1993): x = 2^k (1 + f) with
/// 1 + f in [sqrt(2)/2, sqrt(2)), s = f / (2 + f), log(1 + f) = f - (hfsq - s (hfsq + R(s^2))),
/// R its degree-14 minimax (Lg1..Lg7), in the "better accuracy" form for every f. Subnormals are
/// scaled by 2^54 first.
template <class B>
[[nodiscard]] B log(const B& x) noexcept {
  using namespace detail;
  using U = U64<B>;
  const auto sub = x < B(0x1p-1022);
  const B xs = xsimd::select(sub, x * B(0x1p54), x);
  const U ix = bits(xs);
  const U m = ix & U(0x000fffffffffffffULL);
  const U i = (m + U(0x00095f6400000000ULL)) >> 52;  // 1 where 1.m >= sqrt(2) (fdlibm's 0x95f64)
  const B y = from_bits<B>(m | ((U(1023) - i) << 52));
  // k + 1023 + 2^52 in a double's representation: k without an int64 -> double conversion.
  const U ke = (ix >> 52) + i;
  const B k = (from_bits<B>(ke | U(0x4330000000000000ULL)) - B(0x1p52 + 1023.0)) -
              xsimd::select(sub, B(54.0), B(0.0));
  const B f = y - B(1.0);
  const B s = f / (B(2.0) + f);
  const B z = s * s;
  const B w = z * z;
  const B t1 = w * madd(w, madd(w, B(1.531383769920937332e-01), B(2.222219843214978396e-01)),
                        B(3.999999999940941908e-01));
  const B t2 = z * madd(w,
                        madd(w, madd(w, B(1.479819860511658591e-01), B(1.818357216161805012e-01)),
                             B(2.857142874366239149e-01)),
                        B(6.666666666666735130e-01));
  const B r = t2 + t1;
  const B hfsq = B(0.5) * f * f;
  B res = k * B(kLn2Hi) - ((hfsq - (s * (hfsq + r) + k * B(kLn2Lo))) - f);
  const B inf(std::numeric_limits<double>::infinity());
  res = xsimd::select(x == B(0.0), -inf, res);
  res = xsimd::select(x == inf, inf, res);
  return xsimd::select((x < B(0.0)) | xsimd::isnan(x), B(std::numeric_limits<double>::quiet_NaN()),
                       res);
}

namespace detail {

/// The largest |x| reduced here: the quadrant count n = round(x 2/pi) must keep n * kPio2_1
/// exact (|n| < 2^20, fdlibm e_rem_pio2.c's medium case).
inline constexpr double kTrigMax = 1.0e6;

/// x = n pi/2 + (y0 + y1), |y0| <= pi/4 (about), as a double-double; n mod 4 in `n`. pi/2 in
/// three 33-bit parts and a tail (fdlibm e_rem_pio2.c: pio2_1, pio2_2, pio2_3, pio2_3t); the
/// products with n are exact and the subtractions error-free (TwoSum), so y0 + y1 is good to
/// ~2^-130 absolute for |x| <= kTrigMax.
template <class B>
inline void reduce_pio2(const B& x, B& y0, B& y1, U64<B>& n) noexcept {
  const B t = madd(x, B(6.36619772367581382433e-01), B(kShifter));  // 2/pi
  const B fn = t - B(kShifter);
  n = bits(t) & U64<B>(3);
  const B a = madd(fn, B(-1.57079632673412561417e+00), x);  // exact
  B h1;
  B e1;
  two_sum(a, fn * B(-6.07710050630396597660e-11), h1, e1);
  B h2;
  B e2;
  two_sum(h1, fn * B(-2.02226624871116645580e-21), h2, e2);
  const B lo = madd(fn, B(-8.47842766036889956997e-32), e1 + e2);
  y0 = h2 + lo;
  y1 = lo - (y0 - h2);
}

/// sin(x + y) for |x| <= pi/4, |y| small: FreeBSD msun k_sin.c (fdlibm __kernel_sin, S1..S6).
template <class B>
[[nodiscard]] inline B ksin(const B& x, const B& y) noexcept {
  const B z = x * x;
  const B w = z * z;
  const B r = madd(z, madd(z, B(2.75573137070700676789e-06), B(-1.98412698298579493134e-04)),
                   B(8.33333333332248946124e-03)) +
              z * w * madd(z, B(1.58969099521155010221e-10), B(-2.50507602534068634195e-08));
  const B v = z * x;
  return x - ((z * (B(0.5) * y - v * r) - y) - v * B(-1.66666666666666324348e-01));
}

/// cos(x + y) for |x| <= pi/4: FreeBSD msun k_cos.c (Bruce Evans' 2004 form, C1..C6).
template <class B>
[[nodiscard]] inline B kcos(const B& x, const B& y) noexcept {
  const B z = x * x;
  const B w = z * z;
  const B r = z * madd(z, madd(z, B(2.48015872894767294178e-05), B(-1.38888888888741095749e-03)),
                       B(4.16666666666666019037e-02)) +
              w * w *
                  madd(z, madd(z, B(-1.13596475577881948265e-11), B(2.08757232129817482790e-09)),
                       B(-2.75573143513906633035e-07));
  const B hz = B(0.5) * z;
  const B one_hz = B(1.0) - hz;
  return one_hz + (((B(1.0) - one_hz) - hz) + (z * r - x * y));
}

/// sin (quadrant offset 0) or cos (offset 1) of x.
template <int kOffset, class B>
[[nodiscard]] B sincos_quadrant(const B& x) noexcept {
  using U = U64<B>;
  B y0;
  B y1;
  U n;
  reduce_pio2(x, y0, y1, n);
  n = n + U(static_cast<std::uint64_t>(kOffset));
  const B s = ksin(y0, y1);
  const B c = kcos(y0, y1);
  // n = 0: s, 1: c, 2: -s, 3: -c.
  const auto odd = from_bits<B>((n & U(1)) << 62) != B(0.0);
  const B sign = from_bits<B>((n & U(2)) << 62);
  B res = xsimd::bitwise_xor(xsimd::select(odd, c, s), sign);
  if constexpr (kOffset == 0) res = xsimd::select(x == B(0.0), x, res);  // sin(-0) = -0
  const auto in_range = xsimd::abs(x) <= B(kTrigMax);                    // false for inf and NaN
  if (xsimd::all(in_range)) return res;
  // Lane by lane: xsimd's own reduction (Payne-Hanek) beyond kTrigMax, inf and NaN give NaN.
  return xsimd::select(in_range, res, kOffset == 0 ? xsimd::sin(x) : xsimd::cos(x));
}

}  // namespace detail

/// sin x: Cody-Waite reduction by pi/2 (fdlibm), the k_sin / k_cos kernels on the double-double
/// remainder; |x| > 1e6, inf, NaN: xsimd::sin (lane-wise select).
template <class B>
[[nodiscard]] B sin(const B& x) noexcept {
  return detail::sincos_quadrant<0>(x);
}

/// cos x: as sin, a quadrant later.
template <class B>
[[nodiscard]] B cos(const B& x) noexcept {
  return detail::sincos_quadrant<1>(x);
}

}  // namespace fxsmc::vecmath
