/// @file
/// Sampled-data simulation (simulation.controller_mode = "sampled"): the plant of eq. (8) is
/// integrated by RK4 (or Euler) with step h; every M = Ts/h steps the sensor samples x1, the
/// SampledController (the same object a real loop uses) computes u, and u is held over the next
/// Ts (zero-order hold) after the actuator's saturation. The controller never sees anything but
/// the sensor output. One sample per step h is logged: plant quantities at t, controller
/// quantities held from the last sample.
#pragma once

#include <cmath>

#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/sim/simulator.hpp"

namespace fxsmc {

/// Ts / h as a whole number (validated by the config loader: |M h - Ts| <= 1e-9 Ts).
[[nodiscard]] inline long samples_per_period(const SimSettings& s) {
  return s.sample_time > 0.0 ? std::max(1L, std::lround(s.sample_time / s.step)) : 1L;
}

template <Plant P, class Ref>
[[nodiscard]] SimResult simulate_sampled(const P& plant, const Ref& ref, const ControllerConfig& cc,
                                         const State& x0, const SimSettings& set,
                                         const LoopExtras& ex) {
  const long M = samples_per_period(set);
  const double h = set.step;
  SampledControllerConfig scfg;
  scfg.controller = cc;
  scfg.sample_time = static_cast<double>(M) * h;
  scfg.levant = ex.levant;
  scfg.initial = ctrl_part(x0);
  SampledController<typename P::Model, Ref> ctrl(scfg, plant.model(), ref);
  Sensor sensor(ex.measurement);

  SimResult res;
  res.step = h;
  const long n = step_count(set);
  res.log.reserve(static_cast<std::size_t>(n + 1));
  Eigen::Vector2d xp(x0[kX1], x0[kX2]);
  double u_cmd = 0.0, u = 0.0, y = 0.0;
  const auto plant_rhs = [&](double tt, const Eigen::Vector2d& z) {
    return Eigen::Vector2d(z[1], plant.accel(tt, z[0], z[1], u));  // eq. (8), u held
  };
  for (long k = 0; k <= n; ++k) {
    const double t = set.t0 + static_cast<double>(k) * h;  // t_k = t0 + k h
    if (k % M == 0) {
      y = sensor.sample(xp[0]);
      u_cmd = ctrl.update(t, y);
      u = ex.actuator.apply(u_cmd);
    }
    const ControlSignals& cs = ctrl.last();
    const CtrlState& c = ctrl.state_used();
    const RefSample r = ref(t);
    Signals s;
    s.t = t;
    s.x1 = xp[0];
    s.x2 = xp[1];
    s.x1d = r.x1d;
    s.x2d = r.x2d;
    s.xhat1 = c[kXh1];
    s.xhat11 = c[kXh11];
    s.xhat2 = c[kXh2];
    s.d = plant.d_effective(t, s.x1, s.x2);
    s.dhat = cs.dhat;
    s.u = u;
    s.u_cmd = u_cmd;
    s.x1_meas = y;
    s.e1 = s.x1 - r.x1d;  // eq. (10)
    s.e2 = s.x2 - r.x2d;
    s.ehat1 = s.xhat1 - r.x1d;
    s.ehat2 = s.xhat2 - r.x2d;
    s.xtilde1 = s.xhat1 - s.x1;
    s.xtilde2 = s.xhat2 - s.x2;
    s.s1 = cs.s1;
    s.s2 = cs.s2;
    s.sigma = cs.sigma;
    s.Z = cs.Z;
    s.xi = cs.xi;
    s.u1 = c[kU1];
    s.dtilde = s.dhat - s.d;
    State full;
    full << xp, ctrl.state();
    res.status = check_sample(s, full.data(), kNx, set.max_abs);
    res.log.push_back(s);
    if (!res.status.ok()) return res;
    if (k == n) break;
    xp = set.integrator == Integrator::kRk4 ? rk4_step(plant_rhs, t, xp, h)
                                            : euler_step(plant_rhs, t, xp, h);
  }
  return res;
}

}  // namespace fxsmc
