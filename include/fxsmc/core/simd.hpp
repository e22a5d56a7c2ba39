/// @file
/// Batches of runs: Lanes<> for xsimd::batch<double, Arch>, one run per lane (issue 14). Included
/// only by the per-architecture translation units of the batch engine (src/study/batch_*.cpp)
/// and by tests: each is compiled for its instruction set and selected at run time
/// (study/batch.hpp), so no vector instruction reaches the common path.
///
/// Powers: |x|^e = exp(e log|x|), one log per base shared by its exponents (the issue-14 algebra);
/// |x|^(1/2) = sqrt. 0 maps to 0 by a select, as the scalar code's branch does.
/// Vector exp/log/sin/cos come from xsimd (docs/vector-math.md: measured against SLEEF and
/// libmvec).
#pragma once

#include <xsimd/xsimd.hpp>

#include "fxsmc/core/lanes.hpp"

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
  [[nodiscard]] static B sin(const B& a) noexcept { return xsimd::sin(a); }
  [[nodiscard]] static B cos(const B& a) noexcept { return xsimd::cos(a); }
  [[nodiscard]] static B exp(const B& a) noexcept { return xsimd::exp(a); }
  [[nodiscard]] static B log(const B& a) noexcept { return xsimd::log(a); }
  /// sqrt(a^2 + b^2) without the overflow of the naive form (xsimd::hypot scales).
  [[nodiscard]] static B hypot(const B& a, const B& b) noexcept { return xsimd::hypot(a, b); }
  [[nodiscard]] static B clamp(const B& a, const B& lo, const B& hi) noexcept {
    return xsimd::min(xsimd::max(a, lo), hi);
  }
  /// eq. (1): sign(0) = sign(NaN) = 0.
  [[nodiscard]] static B sign(const B& a) noexcept {
    return xsimd::select(a > B(0.0), B(1.0), B(0.0)) - xsimd::select(a < B(0.0), B(1.0), B(0.0));
  }
  /// |a|^b, 0 at a = 0. The zero lanes take log 1 = 0 instead of log 0 = -inf: xsimd's exp
  /// converts its reduction to int64 lane by lane on SSE2, and -inf -> int64 is undefined
  /// (clang's UBSan, float-cast-overflow); the lane's result is discarded either way.
  [[nodiscard]] static B abs_pow(const B& a, const B& b) noexcept {
    const B x = xsimd::abs(a);
    const Mask zero = x == B(0.0);
    return xsimd::select(zero, B(0.0), xsimd::exp(b * xsimd::log(xsimd::select(zero, B(1.0), x))));
  }
  /// |a|^e1 and |a|^e2 from one log (e1 = 1/2 in every lane: sqrt, as the scalar code).
  [[nodiscard]] static BasicPowPair<B> abs_pow_pair(const B& a, const B& e1, const B& e2) noexcept {
    const B x = xsimd::abs(a);
    const Mask zero = x == B(0.0);
    const B l = xsimd::log(xsimd::select(zero, B(1.0), x));  // as abs_pow: no exp(-inf)
    // Lane by lane, never depending on the other lanes (results.csv must not depend on how runs
    // were grouped): sqrt where e1 = 1/2, exp elsewhere; the exp is skipped when no lane needs it.
    const Mask half = e1 == B(0.5);
    const B lo =
        xsimd::all(half) ? xsimd::sqrt(x) : xsimd::select(half, xsimd::sqrt(x), xsimd::exp(e1 * l));
    return {xsimd::select(zero, B(0.0), lo), xsimd::select(zero, B(0.0), xsimd::exp(e2 * l))};
  }
  /// w^e for w > 0.
  [[nodiscard]] static B pow_pos(const B& w, const B& e) noexcept {
    return xsimd::exp(e * xsimd::log(w));
  }
};

}  // namespace fxsmc

