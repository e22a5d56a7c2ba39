/// @file
/// A two-link planar manipulator in a vertical plane with full rigid-body coupling
/// (docs/plants.md):
///   M(q) q'' + C(q, q') q' + G(q) + B q' = tau + tau_d(t, q, q'),
/// M, C, G of the planar elbow manipulator (Spong, Hutchinson & Vidyasagar, "Robot Modeling and
/// Control", Wiley 2006, ch. 7), angles from the horizontal (q1) and relative (q2).
///
/// Remarks 1 and 6: each joint i is treated as its own double integrator (8) with its own
/// observer-based controller. Joint i's controller knows only a nominal decoupled model
///   f_i(t, x) = -(B_i / Jbar_i) x2,   g_i = 1 / Jbar_i,   Jbar_i = 1 / [M(qbar)^-1]_ii,
/// taken at the nominal configuration qbar = (0, nominal_q2) (M does not depend on q1), with
/// delta1, delta2 of the same form as eq. (36). Everything else -- inertia coupling, Coriolis,
/// gravity, the inertia mismatch and tau_d -- reaches joint i only through its disturbance d_i,
/// which its disturbance observer estimates. The plant integrates the coupled dynamics.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>

#include "fxsmc/plant/concepts.hpp"
#include "fxsmc/plant/manipulator.hpp"

namespace fxsmc {

/// Default numbers: uniform slender rods of 1 kg and 1 m (lc = l/2, I = m l^2 / 12 about the
/// centre of mass), a textbook-style arm chosen for this project (see docs/plants.md).
struct TwoLinkParams {
  std::array<double, 2> m{1.0, 1.0};   ///< link masses, kg
  std::array<double, 2> l{1.0, 1.0};   ///< link lengths, m
  std::array<double, 2> lc{0.5, 0.5};  ///< joint -> centre of mass, m
  std::array<double, 2> I{1.0 / 12.0,
                          1.0 / 12.0};          ///< link inertia about its centre of mass, kg m^2
  std::array<double, 2> damping{1.0, 1.0};      ///< viscous joint friction B_i, N m s/rad
  double gravity{9.81};                         ///< m/s^2 (0: horizontal plane)
  double nominal_q2{2.0};                       ///< rad, configuration of the nominal model
  std::array<double, 2> eta{1.0, 1.0};          ///< |q_i'| bound, rad/s (Assumption 1)
  std::array<double, 2> d_dot_bound{1.1, 1.1};  ///< |d'| term of delta2, eq. (36) form
  /// External torque tau_d,i = d_norm_gain_i ||(q_i, q_i')|| + d_sin_amp_i sin(d_sin_freq_i t),
  /// eq. (35)'s form per joint, N m.
  std::array<double, 2> d_norm_gain{0.1, 0.1};
  std::array<double, 2> d_sin_amp{0.1, 0.1};
  std::array<double, 2> d_sin_freq{10.0, 10.0};
};

/// The true coupled arm (simulator only) and the nominal per-joint models (what each controller
/// gets).
class TwoLinkArm {
 public:
  static constexpr int kJoints = 2;
  using Vec = Eigen::Matrix<double, 2, 1>;
  using Mat = Eigen::Matrix<double, 2, 2>;
  using Model = ManipulatorModel;  ///< f = theta1 x2 (theta2 = 0), g = 1/Jbar, delta1/2 of eq. (36)

  TwoLinkArm() : TwoLinkArm(TwoLinkParams{}, {1e-4, 1e-4}) {}
  /// c1[i]: joint i's observer gain c_1, which enters its delta2 (eq. 36).
  TwoLinkArm(const TwoLinkParams& p, const std::array<double, 2>& c1) : p_(p) {
    const Mat minv = mass(0.0, p.nominal_q2).inverse();
    for (int i = 0; i < kJoints; ++i) {
      ManipulatorParams mp;
      mp.J = 1.0 / minv(i, i);  // Jbar_i = 1 / [M(qbar)^-1]_ii
      mp.B = p.damping[static_cast<std::size_t>(i)];
      mp.MGL = 0.0;
      mp.eta = p.eta[static_cast<std::size_t>(i)];
      mp.d_dot_bound = p.d_dot_bound[static_cast<std::size_t>(i)];
      models_[static_cast<std::size_t>(i)] = ManipulatorModel(mp, c1[static_cast<std::size_t>(i)]);
      jbar_[static_cast<std::size_t>(i)] = mp.J;
    }
  }

