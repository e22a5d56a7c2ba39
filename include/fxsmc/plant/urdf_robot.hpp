/// @file
/// A serial robot read from a URDF, its rigid-body dynamics computed by DART (docs/robots.md):
///   M(q) q'' + C(q, q') q' + g(q) = tau.
/// DART stays behind this pimpl, in the module fxsmc_urdf.so (src/plant/urdf_dart_module.cpp)
/// that load() loads on first use (core/module.hpp): no DART header reaches a public header, and
/// a process that reads no URDF never loads DART. DART's own joint damping, springs, Coulomb
/// friction and limits are zeroed: DART treats damping and springs implicitly with its time step
/// and friction and limits only in World::step, which fxsmc does not use. The URDF's <dynamics
/// damping friction> values are kept (urdf_damping, urdf_friction) for fxsmc to apply as torques in
/// the RHS it integrates (plant/urdf_arm.hpp). Joints not controlled are locked at their URDF zero
/// (welded).
///
/// An object may be used by one thread at a time; copies are independent and may be used on
/// different threads. Each copy owns its own DART skeleton (copy-construction clones it), and
/// the const evaluations below write that skeleton's state (q, q', tau) before DART computes:
/// the one mutation behind const (UrdfRobot::Impl::dyn, src/plant/urdf_robot.cpp).
/// Evaluations do not allocate.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fxsmc {

class Validator;

struct UrdfRobotSpec {
  std::string path;                 ///< the URDF file (already resolved against the config)
  std::string shown;                ///< the path as the configuration gives it (messages)
  std::vector<std::string> joints;  ///< joints to control, in this order; empty: every movable
  std::array<double, 3> gravity{0.0, 0.0, -9.81};  ///< m/s^2, in the URDF's world frame
  double mass_scale{1.0};  ///< every link's mass and inertia x this (a designer's model error)
};

class UrdfRobot {
 public:
  /// Reads and checks the URDF; every problem goes into `v` (key "plant.urdf" naming the file and
  /// the element, or "plant.joints[i]"). Returns nullptr when `v` gained a violation.
  [[nodiscard]] static std::unique_ptr<UrdfRobot> load(const UrdfRobotSpec& s, Validator& v);
  /// Throwing form (ConfigError), for code that builds from a validated configuration.
  [[nodiscard]] static UrdfRobot load(const UrdfRobotSpec& s);

  /// A file is read, checked and parsed by DART once per process and content: later loads of
  /// the same path with the same bytes clone the parsed skeleton (docs/robots.md, "Parsed
  /// once"). Loads are serialised (one at a time in the process).
  /// How many times this process has read and parsed a URDF (tests: once per run).
  [[nodiscard]] static long parses() noexcept;
  /// Where DART's own log goes, one line each, in fxsmc's warning format
  /// ("fxsmc: warning: plant.urdf = \"f.urdf\": DART: ..."), each distinct line once per
  /// process. Empty (the default): stderr. Returns the previous sink.
  using WarningSink = std::function<void(const std::string& line)>;
  static WarningSink set_warning_sink(WarningSink s);

  UrdfRobot(const UrdfRobot& o);
  UrdfRobot& operator=(const UrdfRobot& o);
  UrdfRobot(UrdfRobot&&) noexcept;
  UrdfRobot& operator=(UrdfRobot&&) noexcept;
  ~UrdfRobot();

  [[nodiscard]] int dofs() const noexcept;
  /// The controlled joints' names, in state order.
  [[nodiscard]] const std::vector<std::string>& joint_names() const noexcept;
  /// <dynamics damping> (N m s/rad) and <dynamics friction> (N m) of each controlled joint.
  [[nodiscard]] const std::vector<double>& urdf_damping() const noexcept;
  [[nodiscard]] const std::vector<double>& urdf_friction() const noexcept;
  /// <limit lower upper> of each controlled joint (rad or m); +-inf where the joint has none
  /// (continuous joints, or no <limit>).
  [[nodiscard]] const std::vector<double>& urdf_lower() const noexcept;
  [[nodiscard]] const std::vector<double>& urdf_upper() const noexcept;

  /// q'' from DART's forward dynamics (articulated-body algorithm) at (q, q', tau); arrays of
  /// dofs() values.
  void forward_dynamics(const double* q, const double* qd, const double* tau,
                        double* qdd) const noexcept;
  /// tau = M(q) qdd + C(q, q') q' + g(q): DART's inverse dynamics (one recursive Newton-Euler
  /// pass), what the computed-torque input map needs.
  void inverse_dynamics(const double* q, const double* qd, const double* qdd,
                        double* tau) const noexcept;
  /// M(q), column-major dofs() x dofs().
  void mass_matrix(const double* q, double* m) const noexcept;
  /// C(q, q') q' + g(q) (DART's Coriolis and gravity forces).
  void bias(const double* q, const double* qd, double* h) const noexcept;
  /// C(q, q') q' and g(q) separately.
  void coriolis(const double* q, const double* qd, double* c) const noexcept;
  void gravity(const double* q, double* g) const noexcept;
  /// Kinetic + potential energy (tests: conservation of the unactuated frictionless arm).
  [[nodiscard]] double energy(const double* q, const double* qd) const noexcept;

  /// The robot's links as DART builds them (one body per URDF link, a `world` root link left
  /// out), each listed after its parent: the kinematic chain's order (links.csv, docs/robots.md).
  [[nodiscard]] const std::vector<std::string>& link_names() const noexcept;
  /// Each link's parent, as an index into link_names(); -1 for the link fixed to the world.
  [[nodiscard]] const std::vector<int>& link_parents() const noexcept;
  /// Forward kinematics at q (dofs() values): the world-frame origin of each link's frame,
  /// x, y, z per link of link_names() into xyz (3 * link_names().size() values, m).
  void link_positions(const double* q, double* xyz) const noexcept;

  struct Impl;

 private:
  explicit UrdfRobot(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace fxsmc
