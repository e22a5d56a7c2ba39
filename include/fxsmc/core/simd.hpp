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
  /// |a|^b, 0 at a = 0.
  [[nodiscard]] static B abs_pow(const B& a, const B& b) noexcept {
    const B x = xsimd::abs(a);
    return xsimd::select(x == B(0.0), B(0.0), xsimd::exp(b * xsimd::log(x)));
  }
  /// |a|^e1 and |a|^e2 from one log (e1 = 1/2 in every lane: sqrt, as the scalar code).
  [[nodiscard]] static BasicPowPair<B> abs_pow_pair(const B& a, const B& e1, const B& e2) noexcept {
    const B x = xsimd::abs(a);
    const B l = xsimd::log(x);
    const Mask zero = x == B(0.0);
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
