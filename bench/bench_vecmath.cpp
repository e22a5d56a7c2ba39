// Vector math for the SIMD engine (issue 14): xsimd 8.1, SLEEF 3.5, glibc libmvec, Highway 1.0,
// fxsmc's own (core/vecmath.hpp, issue 31) and scalar glibc exp/log/sin/cos/hypot/sqrt in double
// precision. Standalone: does not link fxsmc (core/vecmath.hpp is header-only).
//
//   bench_vecmath [--benchmark_filter=...]  throughput (ns per lane, independent calls) and
//                                           latency (ns per call of a dependent chain)
//   bench_vecmath --accuracy                max ulp error over 1e6 inputs against long double
//                                           libm, a hash of each variant's outputs (compare two
//                                           runs), which variants of one library agree bit for
//                                           bit, and the fixed-time power built from log and exp
//
// One source, compiled up to four times (bench/CMakeLists.txt): FXSMC_VM_PART undefined is the
// main program, built with -mavx2 -mfma (the 4-lane kernels, SLEEF's and libmvec's 2-lane entry
// points, the benchmarks and the report); FXSMC_VM_PART=1 is built for baseline x86-64 (xsimd's
// 2-lane SSE2 batch without FMA contraction); FXSMC_VM_PART=2 is built with -mavx512f (8 lanes),
// run only where __builtin_cpu_supports("avx512f"); FXSMC_VM_PART=3 is Highway's AVX2 target
// (when libhwy-dev is installed). Parts 1 to 3 keep everything in an anonymous namespace and
// export one table, so no inline function they compile with other flags can be merged into the
// main program's copy. docs/vector-math.md has the numbers and the choice.
#include <immintrin.h>

#include <cstddef>

namespace vm {

// out[i] = f(x[i]) (or f(x[i], y[i]) for hypot), n a multiple of the lane count.
using Kernel = void (*)(const double* x, const double* y, double* out, std::size_t n);
// lanes[0..W) <- the dependent chain x = f(x) * c + d, `steps` times (latency).
using Chain = void (*)(double* lanes, std::size_t steps);

struct Variant {
  const char* lib;    // xsimd, sleef_u10, sleef_u05 (hypot), sleef_u35, libmvec, highway, glibc
  const char* fn;     // exp, log, sin, cos, hypot, sqrt
  const char* isa;    // how the code was built / which entry point
  int lanes;          // doubles per call
  const char* needs;  // __builtin_cpu_supports() name the CPU must have, or nullptr
  Kernel kernel;
  Chain chain;
};

// The chain x = f(x) * c + d keeps x where each function is accurate and cheap-to-reduce:
// exp: x in [-0.7, 0.6]; log: x in [1.5, 2.6]; sin, cos: x in [-15, 25]; hypot(x, 1): x -> 0.58;
// sqrt: x -> 1.6. All without subnormals or NaN.
struct ExpC {
  static constexpr double c = 0.5, d = -0.8;
};
struct LogC {
  static constexpr double c = 1.0, d = 1.5;
};
struct TrigC {
  static constexpr double c = 20.0, d = 5.0;
};
struct HypotC {
  static constexpr double c = 0.5, d = 0.0;
};
struct SqrtC {
  static constexpr double c = 1.0, d = 0.5;
};

std::size_t variants_sse2(const Variant** table);    // part 1
std::size_t variants_avx512(const Variant** table);  // part 2 (when FXSMC_VM_HAVE_AVX512)
std::size_t variants_hwy(const Variant** table);     // part 3 (when FXSMC_VM_HAVE_HWY)

}  // namespace vm

#if defined(FXSMC_VM_PART) && FXSMC_VM_PART == 1
// ---------------------------------------------------------------------------------------------
// Part 1: xsimd's SSE2 batch, compiled for baseline x86-64 (no FMA, so no contraction).
// xsimd 8.1 defines one non-template inline function, the large-argument reduction of sin/cos;
// every unit that uses sin/cos emits a weak copy built with that unit's flags and the linker keeps
// one of them for all units. A per-part name keeps this part's copy its own (`nm -C` on the
// objects lists no other weak symbol).
#define __kernel_rem_pio2 fxsmc_vm_sse2_kernel_rem_pio2
#define __ieee754_rem_pio2 fxsmc_vm_sse2_ieee754_rem_pio2
#include <xsimd/xsimd.hpp>

#include "fxsmc/core/vecmath.hpp"

namespace {

using B2 = xsimd::batch<double, xsimd::sse2>;

#define FXSMC_VM_XS2(NAME, EXPR, CONSTS)                                              \
  void NAME##_k(const double* x, const double* y, double* o, std::size_t n) {         \
    for (std::size_t i = 0; i < n; i += 2) {                                          \
      const B2 a = B2::load_unaligned(x + i);                                         \
      const B2 b = B2::load_unaligned(y + i);                                         \
      (void)b;                                                                        \
      (EXPR).store_unaligned(o + i);                                                  \
    }                                                                                 \
  }                                                                                   \
  void NAME##_c(double* lanes, std::size_t steps) {                                   \
    B2 a = B2::load_unaligned(lanes);                                                 \
    const B2 b(1.0);                                                                  \
    (void)b;                                                                          \
    for (std::size_t s = 0; s < steps; ++s) a = (EXPR)*B2(CONSTS::c) + B2(CONSTS::d); \
    a.store_unaligned(lanes);                                                         \
  }

FXSMC_VM_XS2(xs2_exp, xsimd::exp(a), vm::ExpC)
FXSMC_VM_XS2(xs2_log, xsimd::log(a), vm::LogC)
FXSMC_VM_XS2(xs2_sin, xsimd::sin(a), vm::TrigC)
FXSMC_VM_XS2(xs2_cos, xsimd::cos(a), vm::TrigC)
FXSMC_VM_XS2(xs2_hypot, xsimd::hypot(a, b), vm::HypotC)
FXSMC_VM_XS2(xs2_sqrt, xsimd::sqrt(a), vm::SqrtC)
FXSMC_VM_XS2(fx2_exp, fxsmc::vecmath::exp(a), vm::ExpC)
FXSMC_VM_XS2(fx2_log, fxsmc::vecmath::log(a), vm::LogC)
FXSMC_VM_XS2(fx2_sin, fxsmc::vecmath::sin(a), vm::TrigC)
FXSMC_VM_XS2(fx2_cos, fxsmc::vecmath::cos(a), vm::TrigC)

