/// @file
/// A serial robot from its URDF as the N-joint plant of sim/multi_loop.hpp (docs/robots.md):
///   M(q) q'' + C(q, q') q' + g(q) = tau + tau_d(t, q, q') - B q' - F sign(q'),
/// M, C, g from DART (plant/urdf_robot.hpp, DART's forward dynamics), the friction and tau_d
/// computed here, inside the RHS that fxsmc's RK4 integrates.
///
/// Remarks 1 and 6: joint i's controller knows only a nominal decoupled model of the same form
/// as the two-link arm's (plant/two_link.hpp):
///   f_i(t, x) = -(B_i / Jbar_i) x2,   g_i = 1 / Jbar_i,   Jbar_i = 1 / [M(qbar)^-1]_ii,
/// at the configuration qbar = plant.nominal_q, with delta1, delta2 of the form of eq. (36).
/// Inertia coupling, Coriolis, gravity, friction mismatch and tau_d reach joint i only through
/// its disturbance d_i.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <utility>
#include <vector>

#include "fxsmc/plant/concepts.hpp"
#include "fxsmc/plant/expression.hpp"
#include "fxsmc/plant/manipulator.hpp"
#include "fxsmc/plant/two_link.hpp"
#include "fxsmc/plant/urdf_robot.hpp"

namespace fxsmc {

/// Joint i's part of the arm: friction, its tau_d expression and its nominal model's numbers.
struct UrdfJoint {
  double damping{0.0};  ///< B_i, N m s/rad
  double coulomb{0.0};  ///< F_i, N m
  Expr tau_d;           ///< tau_d,i(t, q_i, dq_i), N m (an empty Expr: none)
  bool has_tau_d{false};
  double eta{1.0};
  double d_dot_bound{1.1};
  double nominal_q{0.0};
  double c1{1e-4};  ///< joint i's observer gain c_1 (enters its delta2, eq. 36)
};

/// Largest number of controlled joints a URDF configuration may have (the run path is compiled
/// for 1..kMaxUrdfJoints joints).
inline constexpr int kMaxUrdfJoints = 7;

template <int N>
class UrdfArm {
 public:
  static constexpr int kJoints = N;
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  using Model = ManipulatorModel;

  UrdfArm(UrdfRobot robot, std::vector<UrdfJoint> joints)
      : robot_(std::move(robot)), joints_(std::move(joints)) {
    Vec qbar;
    for (int i = 0; i < N; ++i) qbar[i] = joint(i).nominal_q;
    const Mat minv = mass(qbar).inverse();
    for (int i = 0; i < N; ++i) {
      const UrdfJoint& j = joint(i);
      ManipulatorParams mp;
      mp.J = 1.0 / minv(i, i);  // Jbar_i = 1 / [M(qbar)^-1]_ii
      mp.B = j.damping;
      mp.MGL = 0.0;
      mp.eta = j.eta;
      mp.d_dot_bound = j.d_dot_bound;
      models_[static_cast<std::size_t>(i)] = ManipulatorModel(mp, j.c1);
      jbar_[static_cast<std::size_t>(i)] = mp.J;
    }
  }

  [[nodiscard]] const Model& model(int i) const noexcept {
    return models_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] double nominal_inertia(int i) const noexcept {
    return jbar_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] const UrdfRobot& robot() const noexcept { return robot_; }
  [[nodiscard]] const UrdfJoint& joint(int i) const noexcept {
    return joints_[static_cast<std::size_t>(i)];
  }

  [[nodiscard]] Mat mass(const Vec& q) const noexcept {
    Mat m;
    robot_.mass_matrix(q.data(), m.data());
    return m;
  }
  /// tau_d(t, q, q'), the external torque (the truth; never given to a controller).
  [[nodiscard]] Vec tau_d(double t, const Vec& q, const Vec& qd) const noexcept {
    Vec d;
    for (int i = 0; i < N; ++i) d[i] = joint(i).has_tau_d ? joint(i).tau_d(t, q[i], qd[i]) : 0.0;
    return d;
  }
  /// The friction torque B q' + F sign(q') that opposes the motion.
  [[nodiscard]] Vec friction(const Vec& qd) const noexcept {
    Vec f;
    for (int i = 0; i < N; ++i) {
      const double s = static_cast<double>((qd[i] > 0.0) - (qd[i] < 0.0));
      f[i] = joint(i).damping * qd[i] + joint(i).coulomb * s;
    }
    return f;
  }
  /// q'' from DART's forward dynamics at the total joint torque tau + tau_d - friction.
  [[nodiscard]] Vec accel(double t, const Vec& q, const Vec& qd, const Vec& tau) const noexcept {
    const Vec total = tau + tau_d(t, q, qd) - friction(qd);
    Vec qdd;
    robot_.forward_dynamics(q.data(), qd.data(), total.data(), qdd.data());
    return qdd;
  }

 private:
  UrdfRobot robot_;
  std::vector<UrdfJoint> joints_;
  std::array<Model, static_cast<std::size_t>(N)> models_{};
  std::array<double, static_cast<std::size_t>(N)> jbar_{};
};

}  // namespace fxsmc
