/// @file
/// The surface terms of eq. (12) / (25):  A_j(rho) = a_j rho^(p_j/q_j),  B_j(rho) = b_j
/// rho^(m_j/n_j) (odd roots, i.e. sig^(p/q), Remark 5), and their time derivatives used in eq. (13)
/// / (26):
///   d/dt A_j(rho) = a_j (p_j/q_j) |rho|^(p_j/q_j - 1) rho',   d/dt B_j likewise.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>

#include "fxsmc/control/params.hpp"
#include "fxsmc/core/lanes.hpp"
#include "fxsmc/core/math.hpp"
#include "fxsmc/core/power_group.hpp"

namespace fxsmc {

/// V = double: one run (float: in single precision); a batch (core/simd.hpp): one run per lane,
/// each with its own gains.
template <class V = double>
class BasicSurfaces {
  using L = Lanes<V>;

 public:
  BasicSurfaces() = default;
  /// fixed_time = false drops every B_j (FTSMC, eq. 25).
  BasicSurfaces(const Gains& g, bool fixed_time) requires std::is_same_v<V, double>
      : fixed_time_(fixed_time), eps_(g.singularity_eps) {
    for (int j = 0; j < 4; ++j) {
      a_[j] = g.a[j];
      b_[j] = fixed_time ? g.b[j] : 0.0;
      pq_[j] = pq_ratio(g, j).value();
      mn_[j] = mn_ratio(g, j).value();
      eps_pow_[j] = std::pow(eps_, pq_[j] - 1.0);
      // p/q + m/n = k (an integer, exactly: (p n + m q) divisible by q n) lets |rho|^(m/n) be
      // |rho|^k / |rho|^(p/q): one pow per base instead of two. Table 1: 101/103 + 105/103 = 2.
      const long num = static_cast<long>(g.p[j]) * g.n[j] + static_cast<long>(g.m[j]) * g.q[j];
      const long den = static_cast<long>(g.q[j]) * g.n[j];
      k_[j] = (den > 0 && num % den == 0 && num / den <= kMaxK) ? static_cast<int>(num / den) : 0;
    }
  }
  /// Single precision (V = float): the double surfaces' constants rounded to V, the singularity
  /// floor raised to V's smallest normal number where it is below (singularity_eps may be any
  /// value in (0, 1e-2)): eps = 1e-300 rounds to 0 in float and eps^(p/q-1) overflows (inf, then
  /// u = inf or NaN at |e1| < eps); with eps >= min, eps^(p/q-1) <= 1/min < max for every
  /// 0 < p/q < 1 (tests/test_float_controller.cpp).
  BasicSurfaces(const Gains& g, bool fixed_time) requires(kScalar<V> && !std::is_same_v<V, double>)
      : fixed_time_(fixed_time) {
    Gains gf = g;
    gf.singularity_eps =
        std::max(g.singularity_eps, static_cast<double>(std::numeric_limits<V>::min()));
    const BasicSurfaces<double> s(gf, fixed_time);
    eps_ = static_cast<V>(s.eps_);
    for (std::size_t j = 0; j < 4; ++j) {
      a_[j] = static_cast<V>(s.a_[j]);
      b_[j] = static_cast<V>(s.b_[j]);
      pq_[j] = static_cast<V>(s.pq_[j]);
      mn_[j] = static_cast<V>(s.mn_[j]);
      eps_pow_[j] = static_cast<V>(s.eps_pow_[j]);
    }
    k_ = s.k_;
  }
  /// A batch: lane w has the surfaces of gains_of(w). The k = 2 shortcut of batch_pb() is taken
  /// when every lane has k = 2.
  template <class G>
  BasicSurfaces(G&& gains_of, bool fixed_time) requires(!kScalar<V>) : fixed_time_(fixed_time) {
    std::array<BasicSurfaces<double>, static_cast<std::size_t>(L::kWidth)> s;
    for (int w = 0; w < L::kWidth; ++w) s[static_cast<std::size_t>(w)] = {gains_of(w), fixed_time};
    const auto zip = [&](auto member) {
      return L::make([&](int w) { return member(s[static_cast<std::size_t>(w)]); });
    };
    eps_ = zip([](const auto& x) { return x.eps_; });
    for (std::size_t j = 0; j < 4; ++j) {
      a_[j] = zip([j](const auto& x) { return x.a_[j]; });
      b_[j] = zip([j](const auto& x) { return x.b_[j]; });
      pq_[j] = zip([j](const auto& x) { return x.pq_[j]; });
      mn_[j] = zip([j](const auto& x) { return x.mn_[j]; });
      eps_pow_[j] = zip([j](const auto& x) { return x.eps_pow_[j]; });
      k2_[j] = zip([j](const auto& x) { return x.k_[j] == 2 ? 1.0 : 0.0; });
      k2_all_[j] = true;
      for (const auto& x : s) k2_all_[j] = k2_all_[j] && x.k_[j] == 2;
    }
  }