  [[nodiscard]] const Model& model(int i) const noexcept {
    return models_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] double nominal_inertia(int i) const noexcept {
    return jbar_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] const TwoLinkParams& params() const noexcept { return p_; }

  /// M(q) (depends on q2 only).
  [[nodiscard]] Mat mass(double /*q1*/, double q2) const noexcept {
    const auto& [m1, m2] = p_.m;
    const double l1 = p_.l[0], lc1 = p_.lc[0], lc2 = p_.lc[1];
    const double c2 = std::cos(q2);
    Mat M;
    M(0, 0) = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + p_.I[0] + p_.I[1];
    M(0, 1) = m2 * (lc2 * lc2 + l1 * lc2 * c2) + p_.I[1];
    M(1, 0) = M(0, 1);
    M(1, 1) = m2 * lc2 * lc2 + p_.I[1];
    return M;
  }
  /// C(q, q') q' with h = -m2 l1 lc2 sin q2.
  [[nodiscard]] Vec coriolis(const Vec& q, const Vec& qd) const noexcept {
    const double h = -p_.m[1] * p_.l[0] * p_.lc[1] * std::sin(q[1]);
    return {h * qd[1] * qd[0] + h * (qd[0] + qd[1]) * qd[1], -h * qd[0] * qd[0]};
  }
  /// G(q): potential m1 g lc1 sin q1 + m2 g (l1 sin q1 + lc2 sin(q1 + q2)), differentiated.
  [[nodiscard]] Vec gravity(const Vec& q) const noexcept {
    const double g = p_.gravity;
    const double c12 = std::cos(q[0] + q[1]);
    return {(p_.m[0] * p_.lc[0] + p_.m[1] * p_.l[0]) * g * std::cos(q[0]) +
                p_.m[1] * p_.lc[1] * g * c12,
            p_.m[1] * p_.lc[1] * g * c12};
  }
  /// tau_d(t, q, q'), the external torque (the truth; never given to a controller).
  [[nodiscard]] Vec tau_d(double t, const Vec& q, const Vec& qd) const noexcept {
    Vec d;
    for (int i = 0; i < kJoints; ++i) {
      const auto k = static_cast<std::size_t>(i);
      d[i] = p_.d_norm_gain[k] * std::hypot(q[i], qd[i]) +
             p_.d_sin_amp[k] * std::sin(p_.d_sin_freq[k] * t);
    }
    return d;
  }
  /// q'' = M^-1 (tau + tau_d - C q' - G - B q').
  [[nodiscard]] Vec accel(double t, const Vec& q, const Vec& qd, const Vec& tau) const noexcept {
    const Vec b{p_.damping[0] * qd[0], p_.damping[1] * qd[1]};
    const Vec rhs = tau + tau_d(t, q, qd) - coriolis(q, qd) - gravity(q) - b;
    return mass(q[0], q[1]).inverse() * rhs;  // 2x2 closed-form inverse (Eigen), no allocation
  }
  /// Total mechanical energy (tests: conserved when tau = tau_d = 0 and B = 0).
  [[nodiscard]] double energy(const Vec& q, const Vec& qd) const noexcept {
    const double g = p_.gravity;
    const double v = p_.m[0] * g * p_.lc[0] * std::sin(q[0]) +
                     p_.m[1] * g * (p_.l[0] * std::sin(q[0]) + p_.lc[1] * std::sin(q[0] + q[1]));
    return 0.5 * qd.dot(mass(q[0], q[1]) * qd) + v;
  }

 private:
  TwoLinkParams p_;
  std::array<Model, 2> models_{};
  std::array<double, 2> jbar_{};
};

/// A plant made of kJoints coupled double integrators, each with its own nominal model.
template <class P>
concept MultiPlant = requires(const P& p, double t, const typename P::Vec& v, int i) {
  { P::kJoints } -> std::convertible_to<int>;
  requires NominalModel<typename P::Model>;
  { p.model(i) } -> std::convertible_to<const typename P::Model&>;
  { p.accel(t, v, v, v) } -> std::convertible_to<typename P::Vec>;
};

}  // namespace fxsmc