const vm::Variant kSse2[] = {
    {"xsimd", "exp", "sse2", 2, nullptr, xs2_exp_k, xs2_exp_c},
    {"xsimd", "log", "sse2", 2, nullptr, xs2_log_k, xs2_log_c},
    {"xsimd", "sin", "sse2", 2, nullptr, xs2_sin_k, xs2_sin_c},
    {"xsimd", "cos", "sse2", 2, nullptr, xs2_cos_k, xs2_cos_c},
    {"xsimd", "hypot", "sse2", 2, nullptr, xs2_hypot_k, xs2_hypot_c},
    {"xsimd", "sqrt", "sse2", 2, nullptr, xs2_sqrt_k, xs2_sqrt_c},
    {"fxsmc", "exp", "sse2", 2, nullptr, fx2_exp_k, fx2_exp_c},
    {"fxsmc", "log", "sse2", 2, nullptr, fx2_log_k, fx2_log_c},
    {"fxsmc", "sin", "sse2", 2, nullptr, fx2_sin_k, fx2_sin_c},
    {"fxsmc", "cos", "sse2", 2, nullptr, fx2_cos_k, fx2_cos_c},
};

}  // namespace

std::size_t vm::variants_sse2(const Variant** table) {
  *table = kSse2;
  return sizeof(kSse2) / sizeof(kSse2[0]);
}

#elif defined(FXSMC_VM_PART) && FXSMC_VM_PART == 2
// ---------------------------------------------------------------------------------------------
// Part 2: 8 lanes, AVX-512F (xsimd avx512f batch, SLEEF *avx512f, libmvec _ZGVeN8v_*).
// GCC 12 warns falsely on _mm512_undefined_pd() inside _mm512_sqrt_pd (GCC bug 105593).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <sleef.h>

// Not merged with the AVX2 or SSE2 copy of xsimd's sin/cos reduction (see part 1).
#define __kernel_rem_pio2 fxsmc_vm_avx512_kernel_rem_pio2
#define __ieee754_rem_pio2 fxsmc_vm_avx512_ieee754_rem_pio2
#include <xsimd/xsimd.hpp>

#include "fxsmc/core/vecmath.hpp"

extern "C" {  // glibc libmvec, AVX-512 ABI ('e', 8 lanes). NOLINTBEGIN: ABI names
__m512d _ZGVeN8v_exp(__m512d);
__m512d _ZGVeN8v_log(__m512d);
__m512d _ZGVeN8v_sin(__m512d);
__m512d _ZGVeN8v_cos(__m512d);
__m512d _ZGVeN8vv_hypot(__m512d, __m512d);
}  // NOLINTEND

namespace {

using B8 = xsimd::batch<double, xsimd::avx512f>;

#define FXSMC_VM_XS8(NAME, EXPR, CONSTS)                                              \
  void NAME##_k(const double* x, const double* y, double* o, std::size_t n) {         \
    for (std::size_t i = 0; i < n; i += 8) {                                          \
      const B8 a = B8::load_unaligned(x + i);                                         \
      const B8 b = B8::load_unaligned(y + i);                                         \
      (void)b;                                                                        \
      (EXPR).store_unaligned(o + i);                                                  \
    }                                                                                 \
  }                                                                                   \
  void NAME##_c(double* lanes, std::size_t steps) {                                   \
    B8 a = B8::load_unaligned(lanes);                                                 \
    const B8 b(1.0);                                                                  \
    (void)b;                                                                          \
    for (std::size_t s = 0; s < steps; ++s) a = (EXPR)*B8(CONSTS::c) + B8(CONSTS::d); \
    a.store_unaligned(lanes);                                                         \
  }

// Raw __m512d entry points (SLEEF, libmvec).
#define FXSMC_VM_R8(NAME, EXPR, CONSTS)                                                \
  void NAME##_k(const double* x, const double* y, double* o, std::size_t n) {          \
    for (std::size_t i = 0; i < n; i += 8) {                                           \
      const __m512d a = _mm512_loadu_pd(x + i);                                        \
      const __m512d b = _mm512_loadu_pd(y + i);                                        \
      (void)b;                                                                         \
      _mm512_storeu_pd(o + i, EXPR);                                                   \
    }                                                                                  \
  }                                                                                    \
  void NAME##_c(double* lanes, std::size_t steps) {                                    \
    __m512d a = _mm512_loadu_pd(lanes);                                                \
    const __m512d b = _mm512_set1_pd(1.0);                                             \
    (void)b;                                                                           \
    for (std::size_t s = 0; s < steps; ++s)                                            \
      a = _mm512_fmadd_pd(EXPR, _mm512_set1_pd(CONSTS::c), _mm512_set1_pd(CONSTS::d)); \
    _mm512_storeu_pd(lanes, a);                                                        \
  }

FXSMC_VM_XS8(xs8_exp, xsimd::exp(a), vm::ExpC)
FXSMC_VM_XS8(xs8_log, xsimd::log(a), vm::LogC)
FXSMC_VM_XS8(xs8_sin, xsimd::sin(a), vm::TrigC)
FXSMC_VM_XS8(xs8_cos, xsimd::cos(a), vm::TrigC)
FXSMC_VM_XS8(xs8_hypot, xsimd::hypot(a, b), vm::HypotC)
FXSMC_VM_XS8(xs8_sqrt, xsimd::sqrt(a), vm::SqrtC)
FXSMC_VM_XS8(fx8_exp, fxsmc::vecmath::exp(a), vm::ExpC)
FXSMC_VM_XS8(fx8_log, fxsmc::vecmath::log(a), vm::LogC)
FXSMC_VM_XS8(fx8_sin, fxsmc::vecmath::sin(a), vm::TrigC)
FXSMC_VM_XS8(fx8_cos, fxsmc::vecmath::cos(a), vm::TrigC)
FXSMC_VM_R8(sl8_exp, Sleef_expd8_u10avx512f(a), vm::ExpC)
FXSMC_VM_R8(sl8_log, Sleef_logd8_u10avx512f(a), vm::LogC)
FXSMC_VM_R8(sl8_sin, Sleef_sind8_u10avx512f(a), vm::TrigC)
FXSMC_VM_R8(sl8_cos, Sleef_cosd8_u10avx512f(a), vm::TrigC)
FXSMC_VM_R8(sl8_hypot, Sleef_hypotd8_u05avx512f(a, b), vm::HypotC)
FXSMC_VM_R8(sl8_log35, Sleef_logd8_u35avx512f(a), vm::LogC)
FXSMC_VM_R8(sl8_sin35, Sleef_sind8_u35avx512f(a), vm::TrigC)
FXSMC_VM_R8(sl8_cos35, Sleef_cosd8_u35avx512f(a), vm::TrigC)
FXSMC_VM_R8(sl8_hypot35, Sleef_hypotd8_u35avx512f(a, b), vm::HypotC)
FXSMC_VM_R8(mv8_exp, _ZGVeN8v_exp(a), vm::ExpC)
FXSMC_VM_R8(mv8_log, _ZGVeN8v_log(a), vm::LogC)
FXSMC_VM_R8(mv8_sin, _ZGVeN8v_sin(a), vm::TrigC)
FXSMC_VM_R8(mv8_cos, _ZGVeN8v_cos(a), vm::TrigC)
FXSMC_VM_R8(mv8_hypot, _ZGVeN8vv_hypot(a, b), vm::HypotC)

