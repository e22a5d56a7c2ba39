/// @file
/// The deployable controller of a multi-joint configuration (plant.model = "two-link" or "urdf";
/// issue 30 item 5): the MultiSampledController (sim/multi_sampled.hpp) that `fxsmc simulate`
/// runs with simulation.controller_mode = "sampled", taken from the system the one builder makes
/// (study/system.hpp with_arm_system), behind one interface for every arm type (the two-link arm,
/// UrdfArm<1..7>). One virtual call per sample: for a caller at a drive's rate (Python,
/// fxsmc.ArmController); the simulator's inner loop never goes through it.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "fxsmc/control/controller.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/sim/multi_sampled.hpp"

namespace fxsmc {

/// What joint i's controller is made of, as the one builder made it: its configuration (laws,
/// Ts, derivative source, initial state), its model's manipulator-form coefficients and the
/// texts of plant.delta1 / plant.delta2 where they replace the model's ("": the model's),
/// and its reference. fxsmc export writes a joint's controller from it.
struct JointDeployment {
  SampledControllerConfig config;
  ManipulatorCoefficients model;
  std::string delta1;
  std::string delta2;
  SinusoidReference reference;
};

/// N joints' controllers: update(t, q, tau) once per sample time.
class ArmController {
 public:
  ArmController() = default;
  ArmController(const ArmController&) = delete;
  ArmController& operator=(const ArmController&) = delete;
  ArmController(ArmController&&) = delete;
  ArmController& operator=(ArmController&&) = delete;
  virtual ~ArmController() = default;

  [[nodiscard]] virtual int joints() const noexcept = 0;
  /// One sample at time t: q[0..N) the measured joint positions -> tau[0..N) the torques after
  /// the actuator (timeseries.csv's u_i), to be held until t + Ts. No allocation.
  virtual void update(double t, const double* q, double* tau) noexcept = 0;
  [[nodiscard]] virtual double sample_time() const noexcept = 0;
  /// Joint i's command v_i of the last update (u_cmd_i: rad/s^2 for the vector nominal models).
  [[nodiscard]] virtual double command(int i) const noexcept = 0;
  /// Joint i's torque of the last update before the actuator.
  [[nodiscard]] virtual double torque_command(int i) const noexcept = 0;
  /// Joint i's signals of the last update and its state after it (c_{k+1}).
  [[nodiscard]] virtual const ControlSignals& last(int i) const noexcept = 0;
  [[nodiscard]] virtual const CtrlState& state(int i) const noexcept = 0;
  /// The same controllers at sample time ts, not yet updated (ConfigError naming
  /// simulation.sample_time for a bad ts).
  [[nodiscard]] virtual std::unique_ptr<ArmController> with_sample_time(double ts) const = 0;
  /// Joint i's controller as built (fxsmc export).
  [[nodiscard]] virtual JointDeployment deployment(int i) const = 0;
};

/// ArmController over one MultiSampledController type C.
template <class C>
class ArmControllerOf final : public ArmController {
 public:
  explicit ArmControllerOf(C c) : c_(std::move(c)) {}
  [[nodiscard]] int joints() const noexcept override { return C::kJoints; }
  void update(double t, const double* q, double* tau) noexcept override {
    typename C::Vec y;
    for (int i = 0; i < C::kJoints; ++i) y[i] = q[i];
    const typename C::Vec& u = c_.update(t, y);
    for (int i = 0; i < C::kJoints; ++i) tau[i] = u[i];
  }
  [[nodiscard]] double sample_time() const noexcept override { return c_.sample_time(); }
  [[nodiscard]] double command(int i) const noexcept override { return c_.command()[i]; }
  [[nodiscard]] double torque_command(int i) const noexcept override {
    return c_.torque_command()[i];
  }
  [[nodiscard]] const ControlSignals& last(int i) const noexcept override {
    return c_.joint(i).last();
  }
  [[nodiscard]] const CtrlState& state(int i) const noexcept override {
    return c_.joint(i).state();
  }
  [[nodiscard]] std::unique_ptr<ArmController> with_sample_time(double ts) const override {
    return std::make_unique<ArmControllerOf>(c_.with_sample_time(ts));
  }
  [[nodiscard]] JointDeployment deployment(int i) const override {
    const auto& j = c_.joint(i);
    JointDeployment d;
    d.config = j.config();
    d.reference = j.reference();
    if constexpr (requires { j.model().manipulator(); }) {  // UrdfJointModel
      d.model = j.model().manipulator().coefficients();
      if (const Expr* e = j.model().delta1_expr()) d.delta1 = e->text();
      if (const Expr* e = j.model().delta2_expr()) d.delta2 = e->text();
    } else {
      d.model = j.model().coefficients();
    }
    return d;
  }

 private:
  C c_;
};

/// The controller of a sampled multi-joint system, copied out of it (nullptr for a continuous
/// one: with_arm_system builds both kinds).
template <class Sys>
[[nodiscard]] std::unique_ptr<ArmController> arm_controller_of(const Sys& /*continuous*/) {
  return nullptr;
}
template <MultiPlant P, class Ref>
[[nodiscard]] std::unique_ptr<ArmController> arm_controller_of(
    const MultiSampledSystem<P, Ref>& sys) {
  return std::make_unique<ArmControllerOf<MultiSampledController<P, Ref>>>(sys.controller());
}

/// The controller `fxsmc simulate` runs for cfg (a multi-joint configuration in sampled mode,
/// simulation.controller_mode = "sampled"), built by the one builder. Throws ConfigError for
/// what the builder refuses (a URDF robot that cannot be loaded, a bad controller parameter)
/// and std::invalid_argument for a single-joint or a continuous-mode cfg.
[[nodiscard]] std::unique_ptr<ArmController> make_arm_controller(const RunConfig& cfg);

}  // namespace fxsmc
