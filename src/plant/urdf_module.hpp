// The interface between libfxsmc (src/plant/urdf_robot.cpp) and the DART module fxsmc_urdf.so
// (src/plant/urdf_dart_module.cpp), loaded on first use (core/module.hpp). Both are built by the
// same compiler in the same build: C++ types cross the boundary; kUrdfModuleAbi guards the rest.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace fxsmc::urdf_module {

inline constexpr int kAbi = 1;
inline constexpr const char* kName = "fxsmc_urdf";
inline constexpr const char* kEntry = "fxsmc_urdf_load_v1";

/// One robot's rigid-body dynamics (plant/urdf_robot.hpp documents each call). One indirect call
/// per evaluation, against DART's own O(n) recursions behind it. The evaluations are non-const:
/// each sets the skeleton's state first; clone() gives an independent skeleton.
class Dynamics {
 public:
  Dynamics() = default;
  Dynamics(const Dynamics&) = delete;
  Dynamics& operator=(const Dynamics&) = delete;
  Dynamics(Dynamics&&) = delete;
  Dynamics& operator=(Dynamics&&) = delete;
  virtual ~Dynamics() = default;
  [[nodiscard]] virtual std::unique_ptr<Dynamics> clone() const = 0;
  virtual void forward_dynamics(const double* q, const double* qd, const double* tau,
                                double* qdd) noexcept = 0;
  virtual void inverse_dynamics(const double* q, const double* qd, const double* qdd,
                                double* tau) noexcept = 0;
  virtual void mass_matrix(const double* q, double* m) noexcept = 0;
  virtual void bias(const double* q, const double* qd, double* h) noexcept = 0;
  virtual void coriolis(const double* q, const double* qd, double* c) noexcept = 0;
  virtual void gravity(const double* q, double* g) noexcept = 0;
  [[nodiscard]] virtual double energy(const double* q, const double* qd) noexcept = 0;
};

/// What the module is asked to build: the checked URDF text and the controlled joints.
struct LoadArgs {
  int abi{kAbi};
  std::string text;                 ///< the URDF file's contents (already checked as XML)
  std::string path;                 ///< the file (relative mesh and package URIs)
  std::vector<std::string> joints;  ///< controlled joints, in state order (all movable, checked)
  std::array<double, 3> gravity{};  ///< m/s^2
  double mass_scale{1.0};
};

/// What it answers: the dynamics, or `error` (DART could not read the file).
struct Loaded {
  std::unique_ptr<Dynamics> dynamics;
  std::vector<double> damping;   ///< <dynamics damping> per controlled joint (N m s/rad)
  std::vector<double> friction;  ///< <dynamics friction> per controlled joint (N m)
  std::string error;
};

using LoadFn = void (*)(const LoadArgs& args, Loaded& out);

}  // namespace fxsmc::urdf_module
