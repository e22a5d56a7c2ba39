/// @file
/// Value types of the engine: a plain double (one run; float runs the laws in single precision)
/// or a batch of runs, one per SIMD lane (core/simd.hpp). Generic code (the laws, the plant
/// models, the closed loop) is written once against Lanes<V>: its arithmetic operators are the
/// type's own, everything else (abs, sin, the powers of eq. 12-15, selects) goes through
/// Lanes<V>. For double every operation is the scalar code it always was, so the scalar engine is
/// bit-identical to the code before batches.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "fxsmc/core/math.hpp"

namespace fxsmc {

/// Lane access and lane-wise math of a value type; a batch type specialises it (core/simd.hpp).
template <class V>
struct Lanes;

/// One run of scalar type S (double: the engine; float: the laws in single precision). For
/// double every operation is the scalar code it always was.
template <std::floating_point S>
struct ScalarLanes {
  using Mask = bool;
  static constexpr int kWidth = 1;
  [[nodiscard]] static S get(S v, int /*lane*/) noexcept { return v; }
  /// The value whose lane w is f(w).
  template <class F>
  [[nodiscard]] static S make(F&& f) {
    return static_cast<S>(f(0));
  }
  static void store(S v, S* out) noexcept { *out = v; }
  [[nodiscard]] static bool lane(bool m, int /*lane*/) noexcept { return m; }
  [[nodiscard]] static bool all(bool m) noexcept { return m; }
  [[nodiscard]] static bool none(bool m) noexcept { return !m; }
  [[nodiscard]] static S select(bool m, S a, S b) noexcept { return m ? a : b; }
  [[nodiscard]] static S abs(S a) noexcept { return std::abs(a); }
  [[nodiscard]] static S sqrt(S a) noexcept { return std::sqrt(a); }
  [[nodiscard]] static S sin(S a) noexcept { return std::sin(a); }
  [[nodiscard]] static S cos(S a) noexcept { return std::cos(a); }
  [[nodiscard]] static S hypot(S a, S b) noexcept { return std::hypot(a, b); }
  [[nodiscard]] static S clamp(S a, S lo, S hi) noexcept { return std::clamp(a, lo, hi); }
  /// eq. (1)
  [[nodiscard]] static S sign(S a) noexcept { return fxsmc::sign(a); }
  /// |a|^b, 0 at a = 0 (core/math.hpp).
  [[nodiscard]] static S abs_pow(S a, S b) noexcept { return fxsmc::abs_pow(a, b); }
  [[nodiscard]] static BasicPowPair<S> abs_pow_pair(S a, S e1, S e2) noexcept {
    return fxsmc::abs_pow_pair(a, e1, e2);
  }
  /// w^e for w > 0 (the (|x̂2| + eta)^beta term of eq. 27).
  [[nodiscard]] static S pow_pos(S w, S e) noexcept { return std::pow(w, e); }
};
template <>
struct Lanes<double> : ScalarLanes<double> {};
template <>
struct Lanes<float> : ScalarLanes<float> {};

/// One run (double or float: Eigen vectors, no lanes) rather than a batch.
template <class V>
inline constexpr bool kScalar = std::is_same_v<V, double> || std::is_same_v<V, float>;

/// The scalar type of one lane of V (V itself for a scalar).
template <class V>
using LaneScalar = std::remove_cvref_t<decltype(Lanes<V>::get(std::declval<const V&>(), 0))>;

/// N values of type V: the state vector of a batch (x + a y with a double a, as RK4 needs).
template <class V, int N>
struct LaneVec {
  /// Not zeroed by default initialisation (RK4's temporaries are written in full); LaneVec{} is 0.
  std::array<V, static_cast<std::size_t>(N)> v;
  [[nodiscard]] V& operator[](int i) noexcept { return v[static_cast<std::size_t>(i)]; }
  [[nodiscard]] const V& operator[](int i) const noexcept { return v[static_cast<std::size_t>(i)]; }
  [[nodiscard]] V* data() noexcept { return v.data(); }
  [[nodiscard]] const V* data() const noexcept { return v.data(); }
  friend LaneVec operator+(const LaneVec& a, const LaneVec& b) noexcept {
    LaneVec r;  // NOLINT(cppcoreguidelines-pro-type-member-init): written in full below
    for (std::size_t i = 0; i < a.v.size(); ++i) r.v[i] = a.v[i] + b.v[i];
    return r;
  }
  friend LaneVec operator*(double s, const LaneVec& a) noexcept {
    LaneVec r;  // NOLINT(cppcoreguidelines-pro-type-member-init): written in full below
    const V sv(s);
    for (std::size_t i = 0; i < a.v.size(); ++i) r.v[i] = sv * a.v[i];
    return r;
  }
  LaneVec& operator+=(const LaneVec& b) noexcept {
    for (std::size_t i = 0; i < v.size(); ++i) v[i] += b.v[i];
    return *this;
  }
};

/// The N-vector of value type V: Eigen's for a scalar (the scalar engine as it was), LaneVec else.
template <class V, int N>
using VecOf = std::conditional_t<kScalar<V>, Eigen::Matrix<V, N, 1>, LaneVec<V, N>>;

/// The zero N-vector of value type V.
template <class V, int N>
[[nodiscard]] VecOf<V, N> zero_vec() noexcept {
  if constexpr (kScalar<V>) {
    return Eigen::Matrix<V, N, 1>::Zero();
  } else {
    return LaneVec<V, N>{};
  }
}

}  // namespace fxsmc
