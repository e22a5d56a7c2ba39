/// @file
/// N joints, one observer-based controller each (Remarks 1 and 6). The state stacks one block per
/// joint with exactly the single-joint layout of closed_loop.hpp:
///   X = [x1_1, x2_1, ctrl_1(7) | x1_2, x2_2, ctrl_2(7) | ...],  x1_i = q_i, x2_i = q_i'.
/// Joint i's controller sees only its measured q_i, its reference and its own states; the plant
/// integrates the coupled q'' = accel(t, q, q', u). Same RK4, same held backward differences per
/// joint, same Signals per joint as the single-joint loop.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "fxsmc/plant/two_link.hpp"
#include "fxsmc/sim/simulator.hpp"

namespace fxsmc {

template <MultiPlant P, class Ref>
class MultiClosedLoop {
 public:
  static constexpr int kN = P::kJoints;
  static constexpr int kDim = kN * kNx;
  using Model = typename P::Model;
  using Vec = typename P::Vec;
  using MState = Eigen::Matrix<double, kDim, 1>;
  using Held = std::array<DerivativeEstimate, kN>;

  MultiClosedLoop(const P& plant, const std::array<Ref, kN>& refs,
                  const std::array<ControllerConfig, kN>& cfg)
      : plant_(plant),
        refs_(refs),
        ctrl_(make_ctrls(plant, cfg, std::make_integer_sequence<int, kN>{})) {}

  [[nodiscard]] const P& plant() const noexcept { return plant_; }
  [[nodiscard]] const Ref& reference(int i) const noexcept {
    return refs_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] const ObserverController<Model>& controller(int i) const noexcept {
    return ctrl_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] static int base(int i) noexcept { return i * kNx; }

  /// The joints' controls at (t, X); each controller gets its own measurement only.
  [[nodiscard]] std::array<ControlSignals, kN> control(double t, const MState& x,
                                                       const Held& held) const noexcept {
    std::array<ControlSignals, kN> cs;
    for (int i = 0; i < kN; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const CtrlState c = x.template segment<kNCtrl>(base(i) + kNPlant);
      DerivativeEstimate est = held[k];
      if (ctrl_[k].config().derivatives == DerivativeSource::kOracle) est = oracle(t, x, i);
      cs[k] = ctrl_[k].evaluate(Measurement{t, x[base(i) + kX1]}, refs_[k](t), c, est);
    }
    return cs;
  }

  [[nodiscard]] MState rhs(double t, const MState& x, const Held& held) const noexcept {
    return evaluate(t, x, held).rate;
  }

  /// Per-joint logged signals; d_i is the effective disturbance q_i'' - f_i(x_i) - g_i u_i (what
  /// joint i's observer estimates: coupling, Coriolis, gravity, mismatch and tau_d).
  [[nodiscard]] std::array<Signals, kN> signals(double t, const MState& x,
                                                const Held& held) const noexcept {
    return evaluate(t, x, held).signals;
  }

  /// Both from one evaluation of the controllers and the coupled plant: the simulator's logged
  /// sample and RK4's first stage k1.
  struct Evaluation {
    std::array<Signals, kN> signals;
    MState rate;
  };
  [[nodiscard]] Evaluation evaluate(double t, const MState& x, const Held& held) const noexcept {
    const std::array<ControlSignals, kN> cs = control(t, x, held);
    Vec q, qd, u;
    split(x, q, qd);
    for (int i = 0; i < kN; ++i) u[i] = cs[static_cast<std::size_t>(i)].u;
    const Vec qdd = plant_.accel(t, q, qd, u);  // the coupled truth
    Evaluation e;
    for (int i = 0; i < kN; ++i) {
      const auto k = static_cast<std::size_t>(i);
      e.rate[base(i) + kX1] = qd[i];
      e.rate[base(i) + kX2] = qdd[i];
      e.rate.template segment<kNCtrl>(base(i) + kNPlant) = cs[k].rate;
      const Model& m = plant_.model(i);
      const RefSample r = refs_[k](t);
      const int b = base(i) + kNPlant;
      Signals& s = e.signals[k];
      s.t = t;
      s.x1 = q[i];
      s.x2 = qd[i];
      s.x1d = r.x1d;
      s.x2d = r.x2d;
      s.xhat1 = x[b + kXh1];
      s.xhat11 = x[b + kXh11];
      s.xhat2 = x[b + kXh2];
      s.d = qdd[i] - m.f(t, q[i], qd[i]) - m.g(t, q[i]) * u[i];
      s.dhat = cs[k].dhat;
      s.u = cs[k].u;
      s.u_cmd = cs[k].u;    // no actuator model for several joints: the command is applied
      s.x1_meas = q[i];     // ideal sensor
      s.e1 = s.x1 - r.x1d;  // eq. (10)
      s.e2 = s.x2 - r.x2d;
      s.ehat1 = s.xhat1 - r.x1d;
      s.ehat2 = s.xhat2 - r.x2d;
      s.xtilde1 = s.xhat1 - s.x1;
      s.xtilde2 = s.xhat2 - s.x2;
      s.s1 = cs[k].s1;
      s.s2 = cs[k].s2;
      s.sigma = cs[k].sigma;
      s.Z = cs[k].Z;
      s.xi = cs[k].xi;
      s.u1 = x[b + kU1];
      s.dtilde = s.dhat - s.d;
    }
    return e;
  }

