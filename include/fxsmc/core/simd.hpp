/// @file
/// Batches of runs: Lanes<> for xsimd::batch<double, Arch>, one run per lane (issue 14). Included
/// only by the per-architecture translation units of the batch engine (src/study/batch_*.cpp)
/// and by tests: each is compiled for its instruction set and selected at run time
/// (study/batch.hpp), so no vector instruction reaches the common path.
///
/// Powers: |x|^e = exp(e log|x|), one log per base shared by its exponents (the issue-14 algebra);
/// |x|^(1/2) = sqrt. 0 maps to 0 by a select, as the scalar code's branch does.
/// Vector exp/log/sin/cos are fxsmc's own (core/vecmath.hpp: within 1 ulp of glibc, cheaper than
/// xsimd's; docs/vector-math.md); sqrt, hypot and the arithmetic are xsimd's.
#pragma once

#include <xsimd/xsimd.hpp>

#include "fxsmc/core/lanes.hpp"
#include "fxsmc/core/vecmath.hpp"

namespace fxsmc {

template <class A>
struct Lanes<xsimd::batch<double, A>> {
  using B = xsimd::batch<double, A>;
  using Mask = xsimd::batch_bool<double, A>;
  static constexpr int kWidth = static_cast<int>(B::size);

  [[nodiscard]] static double get(const B& v, int lane) noexcept {
    return v.get(static_cast<std::size_t>(lane));
  }
  template <class F>
  [[nodiscard]] static B make(F&& f) {
    alignas(B::arch_type::alignment()) std::array<double, B::size> a{};
    for (std::size_t w = 0; w < B::size; ++w) a[w] = f(static_cast<int>(w));
    return B::load_aligned(a.data());
  }
  static void store(const B& v, double* out) noexcept { v.store_unaligned(out); }
  [[nodiscard]] static bool lane(const Mask& m, int lane) noexcept {
    return m.get(static_cast<std::size_t>(lane));
  }
  [[nodiscard]] static bool all(const Mask& m) noexcept { return xsimd::all(m); }
  [[nodiscard]] static bool none(const Mask& m) noexcept { return !xsimd::any(m); }
  [[nodiscard]] static B select(const Mask& m, const B& a, const B& b) noexcept {
    return xsimd::select(m, a, b);
  }
  [[nodiscard]] static B abs(const B& a) noexcept { return xsimd::abs(a); }
  [[nodiscard]] static B sqrt(const B& a) noexcept { return xsimd::sqrt(a); }
  [[nodiscard]] static B sin(const B& a) noexcept { return vecmath::sin(a); }
  [[nodiscard]] static B cos(const B& a) noexcept { return vecmath::cos(a); }
  [[nodiscard]] static B exp(const B& a) noexcept { return vecmath::exp(a); }
  [[nodiscard]] static B log(const B& a) noexcept { return vecmath::log(a); }
  /// sqrt(a^2 + b^2) without the overflow of the naive form (xsimd::hypot scales).
  [[nodiscard]] static B hypot(const B& a, const B& b) noexcept { return xsimd::hypot(a, b); }
  [[nodiscard]] static B clamp(const B& a, const B& lo, const B& hi) noexcept {
    return xsimd::min(xsimd::max(a, lo), hi);
  }
  /// eq. (1): sign(0) = sign(NaN) = 0.
  [[nodiscard]] static B sign(const B& a) noexcept {
    return xsimd::select(a > B(0.0), B(1.0), B(0.0)) - xsimd::select(a < B(0.0), B(1.0), B(0.0));
  }
  /// |a|^b, 0 at a = 0. The zero lanes take log 1 = 0 instead of log 0 = -inf (exp(b * -inf)
  /// would give 0 anyway, or NaN for b = 0); the lane's result is discarded either way.
  [[nodiscard]] static B abs_pow(const B& a, const B& b) noexcept {
    const B x = xsimd::abs(a);
    const Mask zero = x == B(0.0);
    return xsimd::select(zero, B(0.0),
                         vecmath::exp(b * vecmath::log(xsimd::select(zero, B(1.0), x))));
  }
  /// |a|^e1 and |a|^e2 from one log (e1 = 1/2 in every lane: sqrt, as the scalar code).
  [[nodiscard]] static BasicPowPair<B> abs_pow_pair(const B& a, const B& e1, const B& e2) noexcept {
    const B x = xsimd::abs(a);
    const Mask zero = x == B(0.0);
    const B l = vecmath::log(xsimd::select(zero, B(1.0), x));  // as abs_pow: no exp(-inf)
    // Lane by lane, never depending on the other lanes (results.csv must not depend on how runs
    // were grouped): sqrt where e1 = 1/2, exp elsewhere; the exp is skipped when no lane needs it.
    const Mask half = e1 == B(0.5);
    const B lo = xsimd::all(half) ? xsimd::sqrt(x)
                                  : xsimd::select(half, xsimd::sqrt(x), vecmath::exp(e1 * l));
    return {xsimd::select(zero, B(0.0), lo), xsimd::select(zero, B(0.0), vecmath::exp(e2 * l))};
  }
  /// w^e for w > 0.
  [[nodiscard]] static B pow_pos(const B& w, const B& e) noexcept {
    return vecmath::exp(e * vecmath::log(w));
  }
};

}  // namespace fxsmc

