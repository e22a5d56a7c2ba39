/// @file
/// Fixed-step integrators: classical RK4 (MATLAB/Simulink ode4) and forward Euler (ode1).
#pragma once

#include <string_view>

#include "fxsmc/core/enum_names.hpp"

namespace fxsmc {

enum class Integrator { kRk4, kEuler };

FXSMC_ENUM_NAMES(Integrator, {Integrator::kRk4, "rk4"}, {Integrator::kEuler, "euler"});
[[nodiscard]] inline bool parse_integrator(std::string_view s, Integrator& out) noexcept {
  return parse_enum(s, out);
}

/// The stage times of one step on a fixed grid: t_k, the midpoint t_k + h/2 and t_{k+1}.
struct StageTimes {
  double t, mid, next;
};

/// One classical RK4 step with the stage times given (the engine's canonical grid: stage 4's
/// time is bit-identical to the next step's t, so time-only terms can be shared).
template <class F, class V>
[[nodiscard]] V rk4_step_at(const F& f, const StageTimes& ts, const V& x, double h, const V& k1) {
  const V k2 = f(ts.mid, V(x + (0.5 * h) * k1));  // k2 = f(t + h/2, x + h/2 k1)
  const V k3 = f(ts.mid, V(x + (0.5 * h) * k2));  // k3 = f(t + h/2, x + h/2 k2)
  const V k4 = f(ts.next, V(x + h * k3));         // k4 = f(t + h, x + h k3)
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// One classical RK4 step of x' = f(t, x) whose first stage k1 = f(t, x) the caller already has
/// (the simulator evaluates it once for the log and for the step).
template <class F, class V>
[[nodiscard]] V rk4_step_from(const F& f, double t, const V& x, double h, const V& k1) {
  return rk4_step_at(f, StageTimes{t, t + 0.5 * h, t + h}, x, h, k1);
}

/// One classical RK4 step of x' = f(t, x).
template <class F, class V>
[[nodiscard]] V rk4_step(const F& f, double t, const V& x, double h) {
  return rk4_step_from(f, t, x, h, V(f(t, x)));  // k1 = f(t, x)
}

/// One forward-Euler step (ode1).
template <class F, class V>
[[nodiscard]] V euler_step(const F& f, double t, const V& x, double h) {
  return x + h * f(t, x);
}

}  // namespace fxsmc