#define FXSMC_VM_ROW8(LIB, FN, NAME) \
  { LIB, FN, "avx512f", 8, "avx512f", NAME##_k, NAME##_c }
const vm::Variant kAvx512[] = {
    FXSMC_VM_ROW8("xsimd", "exp", xs8_exp),           FXSMC_VM_ROW8("xsimd", "log", xs8_log),
    FXSMC_VM_ROW8("xsimd", "sin", xs8_sin),           FXSMC_VM_ROW8("xsimd", "cos", xs8_cos),
    FXSMC_VM_ROW8("xsimd", "hypot", xs8_hypot),       FXSMC_VM_ROW8("xsimd", "sqrt", xs8_sqrt),
    FXSMC_VM_ROW8("sleef_u10", "exp", sl8_exp),       FXSMC_VM_ROW8("sleef_u10", "log", sl8_log),
    FXSMC_VM_ROW8("sleef_u10", "sin", sl8_sin),       FXSMC_VM_ROW8("sleef_u10", "cos", sl8_cos),
    FXSMC_VM_ROW8("sleef_u05", "hypot", sl8_hypot),   FXSMC_VM_ROW8("sleef_u35", "log", sl8_log35),
    FXSMC_VM_ROW8("sleef_u35", "sin", sl8_sin35),     FXSMC_VM_ROW8("sleef_u35", "cos", sl8_cos35),
    FXSMC_VM_ROW8("sleef_u35", "hypot", sl8_hypot35), FXSMC_VM_ROW8("libmvec", "exp", mv8_exp),
    FXSMC_VM_ROW8("libmvec", "log", mv8_log),         FXSMC_VM_ROW8("libmvec", "sin", mv8_sin),
    FXSMC_VM_ROW8("libmvec", "cos", mv8_cos),         FXSMC_VM_ROW8("libmvec", "hypot", mv8_hypot),
    FXSMC_VM_ROW8("fxsmc", "exp", fx8_exp),           FXSMC_VM_ROW8("fxsmc", "log", fx8_log),
    FXSMC_VM_ROW8("fxsmc", "sin", fx8_sin),           FXSMC_VM_ROW8("fxsmc", "cos", fx8_cos),
};

}  // namespace

std::size_t vm::variants_avx512(const Variant** table) {
  *table = kAvx512;
  return sizeof(kAvx512) / sizeof(kAvx512[0]);
}

#elif defined(FXSMC_VM_PART) && FXSMC_VM_PART == 3
// ---------------------------------------------------------------------------------------------
// Part 3: Highway 1.0 (hwy/contrib/math, when libhwy-dev is installed), its static AVX2 target.
// Highway's code sits in a per-target namespace (hwy::N_AVX2), so nothing here can be merged with
// another unit's copy. No hypot in Highway 1.0's math.
#include <hwy/highway.h>

#include <hwy/contrib/math/math-inl.h>

#if HWY_STATIC_TARGET != HWY_AVX2
#error \
    "Highway's static target is not AVX2: bench_vecmath_hwy needs -mavx2 -mfma -mbmi2 -mf16c -mpclmul -maes"
#endif

namespace {

namespace hn = hwy::HWY_NAMESPACE;
using Tag = hn::Full256<double>;

#define FXSMC_VM_HW(NAME, EXPR, CONSTS)                                       \
  void NAME##_k(const double* x, const double* y, double* o, std::size_t n) { \
    const Tag dt;                                                             \
    for (std::size_t i = 0; i < n; i += 4) {                                  \
      const auto a = hn::LoadU(dt, x + i);                                    \
      const auto b = hn::LoadU(dt, y + i);                                    \
      (void)b;                                                                \
      hn::StoreU(EXPR, dt, o + i);                                            \
    }                                                                         \
  }                                                                           \
  void NAME##_c(double* lanes, std::size_t steps) {                           \
    const Tag dt;                                                             \
    auto a = hn::LoadU(dt, lanes);                                            \
    for (std::size_t s = 0; s < steps; ++s)                                   \
      a = hn::MulAdd(EXPR, hn::Set(dt, CONSTS::c), hn::Set(dt, CONSTS::d));   \
    hn::StoreU(a, dt, lanes);                                                 \
  }

FXSMC_VM_HW(hw4_exp, hn::Exp(dt, a), vm::ExpC)
FXSMC_VM_HW(hw4_log, hn::Log(dt, a), vm::LogC)
FXSMC_VM_HW(hw4_sin, hn::Sin(dt, a), vm::TrigC)
FXSMC_VM_HW(hw4_cos, hn::Cos(dt, a), vm::TrigC)
FXSMC_VM_HW(hw4_sqrt, hn::Sqrt(a), vm::SqrtC)

const vm::Variant kHwy[] = {
    {"highway", "exp", "avx2", 4, "avx2", hw4_exp_k, hw4_exp_c},
    {"highway", "log", "avx2", 4, "avx2", hw4_log_k, hw4_log_c},
    {"highway", "sin", "avx2", 4, "avx2", hw4_sin_k, hw4_sin_c},
    {"highway", "cos", "avx2", 4, "avx2", hw4_cos_k, hw4_cos_c},
    {"highway", "sqrt", "avx2", 4, "avx2", hw4_sqrt_k, hw4_sqrt_c},
};

}  // namespace

std::size_t vm::variants_hwy(const Variant** table) {
  *table = kHwy;
  return sizeof(kHwy) / sizeof(kHwy[0]);
}

#else
// ---------------------------------------------------------------------------------------------
// Main program (-mavx2 -mfma): 4-lane kernels, scalar glibc, SLEEF/libmvec 2-lane entry points.
#include <benchmark/benchmark.h>
#include <sleef.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <random>
#include <string>
#include <vector>
#include <xsimd/xsimd.hpp>

#include "fxsmc/core/vecmath.hpp"