namespace fxsmc {

/// K batches as one value of K W lanes (register j holds lanes [j W, (j + 1) W)): the K
/// registers are independent chains, so their exp/log latencies overlap (issue 31: K = 2, 4, 8
/// measured per instruction set, docs/vector-math.md; the kernels' choice is in
/// src/study/batch_kernel.hpp).
template <class B, int K>
struct BatchN {
  static_assert(K >= 1);
  std::array<B, static_cast<std::size_t>(K)> r;
  BatchN() = default;
  BatchN(double v) {  // NOLINT(google-explicit-constructor): broadcast
    r.fill(B(v));
  }
#define FXSMC_BATCHN_OP(op)                                                 \
  friend BatchN operator op(const BatchN& a, const BatchN& b) noexcept {    \
    BatchN o; /* NOLINT(cppcoreguidelines-pro-type-member-init): written */ \
    for (std::size_t j = 0; j < a.r.size(); ++j) o.r[j] = a.r[j] op b.r[j]; \
    return o;                                                               \
  }
  FXSMC_BATCHN_OP(+)
  FXSMC_BATCHN_OP(-)
  FXSMC_BATCHN_OP(*)
  FXSMC_BATCHN_OP(/)
#undef FXSMC_BATCHN_OP
  friend BatchN operator-(const BatchN& a) noexcept {
    BatchN o;  // NOLINT(cppcoreguidelines-pro-type-member-init): written in full below
    for (std::size_t j = 0; j < a.r.size(); ++j) o.r[j] = -a.r[j];
    return o;
  }
  BatchN& operator+=(const BatchN& b) noexcept {
    for (std::size_t j = 0; j < r.size(); ++j) r[j] += b.r[j];
    return *this;
  }
};

/// Two registers per value (the K = 2 case).
template <class B>
using BatchPair = BatchN<B, 2>;

/// The mask of a BatchN.
template <class M, int K>
struct MaskN {
  std::array<M, static_cast<std::size_t>(K)> r;
  MaskN() = default;
  explicit MaskN(bool v) { r.fill(M(v)); }
  friend MaskN operator&(const MaskN& a, const MaskN& b) noexcept {
    MaskN o;  // NOLINT(cppcoreguidelines-pro-type-member-init): written in full below
    for (std::size_t j = 0; j < a.r.size(); ++j) o.r[j] = a.r[j] & b.r[j];
    return o;
  }
};

#define FXSMC_BATCHN_CMP(op)                                                                      \
  template <class B, int K>                                                                       \
  MaskN<typename B::batch_bool_type, K> operator op(const BatchN<B, K>& a,                        \
                                                    const BatchN<B, K>& b) noexcept {             \
    MaskN<typename B::batch_bool_type, K> o; /* NOLINT(cppcoreguidelines-pro-type-member-init) */ \
    for (std::size_t j = 0; j < a.r.size(); ++j) o.r[j] = a.r[j] op b.r[j];                       \
    return o;                                                                                     \
  }
FXSMC_BATCHN_CMP(==)
FXSMC_BATCHN_CMP(!=)
FXSMC_BATCHN_CMP(<)
FXSMC_BATCHN_CMP(<=)
FXSMC_BATCHN_CMP(>)
FXSMC_BATCHN_CMP(>=)
#undef FXSMC_BATCHN_CMP

template <class B, int K>
struct Lanes<BatchN<B, K>> {
  using P = BatchN<B, K>;
  using H = Lanes<B>;
  using Mask = MaskN<typename B::batch_bool_type, K>;
  static constexpr int kRegWidth = H::kWidth;
  static constexpr int kWidth = K * kRegWidth;
  static constexpr std::size_t kK = static_cast<std::size_t>(K);

