/// @file
/// The logged sample of one joint at one time step (the Table 2 quantities and the surfaces), the
/// one table of its columns (CSV, MAT, Python and the lane extraction use it) and the one place
/// that builds it from a closed-loop evaluation.
#pragma once

#include <array>
#include <cstddef>
#include <type_traits>

#include "fxsmc/control/controller.hpp"
#include "fxsmc/core/lanes.hpp"
#include "fxsmc/plant/reference.hpp"

namespace fxsmc {

/// One sample; V is double, or a batch of runs (one value per lane).
template <class V>
struct BasicSignals {
  V t = V(0), x1 = V(0), x2 = V(0), x1d = V(0), x2d = V(0), xhat1 = V(0), xhat11 = V(0),
    xhat2 = V(0), d = V(0), dhat = V(0), u = V(0);
  V e1 = V(0), e2 = V(0), ehat1 = V(0), ehat2 = V(0), xtilde1 = V(0), xtilde2 = V(0);
  V s1 = V(0), s2 = V(0), sigma = V(0), Z = V(0), xi = V(0), u1 = V(0);
  V dtilde = V(0);   ///< d̂ - d (the disturbance estimation error itself)
  V u_cmd = V(0);    ///< the controller's command before saturation (= u without [actuator])
  V x1_meas = V(0);  ///< the x1 the controller saw (= x1 without [measurement])
};
using Signals = BasicSignals<double>;

/// One logged column: its name in timeseries.csv / timeseries.mat / Python, the member, its unit
/// and what it is.
template <class V>
struct BasicSignalColumn {
  const char* name;
  V BasicSignals<V>::*member;
  const char* unit;
  const char* doc;
};

/// The single table of logged columns, in file order.
template <class V>
constexpr std::array<BasicSignalColumn<V>, 26> signal_columns() {
  using S = BasicSignals<V>;
  return {{
      {"t", &S::t, "s", "time t_k = t0 + k h"},
      {"x1", &S::x1, "rad", "plant angle x1, eq. (33)"},
      {"x2", &S::x2, "rad/s", "plant velocity x2, true state (never seen by the controller)"},
      {"x1d", &S::x1d, "rad", "reference x1d, eq. (35)"},
      {"x2d", &S::x2d, "rad/s", "reference x2d"},
      {"xhat1", &S::xhat1, "rad", "state-observer estimate x̂1, eq. (14)"},
      {"xhat11", &S::xhat11, "rad/s", "observer state x̂11, eq. (14)"},
      {"xhat2", &S::xhat2, "rad/s", "state-observer estimate x̂2, eq. (14)"},
      {"d", &S::d, "rad/s^2", "true disturbance d as it enters x2', eq. (35)"},
      {"dhat", &S::dhat, "rad/s^2", "disturbance estimate d̂, eq. (15)"},
      {"dtilde", &S::dtilde, "rad/s^2", "d̂ - d"},
      {"u", &S::u, "N m", "applied control u, eq. (13)"},
      {"u1", &S::u1, "N m", "switching-integrator state u1, eq. (13)"},
      {"e1", &S::e1, "rad", "tracking error e1 = x1 - x1d, eq. (10)"},
      {"e2", &S::e2, "rad/s", "tracking error e2 = x2 - x2d"},
      {"ehat1", &S::ehat1, "rad", "x̂1 - x1d"},
      {"ehat2", &S::ehat2, "rad/s", "x̂2 - x2d"},
      {"xtilde1", &S::xtilde1, "rad", "estimation error x̃1 = x̂1 - x1"},
      {"xtilde2", &S::xtilde2, "rad/s", "estimation error x̃2 = x̂2 - x2"},
      {"s1", &S::s1, "rad", "sliding surface s1, eq. (12)"},
      {"s2", &S::s2, "rad/s", "sliding surface s2, eq. (12)"},
      {"sigma", &S::sigma, "rad/s", "observer surface sigma, eq. (14)"},
      {"Z", &S::Z, "rad/s", "disturbance-observer error surface Z, eq. (15)"},
      {"xi", &S::xi, "rad/s", "observer surface xi, eq. (15)"},
      {"u_cmd", &S::u_cmd, "N m", "control command before actuator saturation"},
      {"x1_meas", &S::x1_meas, "rad",
       "the x1 the controller saw (after [measurement] noise, quantisation, delay)"},
  }};
}
using SignalColumn = BasicSignalColumn<double>;
inline constexpr std::array<SignalColumn, 26> kSignalColumns = signal_columns<double>();
static_assert(sizeof(Signals) == kSignalColumns.size() * sizeof(double),
              "every Signals field needs its entry in signal_columns()");

/// The one Signals builder: a sample from the plant's (x1, x2, d), the reference, the
/// controller's state c (its 7 values, from c[0]) and its evaluation. `u` is the applied
/// control, `u_cmd` the command. V: double or a batch (one run per lane).
template <class V>
[[nodiscard]] BasicSignals<V> make_signals(double t, V x1, V x2, const RefSample& r, const V* c,
                                           V d, const BasicControlSignals<V>& cs, V u, V u_cmd,
                                           V x1_meas) noexcept {
  BasicSignals<V> s;
  s.t = V(t);
  s.x1 = x1;
  s.x2 = x2;
  s.x1d = V(r.x1d);
  s.x2d = V(r.x2d);
  s.xhat1 = c[kXh1];
  s.xhat11 = c[kXh11];
  s.xhat2 = c[kXh2];
  s.d = d;
  s.dhat = cs.dhat;
  s.u = u;
  s.u_cmd = u_cmd;
  s.x1_meas = x1_meas;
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
  return s;
}
/// The same with the controller state as a CtrlState (one run).
[[nodiscard]] inline Signals make_signals(double t, double x1, double x2, const RefSample& r,
                                          const CtrlState& c, double d, const ControlSignals& cs,
                                          double u, double u_cmd, double x1_meas) noexcept {
  return make_signals<double>(t, x1, x2, r, c.data(), d, cs, u, u_cmd, x1_meas);
}

/// Lane `lane` of a batched sample, as a Signals.
template <class V>
[[nodiscard]] Signals lane_of(const BasicSignals<V>& s, int lane) noexcept {
  if constexpr (std::is_same_v<V, double>) {
    return s;
  } else {
    constexpr auto from = signal_columns<V>();
    Signals out;
    for (std::size_t i = 0; i < from.size(); ++i) {
      out.*kSignalColumns[i].member = Lanes<V>::get(s.*from[i].member, lane);
    }
    return out;
  }
}

/// Every lane of a batched sample, one store per column: lane w into out(w) (written in full).
template <class V, class Out>
void lanes_of(const BasicSignals<V>& s, Out&& out) noexcept {
  constexpr auto kW = static_cast<std::size_t>(Lanes<V>::kWidth);
  constexpr auto from = signal_columns<V>();
  for (std::size_t i = 0; i < from.size(); ++i) {
    std::array<double, kW> tmp;  // NOLINT(cppcoreguidelines-pro-type-member-init): stored next
    Lanes<V>::store(s.*from[i].member, tmp.data());
    for (std::size_t w = 0; w < kW; ++w) out(w).*kSignalColumns[i].member = tmp[w];
  }
}

}  // namespace fxsmc
