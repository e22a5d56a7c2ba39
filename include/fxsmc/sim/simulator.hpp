/// @file
/// A stored run: the engine (sim/engine.hpp) with a LogSink, for the continuous single-joint loop
/// (sim/closed_loop.hpp). The study layer (study/run.hpp) composes the same engine with the
/// metric and file sinks; this is the form for library users and tests who want the samples.
#pragma once

#include <vector>

#include "fxsmc/sim/closed_loop.hpp"
#include "fxsmc/sim/engine.hpp"

namespace fxsmc {

struct SimResult {
  std::vector<Signals> log;  ///< one sample per step, t0 .. t_final (or up to the divergence)
  SimStatus status;
  double step{1e-3};
};

/// Drives `sys` from x0 and stores every sample (one joint).
template <LoopSystem S>
[[nodiscard]] SimResult simulate_system(S& sys, const typename S::StateVec& x0,
                                        const SimSettings& set, const StopSource* stop = nullptr) {
  static_assert(S::kJoints == 1 && Lanes<typename S::Value>::kWidth == 1);
  LogSink<1> log(1, static_cast<std::size_t>(step_count(set) + 1));
  SimResult res;
  res.step = set.step;
  res.status = drive(sys, x0, set, stop, log)[0];
  res.log = std::move(log.log(0, 0));
  return res;
}

/// The continuous loop of `loop` from x0 (ex: Levant, sensor, actuator; ideal by default).
template <Plant P, class Ref>
[[nodiscard]] SimResult simulate(const ClosedLoop<P, Ref>& loop, const State& x0,
                                 const SimSettings& set, const LoopExtras& ex = {},
                                 const StopSource* stop = nullptr) {
  ContinuousSystem<P, Ref> sys(loop, set.step, ex);
  return simulate_system(sys, x0, set, stop);
}

}  // namespace fxsmc
