/// @file
/// Reference trajectories x1d, x2d = d/dt x1d, and x2d_dot (eq. 10-11). The paper's is eq. (35).
#pragma once

#include <cmath>
#include <type_traits>

namespace fxsmc {

/// One sample of the desired trajectory (eq. 10: x2d = d/dt x1d).
struct RefSample {
  double x1d{0.0};      ///< rad
  double x2d{0.0};      ///< rad/s
  double x2d_dot{0.0};  ///< rad/s^2
};

/// eq. (35): x1d = c + A cos(w t + phi), x2d = -A w sin(w t + phi); the paper has A = w = 1,
/// phi = c = 0 (the offset c is used by the multi-joint configurations).
struct SinusoidReference {
  double amplitude{1.0};  ///< rad
  double omega{1.0};      ///< rad/s
  double phase{0.0};      ///< rad
  double offset{0.0};     ///< rad
  [[nodiscard]] RefSample operator()(double t) const noexcept { return at<double>(t); }
  /// With the trigonometry in S. double: the reference of every run. float: the exported
  /// single-precision controller's (fxsmc export --scalar float), for a target without a double
  /// FPU (a Cortex-M4F computes double cos/sin in software, ~2/3 of its update): the phase
  /// w t + phi is formed and reduced mod 2 pi in double (t = k Ts grows without bound; float
  /// would lose the millisecond after hours), then cos, sin and the products are taken in float.
  template <class S>
  [[nodiscard]] RefSample at(double t) const noexcept {
    if constexpr (std::is_same_v<S, double>) {
      const double th = omega * t + phase;
      const double c = std::cos(th);
      const double s = std::sin(th);
      return {offset + amplitude * c, -amplitude * omega * s, -amplitude * omega * omega * c};
    } else {
      // th = hi + lo, |th| <= pi: cos(th) = cos(hi) - sin(hi) lo, sin(th) = sin(hi) + cos(hi) lo
      // to first order in |lo| <= 2^-24 pi (Cody & Waite's split, one rounding of S left)
      const double th = std::remainder(omega * t + phase, 6.283185307179586);
      const auto hi = static_cast<S>(th);
      const auto lo = static_cast<S>(th - static_cast<double>(hi));
      const S ch = std::cos(hi);
      const S sh = std::sin(hi);
      const S c = ch - sh * lo;
      const S s = sh + ch * lo;
      const auto a = static_cast<S>(amplitude);
      const auto w = static_cast<S>(omega);
      return {offset + static_cast<double>(a * c), static_cast<double>(-a * w * s),
              static_cast<double>(-a * w * w * c)};
    }
  }
};

/// The sinusoid with its trigonometry in S (SinusoidReference::at): what an exported controller
/// of scalar S tracks, and the host's check of it (study/float_check.hpp).
template <class S>
struct SinusoidReferenceIn {
  SinusoidReference r;
  [[nodiscard]] RefSample operator()(double t) const noexcept { return r.at<S>(t); }
};

}  // namespace fxsmc
