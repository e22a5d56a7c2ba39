/// @file
/// Method variants and gains of Table 1. The three controllers are one design with options:
///  - FFSMC (eq. 12-15): fixed-time terms B_j and the beta2 terms, switching through integrators;
///  - FTSMC (eq. 25-28): no B_j / beta2 terms (finite time), switching through integrators;
///  - OFSMC (Remark 5): fixed-time terms, switching applied directly (conventional SMC).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

#include "fxsmc/core/enum_names.hpp"
#include "fxsmc/core/lanes.hpp"
#include "fxsmc/core/math.hpp"

namespace fxsmc {

enum class Method { kFfsmc, kFtsmc, kOfsmc };

/// The options that distinguish the three methods.
struct MethodTraits {
  bool fixed_time{true};            ///< B_j(.) and the |.|^beta2 terms present (eq. 12-15 vs 25-28)
  bool integrated_switching{true};  ///< sign() enters u through u1' (eq. 13) vs directly (Remark 5)
};

[[nodiscard]] constexpr MethodTraits traits_of(Method m) noexcept {
  switch (m) {
    case Method::kFfsmc:
      return {true, true};
    case Method::kFtsmc:
      return {false, true};
    case Method::kOfsmc:
      return {true, false};
  }
  return {};
}

FXSMC_ENUM_NAMES(Method, {Method::kFfsmc, "ffsmc"}, {Method::kFtsmc, "ftsmc"},
                 {Method::kOfsmc, "ofsmc"});
[[nodiscard]] inline bool parse_method(std::string_view s, Method& out) noexcept {
  return parse_enum(s, out);
}

/// Table 1, for value type V: Gains (double) for one run, GainsT<float> for the laws in single
/// precision, a batch type with one run's gains per lane (lane_gains). Index j = 0..3 is the
/// paper's j = 1..4 (s1, s2, sigma, xi surfaces). The integer exponents stay int: in a batch they
/// are lane 0's, and the laws read every lane's p/q, m/n from BasicSurfaces.
template <class V>
struct GainsT {
  std::array<V, 4> a{V(7), V(7), V(30), V(10)};  ///< a_j of A_j(rho) = a_j rho^(p_j/q_j), eq. (12)
  std::array<V, 4> b{V(7), V(7), V(30), V(10)};  ///< b_j of B_j(rho) = b_j rho^(m_j/n_j), eq. (12)
  std::array<int, 4> p{101, 101, 101, 101};      ///< odd, 0 < p_j < q_j
  std::array<int, 4> q{103, 103, 103, 103};      ///< odd
  std::array<int, 4> m{105, 105, 105, 105};      ///< odd, n_j < m_j < 2 n_j
  std::array<int, 4> n{103, 103, 103, 103};      ///< odd
  std::array<V, 2> iota{V(0.1), V(0.1)};         ///< iota_1, iota_2 of eq. (13) ("t_i" in Table 1)
  std::array<V, 2> r{V(0.1), V(0.1)};            ///< r_1, r_2 of eq. (15)
  std::array<V, 5> c{V(1e-4), V(1e-4), V(1e-4), V(1e-4),
                     V(1e-4)};  ///< c_1..c_5 of eq. (14) ("c_v")
  V beta1 = V(0.5);             ///< 0 < beta1 < 1
  V beta2 = V(1.1);             ///< beta2 > 1
  /// Lower clamp on |e1| inside dA1/dt = a1 (p/q) |e1|^(p/q-1) e1' (negative exponent).
  /// NOTE(interp-9): a named, validated guard, not a bare literal.
  V singularity_eps = V(1e-9);
};
using Gains = GainsT<double>;

/// The gains of value type V whose lane w is gains_of(w) (a Gains); for a scalar V, gains_of(0)
/// rounded to V (the identity for double).
template <class V, class F>
[[nodiscard]] GainsT<V> lane_gains(F&& gains_of) {
  using L = Lanes<V>;
  const auto zip = [&](auto field) {
    return L::make([&](int w) { return field(static_cast<const Gains&>(gains_of(w))); });
  };
  GainsT<V> out;
  for (std::size_t j = 0; j < 4; ++j) {
    out.a[j] = zip([j](const Gains& g) { return g.a[j]; });
    out.b[j] = zip([j](const Gains& g) { return g.b[j]; });
  }
  const Gains& g0 = gains_of(0);
  out.p = g0.p;
  out.q = g0.q;
  out.m = g0.m;
  out.n = g0.n;
  for (std::size_t i = 0; i < 2; ++i) {
    out.iota[i] = zip([i](const Gains& g) { return g.iota[i]; });
    out.r[i] = zip([i](const Gains& g) { return g.r[i]; });
  }
  for (std::size_t i = 0; i < 5; ++i) out.c[i] = zip([i](const Gains& g) { return g.c[i]; });
  out.beta1 = zip([](const Gains& g) { return g.beta1; });
  out.beta2 = zip([](const Gains& g) { return g.beta2; });
  out.singularity_eps = zip([](const Gains& g) { return g.singularity_eps; });
  return out;
}

/// Returns the ratio p_j/q_j and m_j/n_j as OddRatio.
[[nodiscard]] inline OddRatio pq_ratio(const Gains& g, int j) { return {g.p[j], g.q[j]}; }
[[nodiscard]] inline OddRatio mn_ratio(const Gains& g, int j) { return {g.m[j], g.n[j]}; }

/// The rules of the gains (eq. 12-15, Remark 7), each declared once (check_gains below) and
/// read two ways: the host's validate() names the key, its value and the rule's text; an
/// exported controller (fxsmc export) has no strings or exceptions and returns the first broken
/// rule as a code (gain_rule_code).
enum class GainRule : unsigned char {
  kPositive,   ///< "must be positive and finite"
  kOdd,        ///< "must be odd (Remark 7)"
  kPBelowQ,    ///< "must satisfy 0 < p < q = {q} (eq. 12)"
  kNPositive,  ///< "must be positive (0 < n < m < 2n, eq. 12)"
  kMBetween,   ///< "must satisfy 0 < n < m < 2n with n = {n} (eq. 12)"
  kBeta1,      ///< "must satisfy 0 < beta1 < 1 (eq. 13)"
  kBeta2,      ///< "must satisfy beta2 > 1 (eq. 13)"
  kEps,        ///< "must satisfy 0 < singularity_eps < 1e-2"
};

/// The gain a rule is about: its name in the configuration ("a", "beta1", ...) and its index
/// (-1 for a scalar gain).
struct GainField {
  const char* name;
  int index;
};

/// Calls check(ok, field, value, rule, arg) for every rule of the gains, in the order the
/// messages list them; arg is the other number a rule's text names (q for kPBelowQ, n for
/// kMBetween), else 0. Heap-free and exception-free (the firmware build runs it on the target).
template <class Check>
void check_gains(const Gains& g, Check&& check) {
  const auto positive = [&](const char* name, const auto& arr) {
    for (int i = 0; i < static_cast<int>(arr.size()); ++i) {
      const double x = arr[static_cast<std::size_t>(i)];
      check(std::isfinite(x) && x > 0.0, GainField{name, i}, x, GainRule::kPositive, 0LL);
    }
  };
  positive("a", g.a);
  positive("b", g.b);
  positive("iota", g.iota);
  positive("r", g.r);
  positive("c", g.c);
  for (int j = 0; j < 4; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const long long p = g.p[u], q = g.q[u], m = g.m[u], n = g.n[u];
    check(is_odd(g.p[u]), GainField{"p", j}, static_cast<double>(p), GainRule::kOdd, 0LL);
    check(is_odd(g.q[u]), GainField{"q", j}, static_cast<double>(q), GainRule::kOdd, 0LL);
    check(is_odd(g.m[u]), GainField{"m", j}, static_cast<double>(m), GainRule::kOdd, 0LL);
    check(is_odd(g.n[u]), GainField{"n", j}, static_cast<double>(n), GainRule::kOdd, 0LL);
    check(p > 0 && p < q, GainField{"p", j}, static_cast<double>(p), GainRule::kPBelowQ, q);
    check(n > 0, GainField{"n", j}, static_cast<double>(n), GainRule::kNPositive, 0LL);
    // 2n in 64 bits: n may be as large as the reader allows (1e9).
    check(n <= 0 || (n < m && m < 2 * n), GainField{"m", j}, static_cast<double>(m),
          GainRule::kMBetween, n);
  }
  check(g.beta1 > 0.0 && g.beta1 < 1.0, GainField{"beta1", -1}, g.beta1, GainRule::kBeta1, 0LL);
  check(std::isfinite(g.beta2) && g.beta2 > 1.0, GainField{"beta2", -1}, g.beta2, GainRule::kBeta2,
        0LL);
  check(std::isfinite(g.singularity_eps) && g.singularity_eps > 0.0 && g.singularity_eps < 1e-2,
        GainField{"singularity_eps", -1}, g.singularity_eps, GainRule::kEps, 0LL);
}

/// The first broken rule of the gains as a code: 0 when every rule holds, else 1 + the rule's
/// position in check_gains' order (gain_rule_at gives its field and rule back).
[[nodiscard]] inline int gain_rule_code(const Gains& g) noexcept {
  int at = 0, first = 0;
  check_gains(g, [&](bool ok, GainField, double, GainRule, long long) {
    ++at;
    if (!ok && first == 0) first = at;
  });
  return first;
}

/// The field and rule of code (gain_rule_code) for the gains' shape; {nullptr, -1} for 0 or a
/// code past the last rule.
[[nodiscard]] inline GainField gain_rule_at(int code, GainRule* rule = nullptr) noexcept {
  int at = 0;
  GainField out{nullptr, -1};
  check_gains(Gains{}, [&](bool, GainField f, double, GainRule r, long long) {
    if (++at != code) return;
    out = f;
    if (rule != nullptr) *rule = r;
  });
  return out;
}

/// The text of a rule as the messages print it (arg: check_gains' arg).
[[nodiscard]] std::string gain_rule_text(GainRule r, long long arg);

class Validator;
/// The paper's rules on the gains (check_gains); every violation names its key
/// ("gains.p[0] = 100 must be odd (Remark 7)").
void validate(const Gains& g, Validator& v, const std::string& prefix = "gains");

}  // namespace fxsmc