extern "C" {  // glibc libmvec: 'b' = SSE4 ABI (2 lanes), 'd' = AVX2 ABI (4 lanes). NOLINTBEGIN
__m128d _ZGVbN2v_exp(__m128d);
__m128d _ZGVbN2v_log(__m128d);
__m128d _ZGVbN2v_sin(__m128d);
__m128d _ZGVbN2v_cos(__m128d);
__m128d _ZGVbN2vv_hypot(__m128d, __m128d);
__m256d _ZGVdN4v_exp(__m256d);
__m256d _ZGVdN4v_log(__m256d);
__m256d _ZGVdN4v_sin(__m256d);
__m256d _ZGVdN4v_cos(__m256d);
__m256d _ZGVdN4vv_hypot(__m256d, __m256d);
}  // NOLINTEND

namespace {

using B4 = xsimd::batch<double, xsimd::fma3<xsimd::avx2> >;
// xsimd's 2-lane batch compiled here, where GCC may contract a*b+c into an FMA (-ffp-contract=fast
// is the gnu++ default): what happens to 2-lane code built inside an AVX2+FMA unit. sse4_2, not
// sse2: batch<double, sse2> is part 1's type, and one template instantiated in two units with
// different flags is one symbol to the linker (at -O2 part 1 ran this unit's contracted exp).
using B2f = xsimd::batch<double, xsimd::sse4_2>;

#define FXSMC_VM_XS(NAME, B, W, EXPR, CONSTS)                                       \
  void NAME##_k(const double* x, const double* y, double* o, std::size_t n) {       \
    for (std::size_t i = 0; i < n; i += (W)) {                                      \
      const B a = B::load_unaligned(x + i);                                         \
      const B b = B::load_unaligned(y + i);                                         \
      (void)b;                                                                      \
      (EXPR).store_unaligned(o + i);                                                \
    }                                                                               \
  }                                                                                 \
  void NAME##_c(double* lanes, std::size_t steps) {                                 \
    B a = B::load_unaligned(lanes);                                                 \
    const B b(1.0);                                                                 \
    (void)b;                                                                        \
    for (std::size_t s = 0; s < steps; ++s) a = (EXPR)*B(CONSTS::c) + B(CONSTS::d); \
    a.store_unaligned(lanes);                                                       \
  }

#define FXSMC_VM_R4(NAME, EXPR, CONSTS)                                                \
  void NAME##_k(const double* x, const double* y, double* o, std::size_t n) {          \
    for (std::size_t i = 0; i < n; i += 4) {                                           \
      const __m256d a = _mm256_loadu_pd(x + i);                                        \
      const __m256d b = _mm256_loadu_pd(y + i);                                        \
      (void)b;                                                                         \
      _mm256_storeu_pd(o + i, EXPR);                                                   \
    }                                                                                  \
  }                                                                                    \
  void NAME##_c(double* lanes, std::size_t steps) {                                    \
    __m256d a = _mm256_loadu_pd(lanes);                                                \
    const __m256d b = _mm256_set1_pd(1.0);                                             \
    (void)b;                                                                           \
    for (std::size_t s = 0; s < steps; ++s)                                            \
      a = _mm256_fmadd_pd(EXPR, _mm256_set1_pd(CONSTS::c), _mm256_set1_pd(CONSTS::d)); \
    _mm256_storeu_pd(lanes, a);                                                        \
  }

#define FXSMC_VM_R2(NAME, EXPR, CONSTS)                                       \
  void NAME##_k(const double* x, const double* y, double* o, std::size_t n) { \
    for (std::size_t i = 0; i < n; i += 2) {                                  \
      const __m128d a = _mm_loadu_pd(x + i);                                  \
      const __m128d b = _mm_loadu_pd(y + i);                                  \
      (void)b;                                                                \
      _mm_storeu_pd(o + i, EXPR);                                             \
    }                                                                         \
  }                                                                           \
  void NAME##_c(double* lanes, std::size_t steps) {                           \
    __m128d a = _mm_loadu_pd(lanes);                                          \
    const __m128d b = _mm_set1_pd(1.0);                                       \
    (void)b;                                                                  \
    for (std::size_t s = 0; s < steps; ++s)                                   \
      a = _mm_fmadd_pd(EXPR, _mm_set1_pd(CONSTS::c), _mm_set1_pd(CONSTS::d)); \
    _mm_storeu_pd(lanes, a);                                                  \
  }

// Scalar glibc, one call per element (the fxsmc library's path today).
#define FXSMC_VM_S1(NAME, EXPR, CONSTS)                                               \
  void NAME##_k(const double* x, const double* y, double* o, std::size_t n) {         \
    for (std::size_t i = 0; i < n; ++i) {                                             \
      const double a = x[i];                                                          \
      const double b = y[i];                                                          \
      (void)b;                                                                        \
      o[i] = EXPR;                                                                    \
    }                                                                                 \
  }                                                                                   \
  void NAME##_c(double* lanes, std::size_t steps) {                                   \
    double a = lanes[0];                                                              \
    const double b = 1.0;                                                             \
    (void)b;                                                                          \
    for (std::size_t s = 0; s < steps; ++s) a = std::fma(EXPR, CONSTS::c, CONSTS::d); \
    lanes[0] = a;                                                                     \
  }

FXSMC_VM_XS(xs4_exp, B4, 4, xsimd::exp(a), vm::ExpC)
FXSMC_VM_XS(xs4_log, B4, 4, xsimd::log(a), vm::LogC)
FXSMC_VM_XS(xs4_sin, B4, 4, xsimd::sin(a), vm::TrigC)
FXSMC_VM_XS(xs4_cos, B4, 4, xsimd::cos(a), vm::TrigC)
FXSMC_VM_XS(xs4_hypot, B4, 4, xsimd::hypot(a, b), vm::HypotC)
FXSMC_VM_XS(xs4_sqrt, B4, 4, xsimd::sqrt(a), vm::SqrtC)
FXSMC_VM_XS(fx4_exp, B4, 4, fxsmc::vecmath::exp(a), vm::ExpC)
FXSMC_VM_XS(fx4_log, B4, 4, fxsmc::vecmath::log(a), vm::LogC)
FXSMC_VM_XS(fx4_sin, B4, 4, fxsmc::vecmath::sin(a), vm::TrigC)
FXSMC_VM_XS(fx4_cos, B4, 4, fxsmc::vecmath::cos(a), vm::TrigC)
FXSMC_VM_XS(xs2f_exp, B2f, 2, xsimd::exp(a), vm::ExpC)
FXSMC_VM_XS(xs2f_log, B2f, 2, xsimd::log(a), vm::LogC)
FXSMC_VM_XS(xs2f_sin, B2f, 2, xsimd::sin(a), vm::TrigC)
FXSMC_VM_XS(xs2f_cos, B2f, 2, xsimd::cos(a), vm::TrigC)
FXSMC_VM_XS(xs2f_hypot, B2f, 2, xsimd::hypot(a, b), vm::HypotC)

