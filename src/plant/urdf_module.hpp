// The interface between libfxsmc (src/plant/urdf_robot.cpp) and the DART module fxsmc_urdf.so
// (src/plant/urdf_dart_module.cpp), loaded on first use (core/module.hpp). Both are built by the
// same compiler in the same build: C++ types cross the boundary; kUrdfModuleAbi guards the rest.
// parse() reads a URDF once (libfxsmc caches its Model per file, docs/robots.md); load() builds
// each robot from that Model (a clone of its skeleton). Both return DART's own log.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace fxsmc::urdf_module {

inline constexpr int kAbi = 3;
inline constexpr const char* kName = "fxsmc_urdf";
inline constexpr const char* kParseEntry = "fxsmc_urdf_parse_v3";
inline constexpr const char* kEntry = "fxsmc_urdf_load_v3";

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
  /// Forward kinematics: the world-frame origin (x, y, z) of each link's frame at q, into xyz
  /// (3 values per link of Loaded::links, in that order).
  virtual void link_positions(const double* q, double* xyz) noexcept = 0;
};

/// A URDF as DART read it, before any joint is locked (opaque to libfxsmc; never modified).
class Model {
 public:
  Model() = default;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  Model(Model&&) = delete;
  Model& operator=(Model&&) = delete;
  virtual ~Model() = default;
};

/// What the module is asked to read: the checked URDF text, its geometry removed.
struct ParseArgs {
  int abi{kAbi};
  std::string text;  ///< the URDF without <visual>, <collision>, <material> (already checked)
  std::string path;  ///< the file (its folder is DART's base URI)
};

/// What it answers: the model, or none (DART could not read the text; `error`: another ABI). `log`:
/// each line DART, urdfdom or console_bridge printed meanwhile (captured, not printed), in order.
struct Parsed {
  std::unique_ptr<Model> model;
  std::vector<std::string> log;
  std::string error;
};

/// What the module is asked to build from a parsed Model: the controlled joints.
struct LoadArgs {
  int abi{kAbi};
  const Model* model{nullptr};
  std::vector<std::string> joints;  ///< controlled joints, in state order (all movable, checked)
  std::array<double, 3> gravity{};  ///< m/s^2
  double mass_scale{1.0};
};

/// What it answers: the dynamics, or `error`.
struct Loaded {
  std::unique_ptr<Dynamics> dynamics;
  std::vector<double> damping;   ///< <dynamics damping> per controlled joint (N m s/rad)
  std::vector<double> friction;  ///< <dynamics friction> per controlled joint (N m)
  /// The skeleton's links (DART's body nodes: a link is listed after its parent; a `world` root
  /// link is not a body) and each one's parent's index in that list (-1: fixed to the world).
  std::vector<std::string> links;
  std::vector<int> link_parents;
  std::vector<std::string> log;
  std::string error;
};

using ParseFn = void (*)(const ParseArgs& args, Parsed& out);
using LoadFn = void (*)(const LoadArgs& args, Loaded& out);

}  // namespace fxsmc::urdf_module