 private:
  static void split(const MState& x, Vec& q, Vec& qd) noexcept {
    for (int i = 0; i < kN; ++i) {
      q[i] = x[base(i) + kX1];
      qd[i] = x[base(i) + kX2];
    }
  }
  /// DIAGNOSTIC ("oracle" source): true q_i', and q_i'' at u = 0 with the other joints' u = 0.
  /// Its u coefficient is the nominal g_i; labelled in every output.
  [[nodiscard]] DerivativeEstimate oracle(double t, const MState& x, int i) const noexcept {
    Vec q, qd;
    split(x, q, qd);
    const Model& m = plant_.model(i);
    const Vec a0 = plant_.accel(t, q, qd, Vec::Zero());
    DerivativeEstimate e;
    e.x1_dot = qd[i];
    e.x1_ddot = a0[i];
    e.x1_ddot_per_u = m.g(t, q[i]);
    e.q_dot = e.x1_ddot - m.f(t, q[i], x[base(i) + kNPlant + kXh2]);
    return e;
  }
  template <int... I>
  static std::array<ObserverController<Model>, kN> make_ctrls(
      const P& p, const std::array<ControllerConfig, kN>& c, std::integer_sequence<int, I...>) {
    return {ObserverController<Model>(c[static_cast<std::size_t>(I)], p.model(I))...};
  }

  P plant_;
  std::array<Ref, kN> refs_;
  std::array<ObserverController<Model>, kN> ctrl_;
};

/// Result of a multi-joint run: one log per joint (the single-joint Signals), one status.
struct MultiSimResult {
  std::vector<std::vector<Signals>> logs;  ///< logs[i] is joint i+1
  SimStatus status;                        ///< signal names carry the joint suffix ("x1_2")
  double step{1e-3};
};

template <MultiPlant P, class Ref>
[[nodiscard]] MultiSimResult simulate_multi(const MultiClosedLoop<P, Ref>& loop,
                                            const typename MultiClosedLoop<P, Ref>::MState& x0,
                                            const SimSettings& set) {
  using L = MultiClosedLoop<P, Ref>;
  constexpr int kN = L::kN;
  MultiSimResult res;
  res.step = set.step;
  res.logs.resize(kN);
  const long n = step_count(set);
  const double h = set.step;
  for (auto& l : res.logs) l.reserve(static_cast<std::size_t>(n + 1));
  std::vector<BackwardDifference> bd(kN, BackwardDifference(h));
  std::array<double, kN> g_prev{};
  typename L::MState x = x0;
  for (long k = 0; k <= n; ++k) {
    const double t = set.t0 + static_cast<double>(k) * h;  // t_k = t0 + k h
    typename L::Held held;
    for (int i = 0; i < kN; ++i) {
      const auto j = static_cast<std::size_t>(i);
      const RefSample r = loop.reference(i)(t);
      held[j] = bd[j].push(x[L::base(i) + kX1], r.x2d, x[L::base(i) + kNPlant + kPInt]);
    }
    const auto ev = loop.evaluate(t, x, held);  // the log samples and RK4's k1
    const std::array<Signals, kN>& s = ev.signals;
    SimStatus st;
    for (int i = 0; i < kN && st.ok(); ++i) {  // eq. (8) per joint: nothing logged at such a step
      const auto j = static_cast<std::size_t>(i);
      const double x1 = x[L::base(i) + kX1];
      const double g = loop.plant().model(i).g(t, x1);
      st = check_g(t, x1, g, g_prev[j], set.g_min);
      g_prev[j] = g;
      if (!st.ok()) st.signal += "_" + std::to_string(i + 1);
    }
    if (!st.ok()) {
      res.status = st;
      return res;
    }
    for (int i = 0; i < kN && st.ok(); ++i) {
      st = check_sample(s[static_cast<std::size_t>(i)], x.data() + L::base(i), kNx, set.max_abs);
      if (!st.ok()) st.signal += "_" + std::to_string(i + 1);
    }
    for (int i = 0; i < kN; ++i)
      res.logs[static_cast<std::size_t>(i)].push_back(s[static_cast<std::size_t>(i)]);
    res.status = st;
    if (!st.ok()) return res;  // the bad sample is kept, as in simulate()
    if (k == n) break;
    const auto f = [&](double tt, const typename L::MState& xx) { return loop.rhs(tt, xx, held); };
    x = set.integrator == Integrator::kRk4 ? rk4_step_from(f, t, x, h, ev.rate)
                                           : typename L::MState(x + h * ev.rate);  // ode1
  }
  return res;
}

}  // namespace fxsmc
