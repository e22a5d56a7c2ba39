/// @file
/// A serial robot from its URDF as the N-joint plant of sim/multi_loop.hpp (docs/robots.md):
///   M(q) q'' + C(q, q') q' + g(q) = tau + tau_d(t, q, q') - B q' - F sign(q') + tau_lim(q, q'),
/// M, C, g from DART (plant/urdf_robot.hpp, DART's forward dynamics), the friction and tau_d
/// computed here, inside the RHS that fxsmc's RK4 integrates.
///
/// The controllers' knowledge (plant.nominal, docs/robots.md):
/// - "fixed": joint i's controller knows a decoupled model of the two-link arm's form
///   (plant/two_link.hpp): f_i(t, x) = -(B_i / Jbar_i) x2, g_i = 1 / Jbar_i,
///   Jbar_i = 1 / [M(qbar)^-1]_ii at qbar = plant.nominal_q, delta1, delta2 of eq. (36)'s form.
/// - "diagonal" and "computed-torque": a vector nominal model. Joint i's controller designs an
///   acceleration v_i for the unit double integrator (f_i = 0, g_i = 1, B = 0, J = 1 in eq. 36)
///   and the input map turns v into the torque
///     tau = Mhat(q) v + hhat(q, qhat') + Bhat qhat'                  ("computed-torque")
///     tau_i = v_i / [Mhat(q)^-1]_ii + hhat_i(q, qhat') + Bhat_i qhat'_i  ("diagonal"),
///   Mhat, hhat = Chat qhat' + ghat evaluated by a second DART skeleton (every link's mass and
///   inertia x plant.nominal_scale) at the measured q and the observers' qhat' = x-hat2: the
///   true velocities, tau_d and the true inertia never enter it (input_map's arguments).
///   "diagonal" is the per-joint model of eq. (8), g_i = [Mhat(q)^-1]_ii (the diagonal of the
///   input matrix M^-1, as the fixed model's 1 / Jbar_i but at the measured q) and
///   f_i = -g_i (hhat_i + Bhat_i xhat2_i), written as an input map. (1 / Mhat_ii instead of
///   [Mhat^-1]_ii overestimates each joint's effective inertia: the coupling left to the
///   observers then exceeds the command and the 3-DOF arm diverges in 14 ms, docs/robots.md.)
/// What the controllers do not know (coupling, the model error, friction mismatch, tau_d)
/// reaches joint i only through its disturbance d_i = q_i'' - f_i - g_i u_i.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <limits>
#include <utility>
#include <vector>

#include "fxsmc/core/enum_names.hpp"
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
  /// The URDF's <limit lower upper> (rad or m; +-inf: none) and, with plant.limits = "spring",
  /// the limit's stiffness (N m/rad) and damping (N m s/rad); 0: the limit is not applied.
  double lower{-std::numeric_limits<double>::infinity()};
  double upper{std::numeric_limits<double>::infinity()};
  double limit_k{0.0};
  double limit_b{0.0};
  /// plant.delta1 / plant.delta2: the designer's bounds as expressions in (t, x1, xhat2).
  Expr delta1, delta2;
  bool has_delta1{false}, has_delta2{false};
  /// The limit torque at (q, q'): past a limit, -k (penetration) - b q', never pulling the joint
  /// further out (a one-sided penalty, as a contact); 0 inside [lower, upper].
  [[nodiscard]] double limit_torque(double q, double qd) const noexcept {
    if (limit_k <= 0.0) return 0.0;
    if (q > upper) return std::min(0.0, -limit_k * (q - upper) - limit_b * qd);
    if (q < lower) return std::max(0.0, -limit_k * (q - lower) - limit_b * qd);
    return 0.0;
  }
};

/// The URDF's joint position limits in the true dynamics (plant.limits): not applied, or a
/// one-sided spring-damper past each limit.
enum class UrdfLimits { kIgnore, kSpring };
FXSMC_ENUM_NAMES(UrdfLimits, {UrdfLimits::kIgnore, "ignore"}, {UrdfLimits::kSpring, "spring"});