FXSMC_VM_R4(sl4_exp, Sleef_expd4_u10avx2(a), vm::ExpC)
FXSMC_VM_R4(sl4_log, Sleef_logd4_u10avx2(a), vm::LogC)
FXSMC_VM_R4(sl4_sin, Sleef_sind4_u10avx2(a), vm::TrigC)
FXSMC_VM_R4(sl4_cos, Sleef_cosd4_u10avx2(a), vm::TrigC)
FXSMC_VM_R4(sl4_hypot, Sleef_hypotd4_u05avx2(a, b), vm::HypotC)
FXSMC_VM_R4(sl4_log35, Sleef_logd4_u35avx2(a), vm::LogC)
FXSMC_VM_R4(sl4_sin35, Sleef_sind4_u35avx2(a), vm::TrigC)
FXSMC_VM_R4(sl4_cos35, Sleef_cosd4_u35avx2(a), vm::TrigC)
FXSMC_VM_R4(sl4_hypot35, Sleef_hypotd4_u35avx2(a, b), vm::HypotC)
// SLEEF's AVX (no FMA) 4-lane build, for the bitwise comparison.
FXSMC_VM_R4(sl4a_exp, Sleef_expd4_u10avx(a), vm::ExpC)
FXSMC_VM_R4(sl4a_log, Sleef_logd4_u10avx(a), vm::LogC)
FXSMC_VM_R4(sl4a_sin, Sleef_sind4_u10avx(a), vm::TrigC)
FXSMC_VM_R4(sl4a_cos, Sleef_cosd4_u10avx(a), vm::TrigC)
FXSMC_VM_R4(sl4a_hypot, Sleef_hypotd4_u05avx(a, b), vm::HypotC)
FXSMC_VM_R2(sl2_exp, Sleef_expd2_u10sse2(a), vm::ExpC)
FXSMC_VM_R2(sl2_log, Sleef_logd2_u10sse2(a), vm::LogC)
FXSMC_VM_R2(sl2_sin, Sleef_sind2_u10sse2(a), vm::TrigC)
FXSMC_VM_R2(sl2_cos, Sleef_cosd2_u10sse2(a), vm::TrigC)
FXSMC_VM_R2(sl2_hypot, Sleef_hypotd2_u05sse2(a, b), vm::HypotC)
FXSMC_VM_R2(sl2_log35, Sleef_logd2_u35sse2(a), vm::LogC)
FXSMC_VM_R2(sl2_sin35, Sleef_sind2_u35sse2(a), vm::TrigC)
FXSMC_VM_R2(sl2_cos35, Sleef_cosd2_u35sse2(a), vm::TrigC)
FXSMC_VM_R2(sl2_hypot35, Sleef_hypotd2_u35sse2(a, b), vm::HypotC)
FXSMC_VM_R2(sl2s4_exp, Sleef_expd2_u10sse4(a), vm::ExpC)
FXSMC_VM_R2(sl2s4_log, Sleef_logd2_u10sse4(a), vm::LogC)
FXSMC_VM_R2(sl2s4_sin, Sleef_sind2_u10sse4(a), vm::TrigC)
FXSMC_VM_R2(sl2s4_cos, Sleef_cosd2_u10sse4(a), vm::TrigC)
FXSMC_VM_R2(sl2s4_hypot, Sleef_hypotd2_u05sse4(a, b), vm::HypotC)
FXSMC_VM_R2(sl2a_exp, Sleef_expd2_u10avx2128(a), vm::ExpC)
FXSMC_VM_R2(sl2a_log, Sleef_logd2_u10avx2128(a), vm::LogC)
FXSMC_VM_R2(sl2a_sin, Sleef_sind2_u10avx2128(a), vm::TrigC)
FXSMC_VM_R2(sl2a_cos, Sleef_cosd2_u10avx2128(a), vm::TrigC)
FXSMC_VM_R2(sl2a_hypot, Sleef_hypotd2_u05avx2128(a, b), vm::HypotC)

FXSMC_VM_R4(mv4_exp, _ZGVdN4v_exp(a), vm::ExpC)
FXSMC_VM_R4(mv4_log, _ZGVdN4v_log(a), vm::LogC)
FXSMC_VM_R4(mv4_sin, _ZGVdN4v_sin(a), vm::TrigC)
FXSMC_VM_R4(mv4_cos, _ZGVdN4v_cos(a), vm::TrigC)
FXSMC_VM_R4(mv4_hypot, _ZGVdN4vv_hypot(a, b), vm::HypotC)
FXSMC_VM_R2(mv2_exp, _ZGVbN2v_exp(a), vm::ExpC)
FXSMC_VM_R2(mv2_log, _ZGVbN2v_log(a), vm::LogC)
FXSMC_VM_R2(mv2_sin, _ZGVbN2v_sin(a), vm::TrigC)
FXSMC_VM_R2(mv2_cos, _ZGVbN2v_cos(a), vm::TrigC)
FXSMC_VM_R2(mv2_hypot, _ZGVbN2vv_hypot(a, b), vm::HypotC)

FXSMC_VM_S1(gl_exp, std::exp(a), vm::ExpC)
FXSMC_VM_S1(gl_log, std::log(a), vm::LogC)
FXSMC_VM_S1(gl_sin, std::sin(a), vm::TrigC)
FXSMC_VM_S1(gl_cos, std::cos(a), vm::TrigC)
FXSMC_VM_S1(gl_hypot, std::hypot(a, b), vm::HypotC)
FXSMC_VM_S1(gl_sqrt, std::sqrt(a), vm::SqrtC)

