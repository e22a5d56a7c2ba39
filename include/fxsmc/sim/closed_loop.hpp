/// @file
/// The closed loop of Fig. 1: plant (eq. 8) + observer-based controller (eq. 12-15) + derivative
/// source. State X = [x1, x2 | x̂1, x̂11, x̂2, u1, h, ∫p, ∫(A4+B4)]. The RHS is a pure function.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

#include "fxsmc/control/controller.hpp"
#include "fxsmc/control/derivatives.hpp"
#include "fxsmc/plant/concepts.hpp"
#include "fxsmc/plant/reference.hpp"
#include "fxsmc/sim/measurement.hpp"

namespace fxsmc {

inline constexpr int kX1 = 0;  ///< x1 (rad)
inline constexpr int kX2 = 1;  ///< x2 (rad/s)
inline constexpr int kNPlant = 2;
inline constexpr int kNx = kNPlant + kNCtrl;
using State = Eigen::Matrix<double, kNx, 1>;

/// Signals logged at each step (the Table 2 quantities and the surfaces).
struct Signals {
  double t{0}, x1{0}, x2{0}, x1d{0}, x2d{0}, xhat1{0}, xhat11{0}, xhat2{0}, d{0}, dhat{0}, u{0};
  double e1{0}, e2{0}, ehat1{0}, ehat2{0}, xtilde1{0}, xtilde2{0};
  double s1{0}, s2{0}, sigma{0}, Z{0}, xi{0}, u1{0};
  double dtilde{0};   ///< d̂ - d (the disturbance estimation error itself)
  double u_cmd{0};    ///< the controller's command before saturation (= u without [actuator])
  double x1_meas{0};  ///< the x1 the controller saw (= x1 without [measurement])
};

/// One logged column: its name in timeseries.csv / timeseries.mat and the Signals member.
struct SignalColumn {
  const char* name;
  double Signals::*member;
};
/// The single table of logged columns, in file order (CSV, MAT and the bindings use it).
inline constexpr std::array<SignalColumn, 26> kSignalColumns = {{{"t", &Signals::t},
                                                                 {"x1", &Signals::x1},
                                                                 {"x2", &Signals::x2},
                                                                 {"x1d", &Signals::x1d},
                                                                 {"x2d", &Signals::x2d},
                                                                 {"xhat1", &Signals::xhat1},
                                                                 {"xhat11", &Signals::xhat11},
                                                                 {"xhat2", &Signals::xhat2},
                                                                 {"d", &Signals::d},
                                                                 {"dhat", &Signals::dhat},
                                                                 {"dtilde", &Signals::dtilde},
                                                                 {"u", &Signals::u},
                                                                 {"u1", &Signals::u1},
                                                                 {"e1", &Signals::e1},
                                                                 {"e2", &Signals::e2},
                                                                 {"ehat1", &Signals::ehat1},
                                                                 {"ehat2", &Signals::ehat2},
                                                                 {"xtilde1", &Signals::xtilde1},
                                                                 {"xtilde2", &Signals::xtilde2},
                                                                 {"s1", &Signals::s1},
                                                                 {"s2", &Signals::s2},
                                                                 {"sigma", &Signals::sigma},
                                                                 {"Z", &Signals::Z},
                                                                 {"xi", &Signals::xi},
                                                                 {"u_cmd", &Signals::u_cmd},
                                                                 {"x1_meas", &Signals::x1_meas}}};
static_assert(sizeof(Signals) == kSignalColumns.size() * sizeof(double),
              "every Signals field needs its entry in kSignalColumns");

[[nodiscard]] inline CtrlState ctrl_part(const State& x) { return x.segment<kNCtrl>(kNPlant); }

template <Plant P, class Ref>
class ClosedLoop {
 public:
  using Model = typename P::Model;
  ClosedLoop(const P& plant, const Ref& ref, const ControllerConfig& cfg)
      : plant_(plant), ref_(ref), ctrl_(cfg, plant.model()) {}

  [[nodiscard]] const ObserverController<Model>& controller() const noexcept { return ctrl_; }
  [[nodiscard]] const P& plant() const noexcept { return plant_; }
  [[nodiscard]] const Ref& reference() const noexcept { return ref_; }

