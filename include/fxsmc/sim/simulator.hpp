/// @file
/// Fixed-step closed-loop simulation: t_k = t0 + k h (never accumulated), the derivative source
/// sampled once per step, the controller evaluated in every RK4 stage (controller_mode =
/// "continuous", as Simulink's fixed-step solver does), a finite/magnitude check at every step.
/// A divergence ends the run with a status and keeps what was computed so far.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "fxsmc/control/levant.hpp"
#include "fxsmc/core/interrupt.hpp"
#include "fxsmc/sim/closed_loop.hpp"
#include "fxsmc/sim/measurement.hpp"
#include "fxsmc/sim/rk4.hpp"

namespace fxsmc {

/// simulation.controller_mode: "continuous" (controller in every RK4 stage, Simulink parity) or
/// "sampled" (SampledController at simulation.sample_time, u held in between; sim/sampled.hpp).
enum class ControllerMode { kContinuous, kSampled };
[[nodiscard]] std::string_view to_string(ControllerMode m) noexcept;

struct SimSettings {
  double t0{0.0};
  double t_final{10.0};  ///< s
  double step{1e-3};     ///< s (the paper: ode4, 0.001)
  Integrator integrator{Integrator::kRk4};
  double max_abs{1e9};  ///< a state or output beyond this magnitude counts as diverged
  ControllerMode mode{ControllerMode::kContinuous};
  double sample_time{0.0};  ///< s, sampled mode only (a whole multiple of step); 0 = step
  /// eq. (8) needs g(t,x1) != 0: |g| <= g_min at a step, or a sign change of g between two
  /// steps, stops the run (status kGVanished; run() turns it into a ConfigError on plant.g).
  double g_min{1e-6};
};

/// What the loop adds to the ideal one: Levant parameters (derivatives = levant), the x1 sensor
/// and the actuator. All defaults are the ideal loop.
struct LoopExtras {
  LevantParams levant{};
  MeasurementParams measurement{};
  ActuatorParams actuator{};
};

struct SimStatus {
  /// kGVanished: eq. (8) broken (|g| <= g_min); kInterrupted: SIGINT/SIGTERM arrived
  /// (core/interrupt.hpp), the caller writes nothing.
  enum class Reason { kOk, kNonFinite, kExceeded, kGVanished, kInterrupted };
  Reason reason{Reason::kOk};
  double t{0.0};       ///< time of the first bad sample
  std::string signal;  ///< the signal that went bad
  double x1{0.0};      ///< kGVanished: x1 where g came too close to 0
  double value{0.0};   ///< kGVanished: the value of g there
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

/// eq. (8): g(t_k, x1_k) must stay away from 0. `g_prev` is g at the previous step (0 at the
/// first). A non-finite x1 is left to check_sample (it reports the state that went bad).
[[nodiscard]] inline SimStatus check_g(double t, double x1, double g, double g_prev, double g_min) {
  SimStatus st;
  if (!std::isfinite(x1)) return st;
  const bool flipped = g_prev != 0.0 && ((g > 0.0) != (g_prev > 0.0));
  if (!std::isfinite(g) || std::abs(g) <= g_min || flipped) {
    st.reason = SimStatus::Reason::kGVanished;
    st.t = t;
    st.signal = "g";
    st.x1 = x1;
    st.value = g;
  }
  return st;
}

// GCC 12 reports a false -Wmaybe-uninitialized on the engaged std::optional<double> y_held
// captured by the stage lambda (GCC bug 80635); the value is always initialised when read.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
/// Continuous mode, observer form (odeint style): calls `observe(const Signals&)` once per step,
/// t0 .. t_final or up to and including the first bad sample, and stores nothing. Returns the
/// status. With `ex.measurement` active, the sensor is sampled once per step and the held output
/// is what the derivative source AND the controller see in every stage; the actuator saturates
/// the u that drives the plant (the loop's own set_actuator is overridden by ex).
template <Plant P, class Ref, class Observer>
SimStatus simulate_observe(const ClosedLoop<P, Ref>& loop_in, const State& x0,
                           const SimSettings& set, Observer&& observe, const LoopExtras& ex = {}) {
  ClosedLoop<P, Ref> loop = loop_in;
  loop.set_actuator(ex.actuator);
  const long n = step_count(set);
  const double h = set.step;
  const bool levant = loop.controller().config().derivatives == DerivativeSource::kLevant;
  BackwardDifference bd(h);
  std::optional<LevantSource> lev;
  if (levant) lev.emplace(ex.levant, h);
  Sensor sensor(ex.measurement);
  const bool sensed = ex.measurement.active();
  State x = x0;
  double g_prev = 0.0;
  SimStatus status;
  for (long k = 0; k <= n; ++k) {
    const double t = set.t0 + static_cast<double>(k) * h;  // t_k = t0 + k h
    if ((k & 4095) == 0 && interrupt_requested()) {        // one relaxed load every 4096 steps
      status = {SimStatus::Reason::kInterrupted, t, signal_name(interrupt_signal())};
      return status;
    }
    // Sampled once per step, held over the stages (only measured x1 and the DO's own ∫p).
    const RefSample r = loop.reference()(t);
    const double y = sensor.sample(x[kX1]);
    const DerivativeEstimate held =
        levant ? lev->push(y, r.x1d, x[kNPlant + kPInt]) : bd.push(y, r.x2d, x[kNPlant + kPInt]);
    const std::optional<double> y_held = sensed ? std::optional<double>(y) : std::nullopt;
    const auto ev = loop.evaluate(t, x, held, y_held);  // the log sample and RK4's k1
    const Signals& s = ev.signals;
    const double g = loop.plant().model().g(t, x[kX1]);
    status = check_g(t, x[kX1], g, g_prev, set.g_min);
    g_prev = g;
    if (!status.ok()) return status;  // nothing logged at a step where eq. (8) fails
    status = check_sample(s, x.data(), kNx, set.max_abs);
    observe(s);
    if (!status.ok()) return status;
    if (k == n) break;
    const auto f = [&](double tt, const State& xx) { return loop.rhs(tt, xx, held, y_held); };
    x = set.integrator == Integrator::kRk4 ? rk4_step_from(f, t, x, h, ev.rate)
                                           : State(x + h * ev.rate);  // ode1: x + h f(t, x)
  }
  return status;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/// Stores every sample in SimResult::log (the observer form with a logging observer).
template <Plant P, class Ref>
[[nodiscard]] SimResult simulate(const ClosedLoop<P, Ref>& loop, const State& x0,
                                 const SimSettings& set, const LoopExtras& ex = {}) {
  SimResult res;
  res.step = set.step;
  res.log.reserve(static_cast<std::size_t>(step_count(set) + 1));
  res.status = simulate_observe(
      loop, x0, set, [&res](const Signals& s) { res.log.push_back(s); }, ex);
  return res;
}

}  // namespace fxsmc