#define FXSMC_VM_ROW(LIB, FN, ISA, W, NEEDS, NAME) \
  { LIB, FN, ISA, W, NEEDS, NAME##_k, NAME##_c }
const vm::Variant kMain[] = {
    FXSMC_VM_ROW("xsimd", "exp", "fma3_avx2", 4, "avx2", xs4_exp),
    FXSMC_VM_ROW("xsimd", "log", "fma3_avx2", 4, "avx2", xs4_log),
    FXSMC_VM_ROW("xsimd", "sin", "fma3_avx2", 4, "avx2", xs4_sin),
    FXSMC_VM_ROW("xsimd", "cos", "fma3_avx2", 4, "avx2", xs4_cos),
    FXSMC_VM_ROW("xsimd", "hypot", "fma3_avx2", 4, "avx2", xs4_hypot),
    FXSMC_VM_ROW("xsimd", "sqrt", "fma3_avx2", 4, "avx2", xs4_sqrt),
    FXSMC_VM_ROW("xsimd", "exp", "sse42_fma_tu", 2, "avx2", xs2f_exp),
    FXSMC_VM_ROW("xsimd", "log", "sse42_fma_tu", 2, "avx2", xs2f_log),
    FXSMC_VM_ROW("xsimd", "sin", "sse42_fma_tu", 2, "avx2", xs2f_sin),
    FXSMC_VM_ROW("xsimd", "cos", "sse42_fma_tu", 2, "avx2", xs2f_cos),
    FXSMC_VM_ROW("xsimd", "hypot", "sse42_fma_tu", 2, "avx2", xs2f_hypot),
    FXSMC_VM_ROW("sleef_u10", "exp", "avx2", 4, "avx2", sl4_exp),
    FXSMC_VM_ROW("sleef_u10", "log", "avx2", 4, "avx2", sl4_log),
    FXSMC_VM_ROW("sleef_u10", "sin", "avx2", 4, "avx2", sl4_sin),
    FXSMC_VM_ROW("sleef_u10", "cos", "avx2", 4, "avx2", sl4_cos),
    FXSMC_VM_ROW("sleef_u05", "hypot", "avx2", 4, "avx2", sl4_hypot),
    FXSMC_VM_ROW("sleef_u10", "exp", "avx", 4, "avx", sl4a_exp),
    FXSMC_VM_ROW("sleef_u10", "log", "avx", 4, "avx", sl4a_log),
    FXSMC_VM_ROW("sleef_u10", "sin", "avx", 4, "avx", sl4a_sin),
    FXSMC_VM_ROW("sleef_u10", "cos", "avx", 4, "avx", sl4a_cos),
    FXSMC_VM_ROW("sleef_u05", "hypot", "avx", 4, "avx", sl4a_hypot),
    FXSMC_VM_ROW("sleef_u10", "exp", "avx2128", 2, "avx2", sl2a_exp),
    FXSMC_VM_ROW("sleef_u10", "log", "avx2128", 2, "avx2", sl2a_log),
    FXSMC_VM_ROW("sleef_u10", "sin", "avx2128", 2, "avx2", sl2a_sin),
    FXSMC_VM_ROW("sleef_u10", "cos", "avx2128", 2, "avx2", sl2a_cos),
    FXSMC_VM_ROW("sleef_u05", "hypot", "avx2128", 2, "avx2", sl2a_hypot),
    FXSMC_VM_ROW("sleef_u10", "exp", "sse4", 2, "sse4.1", sl2s4_exp),
    FXSMC_VM_ROW("sleef_u10", "log", "sse4", 2, "sse4.1", sl2s4_log),
    FXSMC_VM_ROW("sleef_u10", "sin", "sse4", 2, "sse4.1", sl2s4_sin),
    FXSMC_VM_ROW("sleef_u10", "cos", "sse4", 2, "sse4.1", sl2s4_cos),
    FXSMC_VM_ROW("sleef_u05", "hypot", "sse4", 2, "sse4.1", sl2s4_hypot),
    FXSMC_VM_ROW("sleef_u10", "exp", "sse2", 2, nullptr, sl2_exp),
    FXSMC_VM_ROW("sleef_u10", "log", "sse2", 2, nullptr, sl2_log),
    FXSMC_VM_ROW("sleef_u10", "sin", "sse2", 2, nullptr, sl2_sin),
    FXSMC_VM_ROW("sleef_u10", "cos", "sse2", 2, nullptr, sl2_cos),
    FXSMC_VM_ROW("sleef_u05", "hypot", "sse2", 2, nullptr, sl2_hypot),
    FXSMC_VM_ROW("sleef_u35", "log", "avx2", 4, "avx2", sl4_log35),
    FXSMC_VM_ROW("sleef_u35", "sin", "avx2", 4, "avx2", sl4_sin35),
    FXSMC_VM_ROW("sleef_u35", "cos", "avx2", 4, "avx2", sl4_cos35),
    FXSMC_VM_ROW("sleef_u35", "hypot", "avx2", 4, "avx2", sl4_hypot35),
    FXSMC_VM_ROW("sleef_u35", "log", "sse2", 2, nullptr, sl2_log35),
    FXSMC_VM_ROW("sleef_u35", "sin", "sse2", 2, nullptr, sl2_sin35),
    FXSMC_VM_ROW("sleef_u35", "cos", "sse2", 2, nullptr, sl2_cos35),
    FXSMC_VM_ROW("sleef_u35", "hypot", "sse2", 2, nullptr, sl2_hypot35),
    FXSMC_VM_ROW("libmvec", "exp", "avx2", 4, "avx2", mv4_exp),
    FXSMC_VM_ROW("libmvec", "log", "avx2", 4, "avx2", mv4_log),
    FXSMC_VM_ROW("libmvec", "sin", "avx2", 4, "avx2", mv4_sin),
    FXSMC_VM_ROW("libmvec", "cos", "avx2", 4, "avx2", mv4_cos),
    FXSMC_VM_ROW("libmvec", "hypot", "avx2", 4, "avx2", mv4_hypot),
    FXSMC_VM_ROW("libmvec", "exp", "sse4", 2, "sse4.1", mv2_exp),
    FXSMC_VM_ROW("libmvec", "log", "sse4", 2, "sse4.1", mv2_log),
    FXSMC_VM_ROW("libmvec", "sin", "sse4", 2, "sse4.1", mv2_sin),
    FXSMC_VM_ROW("libmvec", "cos", "sse4", 2, "sse4.1", mv2_cos),
    FXSMC_VM_ROW("libmvec", "hypot", "sse4", 2, "sse4.1", mv2_hypot),
    FXSMC_VM_ROW("glibc", "exp", "scalar", 1, nullptr, gl_exp),
    FXSMC_VM_ROW("glibc", "log", "scalar", 1, nullptr, gl_log),
    FXSMC_VM_ROW("glibc", "sin", "scalar", 1, nullptr, gl_sin),
    FXSMC_VM_ROW("glibc", "cos", "scalar", 1, nullptr, gl_cos),
    FXSMC_VM_ROW("glibc", "hypot", "scalar", 1, nullptr, gl_hypot),
    FXSMC_VM_ROW("glibc", "sqrt", "scalar", 1, nullptr, gl_sqrt),
    FXSMC_VM_ROW("fxsmc", "exp", "fma3_avx2", 4, "avx2", fx4_exp),
    FXSMC_VM_ROW("fxsmc", "log", "fma3_avx2", 4, "avx2", fx4_log),
    FXSMC_VM_ROW("fxsmc", "sin", "fma3_avx2", 4, "avx2", fx4_sin),
    FXSMC_VM_ROW("fxsmc", "cos", "fma3_avx2", 4, "avx2", fx4_cos),
};

std::vector<vm::Variant> all_variants() {
  std::vector<vm::Variant> v(std::begin(kMain), std::end(kMain));
  const vm::Variant* t = nullptr;
  std::size_t n = vm::variants_sse2(&t);
  v.insert(v.end(), t, t + n);
#ifdef FXSMC_VM_HAVE_HWY
  n = vm::variants_hwy(&t);
  v.insert(v.end(), t, t + n);
#endif
#ifdef FXSMC_VM_HAVE_AVX512
  n = vm::variants_avx512(&t);
  v.insert(v.end(), t, t + n);
#endif
  return v;
}

bool cpu_has(const char* needs) {
  if (needs == nullptr) return true;
  // __builtin_cpu_supports needs a literal.
  if (std::strcmp(needs, "avx") == 0) return __builtin_cpu_supports("avx") != 0;
  if (std::strcmp(needs, "avx2") == 0)
    return __builtin_cpu_supports("avx2") != 0 && __builtin_cpu_supports("fma") != 0;
  if (std::strcmp(needs, "sse4.1") == 0) return __builtin_cpu_supports("sse4.1") != 0;
  if (std::strcmp(needs, "avx512f") == 0) return __builtin_cpu_supports("avx512f") != 0;
  return false;
}

// The input ranges of fxsmc's right-hand side (issue 14): log on [1e-12, 1e3] (log-uniform: the
// small |rho| of the fixed-time powers matter), exp on [-30, 5], sin/cos on [-50, 50], hypot and
// sqrt on [-50, 50]^2 and [1e-12, 1e3].
struct Inputs {
  std::vector<double> x, y;
};

Inputs make_inputs(const std::string& fn, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Inputs in;
  in.x.resize(n);
  in.y.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = u01(rng), s = u01(rng);
    if (fn == "log" || fn == "sqrt") {
      in.x[i] = std::exp(std::log(1e-12) + r * (std::log(1e3) - std::log(1e-12)));
    } else if (fn == "exp") {
      in.x[i] = -30.0 + 35.0 * r;
    } else {  // sin, cos, hypot
      in.x[i] = -50.0 + 100.0 * r;
    }
    in.y[i] = -50.0 + 100.0 * s;
  }
  return in;
}

