// The one composition of a multi-joint arm's run (plant.model = "two-link" and "urdf", study/
// run.cpp and run_urdf.cpp): one controller per joint, in the mode of simulation.controller_mode.
// Continuous: sim/multi_loop.hpp with a sensor and a derivative source per joint and the
// actuator's saturation; sampled: sim/multi_sampled.hpp. Internal to src/study.
#pragma once

#include <array>

#include "fxsmc/io/config.hpp"
#include "fxsmc/sim/engine.hpp"
#include "fxsmc/sim/multi_loop.hpp"
#include "fxsmc/sim/multi_sampled.hpp"

namespace fxsmc {

/// Drives `arm` with joint i's reference refs[i], controller cc[i] and initial state x0[i]
/// (the single-joint layout of eq. 34) into `sinks`. Returns the status.
template <MultiPlant Arm, class... Sinks>
SimStatus drive_arm(const Arm& arm, const std::array<SinusoidReference, Arm::kJoints>& refs,
                    const std::array<ControllerConfig, Arm::kJoints>& cc,
                    const std::array<State, Arm::kJoints>& x0, const RunConfig& cfg,
                    const StopSource* stop, Sinks&... sinks) {
  constexpr int kN = Arm::kJoints;
  if (cfg.sim.mode == ControllerMode::kSampled) {
    using SSys = MultiSampledSystem<Arm, SinusoidReference>;
    std::array<CtrlState, kN> c0;
    typename SSys::StateVec z0;
    for (int i = 0; i < kN; ++i) {
      const State& xi = x0[static_cast<std::size_t>(i)];
      c0[static_cast<std::size_t>(i)] = ctrl_part(xi);
      z0[i] = xi[kX1];
      z0[kN + i] = xi[kX2];
    }
    SSys sys(arm, refs, cc, c0, cfg.sim, cfg.extras);
    return drive(sys, z0, cfg.sim, stop, sinks...)[0];
  }
  using Sys = MultiSystem<Arm, SinusoidReference>;
  using Loop = typename Sys::Loop;
  Loop loop(arm, refs, cc);
  loop.set_saturation(cfg.extras.actuator.u_max);
  Sys sys(loop, cfg.sim.step, cfg.extras.measurement, cfg.extras.levant);
  typename Loop::MState x;
  for (int i = 0; i < kN; ++i) {
    x.template segment<kNx>(Loop::base(i)) = x0[static_cast<std::size_t>(i)];
  }
  return drive(sys, x, cfg.sim, stop, sinks...)[0];
}

}  // namespace fxsmc