  /// A_j + B_j and its slope d(A_j + B_j)/d rho at one base (the clamp of dA applies).
  struct Terms {
    V ab = V(0.0);     ///< A_j(rho) + B_j(rho), eq. (12)
    V slope = V(0.0);  ///< a_j (p/q) max(|rho|, eps)^(p/q-1) + b_j (m/n) |rho|^(m/n-1)
  };

  /// The shared-|rho| evaluation used by the controller (issue 6): |rho|^(p/q) by one pow,
  /// |rho|^(m/n) from it when p/q + m/n is an integer, |rho|^(e-1) = |rho|^e / |rho|. Agrees
  /// with the literal A + B, dA + dB (below) to a few ulp (tests/test_fast_terms.cpp).
  [[nodiscard]] Terms terms(int j, V rho) const noexcept {
    if constexpr (!kScalar<V>) {
      return batch_terms(j, rho);
    } else {
      return scalar_terms(j, rho);
    }
  }

  /// A_j(rho) + B_j(rho), eq. (12), by the shared-|rho| path of terms().
  [[nodiscard]] V AB(int j, V rho) const noexcept {
    if constexpr (!kScalar<V>) {
      return batch_ab(j, rho);
    } else {
      return scalar_ab(j, rho);
    }
  }

  /// A power request (core/power_group.hpp) for terms(j, rho) (`slope`) or AB(j, rho) (the slope
  /// left 0). Its entries: |rho|^(p/q), and |rho|^(m/n) when p/q + m/n is not an integer; the
  /// rest (the k shortcut, the eps clamp, the rare pow of an underflowed |rho|^k) as terms().
  struct Request {
    const BasicSurfaces* s;
    int j;
    V rho;
    bool slope;
    using Result = Terms;
    [[nodiscard]] Result direct() const noexcept {
      return slope ? s->terms(j, rho) : Terms{s->AB(j, rho), V(0.0)};
    }
    [[gnu::always_inline]] int fill(V* b, V* e) const noexcept requires kScalar<V> {
      const V x = std::abs(rho);
      if (x == V(0.0)) return 0;
      b[0] = x;
      e[0] = s->pq_[j];
      if (!s->fixed_time_ || s->k_[j] > 0) return 1;
      b[1] = x;
      e[1] = s->mn_[j];
      return 2;
    }
    [[nodiscard, gnu::always_inline]] Result finish(const V* p) const noexcept requires kScalar<V> {
      return slope ? s->scalar_terms(j, rho, p) : Terms{s->scalar_ab(j, rho, p), V(0.0)};
    }
  };
  [[nodiscard]] Request request(int j, V rho, bool slope) const noexcept {
    return {this, j, rho, slope};
  }

 private:
  // p: the powers of Request::fill (the packed policy), nullptr: taken here by std::pow.
  [[nodiscard]] Terms scalar_terms(int j, V rho, const V* p = nullptr) const noexcept {
    using Lim = std::numeric_limits<V>;
    const V x = std::abs(rho);
    if (x == V(0.0)) return {V(0.0), a_[j] * pq_[j] * eps_pow_[j]};
    const V pa = p != nullptr ? p[0] : std::pow(x, pq_[j]);  // |rho|^(p/q)
    const V da = x >= eps_ ? pa / x : eps_pow_[j];           // max(|rho|, eps)^(p/q-1)
    if (!fixed_time_) return {sign(rho) * a_[j] * pa, a_[j] * pq_[j] * da};
    const V pb = pow_mn(j, x, pa, p);  // |rho|^(m/n)
    const bool pb_normal = pb >= Lim::min() && pb <= Lim::max();
    const V db = pb_normal ? pb / x : std::pow(x, mn_[j] - V(1.0));  // |rho|^(m/n-1)
    return {sign(rho) * (a_[j] * pa + b_[j] * pb), a_[j] * pq_[j] * da + b_[j] * mn_[j] * db};
  }

  [[nodiscard]] V scalar_ab(int j, V rho, const V* p = nullptr) const noexcept {
    const V x = std::abs(rho);
    if (x == V(0.0)) return V(0.0);
    const V pa = p != nullptr ? p[0] : std::pow(x, pq_[j]);
    if (!fixed_time_) return sign(rho) * a_[j] * pa;
    return sign(rho) * (a_[j] * pa + b_[j] * pow_mn(j, x, pa, p));
  }