long double reference(const std::string& fn, double x, double y) {
  const auto lx = static_cast<long double>(x), ly = static_cast<long double>(y);
  if (fn == "exp") return expl(lx);
  if (fn == "log") return logl(lx);
  if (fn == "sin") return sinl(lx);
  if (fn == "cos") return cosl(lx);
  if (fn == "hypot") return hypotl(lx, ly);
  return sqrtl(lx);
}

// |y - ref| in units of the last place of the double nearest ref.
double ulp_error(double y, long double ref) {
  const double rd = static_cast<double>(ref);
  if (rd == 0.0) return y == 0.0 ? 0.0 : HUGE_VAL;
  const long double ulp = std::ldexp(1.0L, std::max(std::ilogb(rd) - 52, -1074));
  return static_cast<double>(std::fabs(static_cast<long double>(y) - ref) / ulp);
}

double ulp_distance(double a, double b) {
  const double m = std::max(std::fabs(a), std::fabs(b));
  if (m == 0.0) return 0.0;
  return std::fabs(a - b) / std::ldexp(1.0, std::max(std::ilogb(m) - 52, -1074));
}

std::uint64_t fnv1a(const std::vector<double>& v) {
  std::uint64_t h = 1469598103934665603ULL;
  for (double d : v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &d, sizeof bits);
    for (int k = 0; k < 8; ++k) {
      h ^= (bits >> (8 * k)) & 0xffU;
      h *= 1099511628211ULL;
    }
  }
  return h;
}

std::string label(const vm::Variant& v) {
  return std::string(v.lib) + " " + v.isa + " x" + std::to_string(v.lanes);
}