namespace fxsmc {

/// Two batches as one value of 2W lanes: the two halves are independent chains, so their exp/log
/// latencies overlap (the AVX2 kernel runs 2 x 4 lanes). Lane w < W is lo's, w >= W is hi's.
template <class B>
struct BatchPair {
  B lo, hi;
  BatchPair() = default;
  BatchPair(double v) : lo(v), hi(v) {}  // NOLINT(google-explicit-constructor): broadcast
  BatchPair(B a, B b) : lo(a), hi(b) {}
#define FXSMC_PAIR_OP(op)                                                         \
  friend BatchPair operator op(const BatchPair& a, const BatchPair& b) noexcept { \
    return {a.lo op b.lo, a.hi op b.hi};                                          \
  }
  FXSMC_PAIR_OP(+)
  FXSMC_PAIR_OP(-)
  FXSMC_PAIR_OP(*)
  FXSMC_PAIR_OP(/)
#undef FXSMC_PAIR_OP
  friend BatchPair operator-(const BatchPair& a) noexcept { return {-a.lo, -a.hi}; }
  BatchPair& operator+=(const BatchPair& b) noexcept {
    lo += b.lo;
    hi += b.hi;
    return *this;
  }
};

/// The mask of a BatchPair.
template <class M>
struct MaskPair {
  M lo, hi;
  explicit MaskPair(bool v) : lo(v), hi(v) {}
  MaskPair(M a, M b) : lo(a), hi(b) {}
  friend MaskPair operator&(const MaskPair& a, const MaskPair& b) noexcept {
    return {a.lo & b.lo, a.hi & b.hi};
  }
};

#define FXSMC_PAIR_CMP(op)                                                            \
  template <class B>                                                                  \
  MaskPair<typename B::batch_bool_type> operator op(const BatchPair<B>& a,            \
                                                    const BatchPair<B>& b) noexcept { \
    return {a.lo op b.lo, a.hi op b.hi};                                              \
  }
FXSMC_PAIR_CMP(==)
FXSMC_PAIR_CMP(!=)
FXSMC_PAIR_CMP(<)
FXSMC_PAIR_CMP(<=)
FXSMC_PAIR_CMP(>)
FXSMC_PAIR_CMP(>=)
#undef FXSMC_PAIR_CMP

template <class B>
struct Lanes<BatchPair<B>> {
  using P = BatchPair<B>;
  using H = Lanes<B>;
  using Mask = MaskPair<typename B::batch_bool_type>;
  static constexpr int kHalf = H::kWidth;
  static constexpr int kWidth = 2 * kHalf;

  [[nodiscard]] static double get(const P& v, int lane) noexcept {
    return lane < kHalf ? H::get(v.lo, lane) : H::get(v.hi, lane - kHalf);
  }
  template <class F>
  [[nodiscard]] static P make(F&& f) {
    return {H::make([&](int w) { return f(w); }), H::make([&](int w) { return f(w + kHalf); })};
  }
  static void store(const P& v, double* out) noexcept {
    H::store(v.lo, out);
    H::store(v.hi, out + kHalf);
  }
  [[nodiscard]] static bool lane(const Mask& m, int lane) noexcept {
    return lane < kHalf ? H::lane(m.lo, lane) : H::lane(m.hi, lane - kHalf);
  }
  [[nodiscard]] static bool all(const Mask& m) noexcept { return H::all(m.lo) && H::all(m.hi); }
  [[nodiscard]] static bool none(const Mask& m) noexcept { return H::none(m.lo) && H::none(m.hi); }
  [[nodiscard]] static P select(const Mask& m, const P& a, const P& b) noexcept {
    return {H::select(m.lo, a.lo, b.lo), H::select(m.hi, a.hi, b.hi)};
  }
#define FXSMC_PAIR_FN1(fn) \
  [[nodiscard]] static P fn(const P& a) noexcept { return {H::fn(a.lo), H::fn(a.hi)}; }
  FXSMC_PAIR_FN1(abs)
  FXSMC_PAIR_FN1(sqrt)
  FXSMC_PAIR_FN1(sin)
  FXSMC_PAIR_FN1(cos)
  FXSMC_PAIR_FN1(exp)
  FXSMC_PAIR_FN1(log)
  FXSMC_PAIR_FN1(sign)
#undef FXSMC_PAIR_FN1
  [[nodiscard]] static P hypot(const P& a, const P& b) noexcept {
    return {H::hypot(a.lo, b.lo), H::hypot(a.hi, b.hi)};
  }
  [[nodiscard]] static P clamp(const P& a, const P& lo, const P& hi) noexcept {
    return {H::clamp(a.lo, lo.lo, hi.lo), H::clamp(a.hi, lo.hi, hi.hi)};
  }
  [[nodiscard]] static P abs_pow(const P& a, const P& b) noexcept {
    return {H::abs_pow(a.lo, b.lo), H::abs_pow(a.hi, b.hi)};
  }
  [[nodiscard]] static BasicPowPair<P> abs_pow_pair(const P& a, const P& e1, const P& e2) noexcept {
    const auto l = H::abs_pow_pair(a.lo, e1.lo, e2.lo);
    const auto h = H::abs_pow_pair(a.hi, e1.hi, e2.hi);
    return {{l.lo, h.lo}, {l.hi, h.hi}};
  }
  [[nodiscard]] static P pow_pos(const P& w, const P& e) noexcept {
    return {H::pow_pos(w.lo, e.lo), H::pow_pos(w.hi, e.hi)};
  }
};

}  // namespace fxsmc