/// What the controllers know of the arm (plant.nominal).
enum class UrdfNominal { kFixed, kDiagonal, kComputedTorque };
FXSMC_ENUM_NAMES(UrdfNominal, {UrdfNominal::kFixed, "fixed"}, {UrdfNominal::kDiagonal, "diagonal"},
                 {UrdfNominal::kComputedTorque, "computed-torque"});

/// Largest number of controlled joints a URDF configuration may have (the run path is compiled
/// for 1..kMaxUrdfJoints joints: UrdfArm<N> and the N-joint loop hold their state in fixed-size
/// arrays, one instantiation per N; 7 covers the arms people use, docs/robots.md).
inline constexpr int kMaxUrdfJoints = 7;
/// Why, in the refusal of a robot with more controlled joints.
inline constexpr const char* kMaxUrdfJointsReason =
    "the most a URDF run is compiled for: its N-joint loop keeps its state in fixed-size arrays, "
    "built once for each joint count 1 to 7 (kMaxUrdfJoints, docs/robots.md)";

/// Joint i's nominal model (what its controller knows): f_i, g_i and eta_i of the manipulator
/// form, and delta1_i, delta2_i of Assumption 2 either derived from it (eq. 36's form: the
/// manipulator model's own) or, where plant.delta1 / plant.delta2 give them, the designer's
/// expressions in (t, x1, xhat2).
class UrdfJointModel {
 public:
  UrdfJointModel() = default;
  UrdfJointModel(const ManipulatorModel& m, const UrdfJoint& j)
      : m_(m), d1_(j.delta1), d2_(j.delta2), has_d1_(j.has_delta1), has_d2_(j.has_delta2) {}
  [[nodiscard]] double f(double t, double x1, double x2) const noexcept { return m_.f(t, x1, x2); }
  [[nodiscard]] double g(double t, double x1) const noexcept { return m_.g(t, x1); }
  [[nodiscard]] double delta1(double t, double x1, double xh2) const noexcept {
    return has_d1_ ? d1_(t, x1, xh2) : m_.delta1(t, x1, xh2);
  }
  [[nodiscard]] double delta2(double t, double x1, double xh2) const noexcept {
    return has_d2_ ? d2_(t, x1, xh2) : m_.delta2(t, x1, xh2);
  }
  [[nodiscard]] double eta() const noexcept { return m_.eta(); }
  /// The manipulator-form model underneath (f, g; delta1, delta2 where no expression is given).
  [[nodiscard]] const ManipulatorModel& manipulator() const noexcept { return m_; }
  /// plant.delta1 / plant.delta2 of this joint, or nullptr where the model's own are used.
  [[nodiscard]] const Expr* delta1_expr() const noexcept { return has_d1_ ? &d1_ : nullptr; }
  [[nodiscard]] const Expr* delta2_expr() const noexcept { return has_d2_ ? &d2_ : nullptr; }

 private:
  ManipulatorModel m_;
  Expr d1_, d2_;
  bool has_d1_{false}, has_d2_{false};
};

template <int N>
class UrdfArm {
 public:
  static constexpr int kJoints = N;
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  using Model = UrdfJointModel;