int accuracy_report() {
  constexpr std::size_t kN = 1000000;  // a multiple of 8
  const auto variants = all_variants();
  const char* fns[] = {"exp", "log", "sin", "cos", "hypot", "sqrt"};
  std::printf(
      "# max ulp error over %zu inputs vs long double libm; not_cr: share of results more\n"
      "# than 0.5 ulp off (not correctly rounded); hash: FNV-1a of the outputs (compare two\n"
      "# runs); repeat: a second call in this process gave the same bits\n",
      kN);
  std::printf("%-6s %-30s %10s %10s  %-16s %s\n", "fn", "variant", "max_ulp", "not_cr", "hash",
              "repeat");
  for (const char* fn : fns) {
    const Inputs in = make_inputs(fn, kN, 20261217);
    std::vector<long double> ref(kN);
    for (std::size_t i = 0; i < kN; ++i) ref[i] = reference(fn, in.x[i], in.y[i]);
    // The first variant of each library (in table order) is the one the others are compared to.
    struct Out {
      const vm::Variant* v;
      std::vector<double> y;
    };
    std::vector<Out> outs;
    for (const auto& v : variants) {
      if (std::strcmp(v.fn, fn) != 0) continue;
      if (!cpu_has(v.needs)) {
        std::printf("%-6s %-30s   not run: this CPU lacks %s\n", fn, label(v).c_str(), v.needs);
        continue;
      }
      std::vector<double> y(kN), y2(kN);
      v.kernel(in.x.data(), in.y.data(), y.data(), kN);
      v.kernel(in.x.data(), in.y.data(), y2.data(), kN);
      double max_ulp = 0.0;
      std::size_t above_half = 0;
      for (std::size_t i = 0; i < kN; ++i) {
        const double e = ulp_error(y[i], ref[i]);
        max_ulp = std::max(max_ulp, e);
        above_half += e > 0.5 ? 1 : 0;
      }
      const bool same = std::memcmp(y.data(), y2.data(), kN * sizeof(double)) == 0;
      std::printf("%-6s %-30s %10.3f %10.2e  %016llx %s\n", fn, label(v).c_str(), max_ulp,
                  static_cast<double>(above_half) / static_cast<double>(kN),
                  static_cast<unsigned long long>(fnv1a(y)), same ? "identical" : "DIFFERS");
      outs.push_back({&v, std::move(y)});
    }
    // Bitwise agreement between the builds of one library (2 vs 4 vs 8 lanes, FMA or not):
    // classes of bit-identical outputs, each later class compared with the first.
    std::vector<bool> done(outs.size(), false);
    for (std::size_t a = 0; a < outs.size(); ++a) {
      if (done[a]) continue;
      std::string line = std::string("  ") + fn + " " + outs[a].v->lib + ":";
      std::vector<std::size_t> reps;
      for (std::size_t b = a; b < outs.size(); ++b) {
        if (done[b] || std::strcmp(outs[a].v->lib, outs[b].v->lib) != 0) continue;
        std::string cls;
        for (std::size_t c = b; c < outs.size(); ++c) {
          if (done[c] || std::strcmp(outs[b].v->lib, outs[c].v->lib) != 0) continue;
          if (std::memcmp(outs[b].y.data(), outs[c].y.data(), kN * sizeof(double)) != 0) continue;
          cls += (cls.empty() ? "" : " = ") + std::string(outs[c].v->isa) + " x" +
                 std::to_string(outs[c].v->lanes);
          done[c] = true;
        }
        line += " [" + cls + "]";
        reps.push_back(b);
      }
      for (std::size_t r = 1; r < reps.size(); ++r) {
        std::size_t differ = 0;
        double max_d = 0.0;
        for (std::size_t i = 0; i < kN; ++i) {
          if (std::memcmp(&outs[reps[0]].y[i], &outs[reps[r]].y[i], sizeof(double)) != 0) {
            ++differ;
            max_d = std::max(max_d, ulp_distance(outs[reps[0]].y[i], outs[reps[r]].y[i]));
          }
        }
        char buf[128];
        std::snprintf(buf, sizeof buf, "; class %zu: %zu of %zu differ from class 1 (max %.0f ulp)",
                      r + 1, differ, kN, max_d);
        line += buf;
      }
      std::printf("%s%s\n", line.c_str(), reps.size() == 1 ? " bit-identical" : "");
    }
  }
  // The fixed-time power of the SIMD engine (issue 14): with p/q = 101/103 and w =
  // exp(K log|rho|), K = 1 - p/q, |rho|^(p/q) = |rho| / w; each library's own log and exp.
  const Inputs in = make_inputs("log", kN, 20261217);
  // The exponent is the double nearest 101/103, as in std::pow(x, 101.0 / 103.0); 1 - p/q is
  // exact (Sterbenz).
  const long double p_q = 101.0 / 103.0;
  const double k_exp = 1.0 - 101.0 / 103.0;
  std::printf(
      "# |rho|^(p/q) as |rho| / exp(K log|rho|), p/q = 101/103 rounded to double, K = 1 - p/q "
      "exactly,\n"
      "# |rho| in [1e-12, 1e3]: max ulp error against powl(|rho|, p/q)\n");
  for (const auto& lg : variants) {
    if (std::strcmp(lg.fn, "log") != 0 || !cpu_has(lg.needs)) continue;
    for (const auto& ex : variants) {
      if (std::strcmp(ex.fn, "exp") != 0 || std::strcmp(ex.isa, lg.isa) != 0 ||
          ex.lanes != lg.lanes || std::strncmp(ex.lib, lg.lib, 5) != 0) {
        continue;
      }
      std::vector<double> l(kN), w(kN);
      lg.kernel(in.x.data(), in.y.data(), l.data(), kN);
      for (double& v : l) v *= k_exp;
      ex.kernel(l.data(), in.y.data(), w.data(), kN);
      double max_ulp = 0.0;
      for (std::size_t i = 0; i < kN; ++i) {
        const long double ref = powl(static_cast<long double>(in.x[i]), p_q);
        max_ulp = std::max(max_ulp, ulp_error(in.x[i] / w[i], ref));
      }
      std::printf("pow    %-30s %10.3f  (log %s, exp %s)\n", label(ex).c_str(), max_ulp, lg.lib,
                  ex.lib);
    }
  }
  return 0;
}

// Throughput: kN independent inputs per iteration (16 KiB in + 8 KiB out: L1-resident).
void bm_throughput(benchmark::State& st, const vm::Variant v) {
  if (!cpu_has(v.needs)) {
    st.SkipWithError((std::string("this CPU lacks ") + v.needs + ": not measured").c_str());
    return;
  }
  constexpr std::size_t kN = 1024;
  const Inputs in = make_inputs(v.fn, kN, 7);
  std::vector<double> out(kN);
  for (auto _ : st) {
    v.kernel(in.x.data(), in.y.data(), out.data(), kN);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  st.counters["ns_per_lane"] =
      benchmark::Counter(static_cast<double>(kN), benchmark::Counter::kIsIterationInvariantRate |
                                                      benchmark::Counter::kInvert);
}

// Latency: a dependent chain of kSteps calls on all lanes at once.
void bm_latency(benchmark::State& st, const vm::Variant v) {
  if (!cpu_has(v.needs)) {
    st.SkipWithError((std::string("this CPU lacks ") + v.needs + ": not measured").c_str());
    return;
  }
  constexpr std::size_t kSteps = 256;
  double lanes[8] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
  if (std::strcmp(v.fn, "log") == 0 || std::strcmp(v.fn, "sqrt") == 0) {
    for (double& l : lanes) l += 1.5;
  }
  for (auto _ : st) {
    v.chain(lanes, kSteps);
    benchmark::DoNotOptimize(lanes);
  }
  st.counters["ns_per_call"] = benchmark::Counter(
      static_cast<double>(kSteps),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  if (!cpu_has("avx2")) {
    std::fprintf(stderr,
                 "bench_vecmath: error: built with -mavx2 -mfma; this CPU lacks AVX2/FMA\n");
    return 1;
  }
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--accuracy") == 0) return accuracy_report();
  }
#ifdef FXSMC_VM_HAVE_AVX512
  if (!cpu_has("avx512f")) {
    std::printf("bench_vecmath: this CPU has no AVX-512F: the 8-lane (avx512f) rows are skipped\n");
  }
#else
  std::printf("bench_vecmath: built without AVX-512F kernels (the compiler lacks -mavx512f)\n");
#endif
#ifndef FXSMC_VM_HAVE_HWY
  std::printf("bench_vecmath: built without the Highway rows (libhwy-dev not found)\n");
#endif
  for (const auto& v : all_variants()) {
    const std::string name =
        std::string(v.fn) + "/" + v.lib + "/" + v.isa + "/x" + std::to_string(v.lanes);
    benchmark::RegisterBenchmark(("Throughput/" + name).c_str(), bm_throughput, v);
    benchmark::RegisterBenchmark(("Latency/" + name).c_str(), bm_latency, v);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
#endif