  /// The batch path: one log per base, |rho|^(p/q) = exp((p/q) log|rho|). |rho|^(m/n) and
  /// |rho|^(m/n-1): with k = p/q + m/n = 2 in every lane (Table 1), r = |rho| / |rho|^(p/q) =
  /// |rho|^(m/n-1) and |rho|^(m/n) = |rho| r (no exp, and no underflow of |rho|^2); otherwise
  /// their own exp.
  struct PowB {
    V pb;  ///< |rho|^(m/n)
    V db;  ///< |rho|^(m/n-1)
  };
  [[nodiscard]] PowB batch_pb(int j, V x, V l, V pa) const noexcept {
    const V r = x / pa;
    if (k2_all_[j]) return {x * r, r};
    // Lane by lane (independent of the other lanes of the batch): the k = 2 form where k = 2.
    const auto k2 = k2_[j] != V(0.0);
    const V pb = L::exp(mn_[j] * l);
    const V db = L::exp((mn_[j] - V(1.0)) * l);
    return {L::select(k2, x * r, pb), L::select(k2, r, db)};
  }
  // The zero lanes take log 1 instead of log 0 = -inf (their results are selected away): no
  // exp(-inf), whose int64 reduction is undefined in xsimd's SSE2 exp (core/simd.hpp abs_pow).
  [[nodiscard]] Terms batch_terms(int j, V rho) const noexcept {
    const V x = L::abs(rho);
    const auto zero = x == V(0.0);
    const V l = L::log(L::select(zero, V(1.0), x));
    const V pa = L::exp(pq_[j] * l);
    const V da = L::select(x >= eps_, pa / x, eps_pow_[j]);
    const V s = L::sign(rho);
    if (!fixed_time_) {
      return {L::select(zero, V(0.0), s * a_[j] * pa), a_[j] * pq_[j] * da};
    }
    const PowB b = batch_pb(j, x, l, pa);
    return {
        L::select(zero, V(0.0), s * (a_[j] * pa + b_[j] * b.pb)),
        L::select(zero, a_[j] * pq_[j] * eps_pow_[j], a_[j] * pq_[j] * da + b_[j] * mn_[j] * b.db)};
  }
  [[nodiscard]] V batch_ab(int j, V rho) const noexcept {
    const V x = L::abs(rho);
    const auto zero = x == V(0.0);
    const V l = L::log(L::select(zero, V(1.0), x));
    const V pa = L::exp(pq_[j] * l);
    if (!fixed_time_) return L::select(zero, V(0.0), L::sign(rho) * a_[j] * pa);
    return L::select(zero, V(0.0), L::sign(rho) * (a_[j] * pa + b_[j] * batch_pb(j, x, l, pa).pb));
  }

 public:
  // The literal transcriptions of eq. (12)-(13); the reference of tests/test_fast_terms.cpp.
  /// A_j(rho) = a_j sig^(p_j/q_j)(rho), eq. (12)
  [[nodiscard]] double A(int j, double rho) const noexcept requires std::is_same_v<V, double> {
    return a_[j] * sig(rho, pq_[j]);
  }
  /// B_j(rho) = b_j sig^(m_j/n_j)(rho), eq. (12); 0 without fixed-time terms (eq. 25)
  [[nodiscard]] double B(int j, double rho) const noexcept requires std::is_same_v<V, double> {
    return fixed_time_ ? b_[j] * sig(rho, mn_[j]) : 0.0;
  }
  /// d/dt A_j = a_j (p/q) |rho|^(p/q-1) rho'. p/q < 1 makes the power singular at rho = 0;
  /// |rho| is clamped below by singularity_eps. NOTE(interp-9).
  [[nodiscard]] double dA(int j, double rho,
                          double rho_dot) const noexcept requires std::is_same_v<V, double> {
    const double r = std::max(std::abs(rho), eps_);
    return a_[j] * pq_[j] * std::pow(r, pq_[j] - 1.0) * rho_dot;
  }
  /// d/dt B_j = b_j (m/n) |rho|^(m/n-1) rho' (m/n > 1: no singularity).
  [[nodiscard]] double dB(int j, double rho,
                          double rho_dot) const noexcept requires std::is_same_v<V, double> {
    return fixed_time_ ? b_[j] * mn_[j] * abs_pow(rho, mn_[j] - 1.0) * rho_dot : 0.0;
  }
  [[nodiscard]] bool fixed_time() const noexcept { return fixed_time_; }

 private:
  static constexpr long kMaxK = 4;
  /// |rho|^(m/n) given pa = |rho|^(p/q): |rho|^k / pa when k > 0 and |rho|^k is a normal number
  /// (no underflow/overflow), else pow (k = 0 with the packed powers p: their p[1]).
  [[nodiscard]] V pow_mn(int j, V x, V pa, const V* p) const noexcept {
    using Lim = std::numeric_limits<V>;
    const int k = k_[j];
    if (k > 0) {
      V xk = x;
      for (int i = 1; i < k; ++i) xk *= x;
      if (xk >= Lim::min() && xk <= Lim::max() && pa >= Lim::min()) return xk / pa;
    } else if (p != nullptr) {
      return p[1];
    }
    return std::pow(x, mn_[j]);
  }

  template <class>
  friend class BasicSurfaces;

  bool fixed_time_{true};
  V eps_ = V(1e-9);
  std::array<V, 4> a_{};
  std::array<V, 4> b_{};
  std::array<V, 4> pq_{};
  std::array<V, 4> mn_{};
  std::array<V, 4> eps_pow_{};    ///< eps^(p/q - 1), the clamped value of |rho|^(p/q-1)
  std::array<int, 4> k_{};        ///< p/q + m/n when an integer <= kMaxK, else 0 (scalar)
  std::array<V, 4> k2_{};         ///< batch: 1 in the lanes where k = 2, else 0
  std::array<bool, 4> k2_all_{};  ///< batch: k = 2 in every lane
};

using Surfaces = BasicSurfaces<double>;

}  // namespace fxsmc
