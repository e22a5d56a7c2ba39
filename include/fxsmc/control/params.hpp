/// @file
/// Method variants and gains of Table 1. The three controllers are one design with options:
///  - FFSMC (eq. 12-15): fixed-time terms B_j and the beta2 terms, switching through integrators;
///  - FTSMC (eq. 25-28): no B_j / beta2 terms (finite time), switching through integrators;
///  - OFSMC (Remark 5): fixed-time terms, switching applied directly (conventional SMC).
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "fxsmc/core/enum_names.hpp"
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

template <>
struct EnumNames<Method> {
  static constexpr std::array<EnumName<Method>, 3> kList{
      {{Method::kFfsmc, "ffsmc"}, {Method::kFtsmc, "ftsmc"}, {Method::kOfsmc, "ofsmc"}}};
};
[[nodiscard]] inline std::string_view to_string(Method v) noexcept { return enum_name(v); }
[[nodiscard]] inline bool parse_method(std::string_view s, Method& out) noexcept {
  return parse_enum(s, out);
}

/// Table 1. Index j = 0..3 is the paper's j = 1..4 (s1, s2, sigma, xi surfaces).
struct Gains {
  std::array<double, 4> a{7, 7, 30, 10};     ///< a_j of A_j(rho) = a_j rho^(p_j/q_j), eq. (12)
  std::array<double, 4> b{7, 7, 30, 10};     ///< b_j of B_j(rho) = b_j rho^(m_j/n_j), eq. (12)
  std::array<int, 4> p{101, 101, 101, 101};  ///< odd, 0 < p_j < q_j
  std::array<int, 4> q{103, 103, 103, 103};  ///< odd
  std::array<int, 4> m{105, 105, 105, 105};  ///< odd, n_j < m_j < 2 n_j
  std::array<int, 4> n{103, 103, 103, 103};  ///< odd
  std::array<double, 2> iota{0.1, 0.1};      ///< iota_1, iota_2 of eq. (13) ("t_i" in Table 1)
  std::array<double, 2> r{0.1, 0.1};         ///< r_1, r_2 of eq. (15)
  std::array<double, 5> c{1e-4, 1e-4, 1e-4, 1e-4, 1e-4};  ///< c_1..c_5 of eq. (14) ("c_v")
  double beta1{0.5};                                      ///< 0 < beta1 < 1
  double beta2{1.1};                                      ///< beta2 > 1
  /// Lower clamp on |e1| inside dA1/dt = a1 (p/q) |e1|^(p/q-1) e1' (negative exponent).
  /// NOTE(interp-9): a named, validated guard, not a bare literal.
  double singularity_eps{1e-9};
};

/// Returns the ratio p_j/q_j and m_j/n_j as OddRatio.
[[nodiscard]] inline OddRatio pq_ratio(const Gains& g, int j) { return {g.p[j], g.q[j]}; }
[[nodiscard]] inline OddRatio mn_ratio(const Gains& g, int j) { return {g.m[j], g.n[j]}; }

class Validator;
/// The paper's rules on the gains (eq. 12-15, Remark 7); every violation names its key.
void validate(const Gains& g, Validator& v, const std::string& prefix = "gains");

}  // namespace fxsmc