  [[nodiscard]] static double get(const P& v, int lane) noexcept {
    return H::get(v.r[static_cast<std::size_t>(lane / kRegWidth)], lane % kRegWidth);
  }
  template <class F>
  [[nodiscard]] static P make(F&& f) {
    P o;
    for (std::size_t j = 0; j < kK; ++j) {
      const int base = static_cast<int>(j) * kRegWidth;
      o.r[j] = H::make([&](int w) { return f(w + base); });
    }
    return o;
  }
  static void store(const P& v, double* out) noexcept {
    for (std::size_t j = 0; j < kK; ++j) H::store(v.r[j], out + j * kRegWidth);
  }
  [[nodiscard]] static bool lane(const Mask& m, int lane) noexcept {
    return H::lane(m.r[static_cast<std::size_t>(lane / kRegWidth)], lane % kRegWidth);
  }
  [[nodiscard]] static bool all(const Mask& m) noexcept {
    bool a = true;
    for (std::size_t j = 0; j < kK; ++j) a = a && H::all(m.r[j]);
    return a;
  }
  [[nodiscard]] static bool none(const Mask& m) noexcept {
    bool a = true;
    for (std::size_t j = 0; j < kK; ++j) a = a && H::none(m.r[j]);
    return a;
  }
  [[nodiscard]] static P select(const Mask& m, const P& a, const P& b) noexcept {
    P o;
    for (std::size_t j = 0; j < kK; ++j) o.r[j] = H::select(m.r[j], a.r[j], b.r[j]);
    return o;
  }
#define FXSMC_BATCHN_FN1(fn)                                     \
  [[nodiscard]] static P fn(const P& a) noexcept {               \
    P o;                                                         \
    for (std::size_t j = 0; j < kK; ++j) o.r[j] = H::fn(a.r[j]); \
    return o;                                                    \
  }
  FXSMC_BATCHN_FN1(abs)
  FXSMC_BATCHN_FN1(sqrt)
  FXSMC_BATCHN_FN1(sin)
  FXSMC_BATCHN_FN1(cos)
  FXSMC_BATCHN_FN1(exp)
  FXSMC_BATCHN_FN1(log)
  FXSMC_BATCHN_FN1(sign)
#undef FXSMC_BATCHN_FN1
#define FXSMC_BATCHN_FN2(fn)                                             \
  [[nodiscard]] static P fn(const P& a, const P& b) noexcept {           \
    P o;                                                                 \
    for (std::size_t j = 0; j < kK; ++j) o.r[j] = H::fn(a.r[j], b.r[j]); \
    return o;                                                            \
  }
  FXSMC_BATCHN_FN2(hypot)
  FXSMC_BATCHN_FN2(abs_pow)
  FXSMC_BATCHN_FN2(pow_pos)
#undef FXSMC_BATCHN_FN2
  [[nodiscard]] static P clamp(const P& a, const P& lo, const P& hi) noexcept {
    P o;
    for (std::size_t j = 0; j < kK; ++j) o.r[j] = H::clamp(a.r[j], lo.r[j], hi.r[j]);
    return o;
  }
  [[nodiscard]] static BasicPowPair<P> abs_pow_pair(const P& a, const P& e1, const P& e2) noexcept {
    BasicPowPair<P> o;
    for (std::size_t j = 0; j < kK; ++j) {
      const auto p = H::abs_pow_pair(a.r[j], e1.r[j], e2.r[j]);
      o.lo.r[j] = p.lo;
      o.hi.r[j] = p.hi;
    }
    return o;
  }
};

}  // namespace fxsmc