  /// robot: the truth; nominal: the controllers' skeleton (its mass scale applied).
  UrdfArm(UrdfRobot robot, UrdfRobot nominal, std::vector<UrdfJoint> joints, UrdfNominal kind)
      : robot_(std::move(robot)),
        nominal_(std::move(nominal)),
        joints_(std::move(joints)),
        kind_(kind) {
    Vec qbar;
    for (int i = 0; i < N; ++i) qbar[i] = joint(i).nominal_q;
    Mat mbar;
    nominal_.mass_matrix(qbar.data(), mbar.data());
    const Mat minv = mbar.inverse();
    const bool fixed = kind == UrdfNominal::kFixed;
    for (int i = 0; i < N; ++i) {
      const UrdfJoint& j = joint(i);
      ManipulatorParams mp;
      mp.J = fixed ? 1.0 / minv(i, i) : 1.0;  // Jbar_i = 1 / [M(qbar)^-1]_ii; else v_i = q_i''
      mp.B = fixed ? j.damping : 0.0;
      mp.MGL = 0.0;
      mp.eta = j.eta;
      mp.d_dot_bound = j.d_dot_bound;
      models_[static_cast<std::size_t>(i)] = UrdfJointModel(ManipulatorModel(mp, j.c1), j);
      jbar_[static_cast<std::size_t>(i)] = mp.J;
      bbar_[static_cast<std::size_t>(i)] = mp.B;
    }
  }

  [[nodiscard]] const Model& model(int i) const noexcept {
    return models_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] double nominal_inertia(int i) const noexcept {
    return jbar_[static_cast<std::size_t>(i)];
  }
  /// B_i of joint i's model (the fixed model's damping; 0 for the vector models, whose input map
  /// adds the damping torque instead).
  [[nodiscard]] double nominal_damping(int i) const noexcept {
    return bbar_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] const UrdfRobot& robot() const noexcept { return robot_; }
  [[nodiscard]] UrdfNominal nominal() const noexcept { return kind_; }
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
      const auto s = static_cast<double>((qd[i] > 0.0) - (qd[i] < 0.0));
      f[i] = joint(i).damping * qd[i] + joint(i).coulomb * s;
    }
    return f;
  }
  /// The controllers' commands v -> the joint torques (see the file comment), from the measured
  /// q and the observers' qhat' only; "fixed": tau = v.
  [[nodiscard]] Vec input_map(const Vec& q, const Vec& qhat_dot, const Vec& v) const noexcept {
    if (kind_ == UrdfNominal::kFixed) return v;
    Vec tau;
    if (kind_ == UrdfNominal::kComputedTorque) {
      // M-hat v + h-hat in one inverse-dynamics pass (q'' = v)
      nominal_.inverse_dynamics(q.data(), qhat_dot.data(), v.data(), tau.data());
    } else {
      Mat m;
      Vec h;
      nominal_.mass_matrix(q.data(), m.data());
      nominal_.bias(q.data(), qhat_dot.data(), h.data());
      const Mat minv = m.inverse();
      tau = v.cwiseQuotient(minv.diagonal()) + h;
    }
    for (int i = 0; i < N; ++i) tau[i] += joint(i).damping * qhat_dot[i];
    return tau;
  }
  /// The joint-limit torques (plant.limits = "spring"; zero otherwise).
  [[nodiscard]] Vec limits(const Vec& q, const Vec& qd) const noexcept {
    Vec l;
    for (int i = 0; i < N; ++i) l[i] = joint(i).limit_torque(q[i], qd[i]);
    return l;
  }
  /// q'' from DART's forward dynamics at the total joint torque tau + tau_d - friction + limits.
  [[nodiscard]] Vec accel(double t, const Vec& q, const Vec& qd, const Vec& tau) const noexcept {
    const Vec total = tau + tau_d(t, q, qd) - friction(qd) + limits(q, qd);
    Vec qdd;
    robot_.forward_dynamics(q.data(), qd.data(), total.data(), qdd.data());
    return qdd;
  }

 private:
  UrdfRobot robot_;
  UrdfRobot nominal_;
  std::vector<UrdfJoint> joints_;
  UrdfNominal kind_{UrdfNominal::kFixed};
  std::array<Model, static_cast<std::size_t>(N)> models_{};
  std::array<double, static_cast<std::size_t>(N)> jbar_{};
  std::array<double, static_cast<std::size_t>(N)> bbar_{};
};

}  // namespace fxsmc
