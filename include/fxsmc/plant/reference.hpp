/// @file
/// Reference trajectories x1d, x2d = d/dt x1d, and x2d_dot (eq. 10-11). The paper's is eq. (35).
#pragma once

#include <cmath>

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
  [[nodiscard]] RefSample operator()(double t) const noexcept {
    const double th = omega * t + phase;
    const double c = std::cos(th);
    const double s = std::sin(th);
    return {offset + amplitude * c, -amplitude * omega * s, -amplitude * omega * omega * c};
  }
};

}  // namespace fxsmc
