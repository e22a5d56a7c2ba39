/// @file
/// Scalar helpers of the paper's Section 2: sign (eq. 1), sig^b (Definition 1) and the real odd
/// power rho^(p/q) used by every A_j, B_j term (eq. 12).
#pragma once

#include <cmath>
#include <concepts>

namespace fxsmc {

/// eq. (1): sign(0) = 0 exactly (not copysign); sign(NaN) = 0. Branch-free (issue 6): the
/// switching signals s2, sigma, xi chatter around 0, where a branch would be mispredicted.
/// T: double (the engine) or float (core/lanes.hpp).
template <std::floating_point T>
[[nodiscard]] constexpr T sign(T a) noexcept {
  return static_cast<T>(static_cast<int>(a > T(0)) - static_cast<int>(a < T(0)));
}

/// Definition 1: sig^b(a) = |a|^b sign(a). Finite for every finite a and b > 0.
[[nodiscard]] inline double sig(double a, double b) noexcept {
  return a == 0.0 ? 0.0 : sign(a) * std::pow(std::abs(a), b);
}

/// |a|^b with |0|^b = 0 for b > 0 (the |s|^beta factors of eq. 13-15).
template <std::floating_point T>
[[nodiscard]] T abs_pow(T a, T b) noexcept {
  return a == T(0) ? T(0) : std::pow(std::abs(a), b);
}

/// |a|^e1 and |a|^e2 of one base (the |s|^beta1, |s|^beta2 pairs of eq. 13-15), for value type V
/// (a batch: core/lanes.hpp).
template <class V>
struct BasicPowPair {
  V lo = V(0.0);  ///< |a|^e1
  V hi = V(0.0);  ///< |a|^e2
};
using PowPair = BasicPowPair<double>;

/// One base, two exponents, the fewest transcendental calls (issue 6): e1 = 1/2 (Table 1's
/// beta1) is sqrt, which is correctly rounded; glibc's pow(x, 0.5) is within 1 ulp of it
/// (pow's bound is 0.52 ulp), so the pair differs from two pow calls by at most 1 ulp each.
/// Both 0 at a = 0.
template <std::floating_point T>
[[nodiscard]] BasicPowPair<T> abs_pow_pair(T a, T e1, T e2) noexcept {
  if (a == T(0)) return {};
  const T x = std::abs(a);
  return {e1 == T(0.5) ? std::sqrt(x) : std::pow(x, e1), std::pow(x, e2)};
}

/// A ratio of two odd positive integers (p/q or m/n of eq. 12). With both odd, rho^(p/q) is the
/// real odd root sign(rho)|rho|^(p/q) (std::pow of a negative base would give NaN).
struct OddRatio {
  int num{1};  ///< p_j or m_j
  int den{1};  ///< q_j or n_j
  [[nodiscard]] constexpr double value() const noexcept {
    return static_cast<double>(num) / static_cast<double>(den);
  }
};

/// rho^(p/q) for odd p, q: the real root, equal to sig^(p/q)(rho) (Remark 5).
[[nodiscard]] inline double odd_pow(double rho, const OddRatio& r) noexcept {
  return sig(rho, r.value());
}

[[nodiscard]] constexpr bool is_odd(int v) noexcept { return v % 2 != 0; }

}  // namespace fxsmc