  /// DIAGNOSTIC only: the "oracle" derivative source reads the true plant state. Never used by
  /// the backward-difference or observer readings.
  [[nodiscard]] DerivativeEstimate oracle_estimate(double t, const State& x) const noexcept {
    const Model& m = plant_.model();
    DerivativeEstimate e;
    e.x1_dot = x[kX2];
    e.x1_ddot = plant_.accel(t, x[kX1], x[kX2], 0.0);  // f(t,x) + d, without the u term
    e.x1_ddot_per_u = m.g(t, x[kX1]);
    // q' = e1'' - p = (f + g u + d - x2d') - (f(t,x̂) + g u - x2d') = f + d - f(t,x̂)
    e.q_dot = e.x1_ddot - m.f(t, x[kX1], x[kXh2 + kNPlant]);
    return e;
  }

  /// Actuator saturation applied to the u that drives the plant ([actuator], off by default).
  void set_actuator(const ActuatorParams& a) noexcept { act_ = a; }
  [[nodiscard]] const ActuatorParams& actuator() const noexcept { return act_; }

  /// Controller signals and the full state derivative at (t, x). `y_held`: the per-step held
  /// sensor output when a [measurement] model is active; otherwise the controller sees the
  /// stage value of x1 (Simulink parity).
  [[nodiscard]] ControlSignals control(double t, const State& x, const DerivativeEstimate& held,
                                       std::optional<double> y_held = std::nullopt) const noexcept {
    const bool oracle = ctrl_.config().derivatives == DerivativeSource::kOracle;
    const DerivativeEstimate est = oracle ? oracle_estimate(t, x) : held;
    // The controller sees the measurement x1 and its own states only.
    return ctrl_.evaluate(Measurement{t, y_held.value_or(x[kX1])}, ref_(t), ctrl_part(x), est);
  }

  /// X' = F(t, X): the plant is the only place that reads the true x2 and d.
  [[nodiscard]] State rhs(double t, const State& x, const DerivativeEstimate& held,
                          std::optional<double> y_held = std::nullopt) const noexcept {
    return rhs_from(t, x, control(t, x, held, y_held));
  }

  /// The logged signals at (t, x), from the same evaluation that drives the plant.
  [[nodiscard]] Signals signals(double t, const State& x, const DerivativeEstimate& held,
                                std::optional<double> y_held = std::nullopt) const noexcept {
    return signals_from(t, x, control(t, x, held, y_held), y_held);
  }

  /// Both from one controller evaluation: the simulator's logged sample and RK4's first stage
  /// k1 (bit-identical to signals() and rhs() called separately).
  struct Evaluation {
    Signals signals;
    State rate;
  };
  [[nodiscard]] Evaluation evaluate(double t, const State& x, const DerivativeEstimate& held,
                                    std::optional<double> y_held = std::nullopt) const noexcept {
    const ControlSignals cs = control(t, x, held, y_held);
    return {signals_from(t, x, cs, y_held), rhs_from(t, x, cs)};
  }

 private:
  [[nodiscard]] State rhs_from(double t, const State& x, const ControlSignals& cs) const noexcept {
    State dx;
    dx[kX1] = x[kX2];                                             // eq. (33): x1' = x2
    dx[kX2] = plant_.accel(t, x[kX1], x[kX2], act_.apply(cs.u));  // x2' = f + g sat(u) + d
    dx.template segment<kNCtrl>(kNPlant) = cs.rate;
    return dx;
  }

  [[nodiscard]] Signals signals_from(double t, const State& x, const ControlSignals& cs,
                                     std::optional<double> y_held) const noexcept {
    const RefSample r = ref_(t);
    Signals s;
    s.t = t;
    s.x1 = x[kX1];
    s.x2 = x[kX2];
    s.x1d = r.x1d;
    s.x2d = r.x2d;
    s.xhat1 = x[kNPlant + kXh1];
    s.xhat11 = x[kNPlant + kXh11];
    s.xhat2 = x[kNPlant + kXh2];
    s.d = plant_.d_effective(t, s.x1, s.x2);
    s.dhat = cs.dhat;
    s.u = act_.apply(cs.u);  // the applied u
    s.u_cmd = cs.u;
    s.x1_meas = y_held.value_or(s.x1);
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
    s.u1 = x[kNPlant + kU1];
    s.dtilde = s.dhat - s.d;
    return s;
  }

  P plant_;
  Ref ref_;
  ObserverController<Model> ctrl_;
  ActuatorParams act_{};
};

}  // namespace fxsmc
