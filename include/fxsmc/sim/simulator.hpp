/// @file
/// Fixed-step closed-loop simulation: t_k = t0 + k h (never accumulated), the derivative source
/// sampled once per step, the controller evaluated in every RK4 stage (controller_mode =
/// "continuous", as Simulink's fixed-step solver does), a finite/magnitude check at every step.
/// A divergence ends the run with a status and keeps what was computed so far.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "fxsmc/core/interrupt.hpp"
#include "fxsmc/sim/closed_loop.hpp"
#include "fxsmc/sim/rk4.hpp"

namespace fxsmc {

struct SimSettings {
  double t0{0.0};
  double t_final{10.0};  ///< s
  double step{1e-3};     ///< s (the paper: ode4, 0.001)
  Integrator integrator{Integrator::kRk4};
  double max_abs{1e9};   ///< a state or output beyond this magnitude counts as diverged
};

struct SimStatus {
  /// kInterrupted: SIGINT/SIGTERM arrived (core/interrupt.hpp); the caller writes nothing.
  enum class Reason { kOk, kNonFinite, kExceeded, kInterrupted };
  Reason reason{Reason::kOk};
  double t{0.0};           ///< time of the first bad sample
  std::string signal;      ///< the signal that went bad
  [[nodiscard]] bool ok() const noexcept { return reason == Reason::kOk; }
  [[nodiscard]] bool diverged() const noexcept {
    return reason == Reason::kNonFinite || reason == Reason::kExceeded;
  }
  [[nodiscard]] bool interrupted() const noexcept { return reason == Reason::kInterrupted; }
  [[nodiscard]] std::string describe() const;
};

struct SimResult {
  std::vector<Signals> log;  ///< one sample per step, t0 .. t_final (or up to the divergence)
  SimStatus status;
  double step{1e-3};
};

/// Number of steps; |n h - span| <= 1e-9 span is checked at validation (io/config.cpp).
[[nodiscard]] inline long step_count(const SimSettings& s) {
  return std::lround((s.t_final - s.t0) / s.step);
}

/// Finds the first non-finite or oversized value among the logged signals and the state.
[[nodiscard]] SimStatus check_sample(const Signals& s, const double* state, int n, double max_abs);

template <Plant P, class Ref>
[[nodiscard]] SimResult simulate(const ClosedLoop<P, Ref>& loop, const State& x0,
                                 const SimSettings& set) {
  SimResult res;
  res.step = set.step;
  const long n = step_count(set);
  const double h = set.step;
  res.log.reserve(static_cast<std::size_t>(n + 1));
  BackwardDifference bd(h);
  State x = x0;
  for (long k = 0; k <= n; ++k) {
    const double t = set.t0 + static_cast<double>(k) * h;  // t_k = t0 + k h
    if ((k & 4095) == 0 && interrupt_requested()) {  // one relaxed load every 4096 steps
      res.status = {SimStatus::Reason::kInterrupted, t, signal_name(interrupt_signal())};
      return res;
    }
    // Sampled once per step, held over the stages (only measured x1 and the DO's own ∫p).
    const RefSample r = loop.reference()(t);
    const DerivativeEstimate held = bd.push(x[kX1], r.x2d, x[kNPlant + kPInt]);
    const Signals s = loop.signals(t, x, held);
    res.status = check_sample(s, x.data(), kNx, set.max_abs);
    res.log.push_back(s);
    if (!res.status.ok()) return res;
    if (k == n) break;
    const auto f = [&](double tt, const State& xx) { return loop.rhs(tt, xx, held); };
    x = set.integrator == Integrator::kRk4 ? rk4_step(f, t, x, h) : euler_step(f, t, x, h);
  }
  return res;
}

}  // namespace fxsmc
