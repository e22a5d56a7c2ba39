/// @file
/// How the laws take their powers (issue 31 item 5): every power of one right-hand side is a
/// request on one base (BasicPairRequest here, BasicSurfaces::request for A_j + B_j), and the
/// requests whose bases are known at the same point of the law form a group, evaluated by a
/// power policy:
///   NativePowers (the default, the reference): each request by the exact call sequence the laws
///     always used (std::pow / sqrt for a double; the batch lanes' log/exp for a batch), so the
///     scalar engine is bit-identical to the code before groups;
///   PackedPowers (core/packed_pow.hpp, the single-run SIMD engine): the bases of a group in the
///     lanes of one register, one vector log and one vector exp for all of them.
/// A request has `direct()` (its value by the native path) and, for a double, `fill()` (its
/// bases and exponents, |base|^e with base > 0) and `finish()` (its value from those powers).
#pragma once

#include <cmath>
#include <tuple>

#include "fxsmc/core/lanes.hpp"
#include "fxsmc/core/math.hpp"

namespace fxsmc {

/// The most (base, exponent) entries one request fills.
inline constexpr int kMaxRequestEntries = 2;

/// The two powers {|x|^e1, |x|^e2} of one base, as the switching laws take them (eq. 13-15):
/// fixed_time: abs_pow_pair (sqrt for e1 = 1/2, 0 at x = 0); else |x|^e1 alone, by abs_pow (0 at
/// x = 0) or, `positive` (the w = |x̂2| + eta of eq. 27), by pow_pos. `on` = false: not needed
/// (the implicit variants take their own powers), {0, 0} and no call.
template <class V>
struct BasicPairRequest {
  V x = V(0.0);
  V e1 = V(0.5);
  V e2 = V(1.0);
  bool fixed_time{true};
  bool positive{false};
  bool on{true};

  using Result = BasicPowPair<V>;
  [[nodiscard]] Result direct() const noexcept {
    using L = Lanes<V>;
    if (!on) return {};
    if (fixed_time) return L::abs_pow_pair(x, e1, e2);
    return {positive ? L::pow_pos(x, e1) : L::abs_pow(x, e1), V(0.0)};
  }
  [[nodiscard]] bool sqrt_lo() const noexcept requires kScalar<V> {
    return fixed_time && e1 == V(0.5);
  }
  /// The entries (|x|, e) this request needs; returns their number. sqrt is not an entry.
  [[gnu::always_inline]] int fill(V* b, V* e) const noexcept requires kScalar<V> {
    if (!on || x == V(0.0)) return 0;
    const V ax = std::abs(x);
    int n = 0;
    if (!sqrt_lo()) {
      b[n] = ax;
      e[n++] = e1;
    }
    if (fixed_time) {
      b[n] = ax;
      e[n++] = e2;
    }
    return n;
  }
  [[nodiscard, gnu::always_inline]] Result finish(const V* p) const noexcept requires kScalar<V> {
    if (!on || x == V(0.0)) return {};
    int n = 0;
    const V lo = sqrt_lo() ? std::sqrt(std::abs(x)) : p[n++];
    return {lo, fixed_time ? p[n] : V(0.0)};
  }
};

/// The reference policy: every request by its own native call sequence, in order.
struct NativePowers {
  static constexpr const char* kName = "scalar";
  template <class... R>
  [[nodiscard]] static auto group(const R&... r) noexcept {
    return std::tuple<typename R::Result...>{r.direct()...};
  }
};

}  // namespace fxsmc
