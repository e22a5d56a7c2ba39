/// @file
/// The single-link robot manipulator of Section 5.1, eq. (31)-(36), as a double-integrator plant
/// of the class (8):  x1' = x2,  x2' = f(t,x) + g(t,x1) u + d(t,x).
///
/// The plant is split in two on purpose: `ManipulatorModel` is what the designer knows (f, g,
/// the bounds delta1, delta2 of Assumption 2, eta of Assumption 1) and is all the controller and
/// observers ever receive; `Manipulator` adds the true disturbance d(t,x) and is used only by the
/// simulator to integrate the plant.
#pragma once

#include <cmath>
#include <optional>
#include <type_traits>

#include "fxsmc/core/enum_names.hpp"
#include "fxsmc/core/lanes.hpp"

namespace fxsmc {

/// Where d enters: eq. (33) (x2' = f + g u + d, the default) or eq. (31) (J q'' + ... + d = u,
/// i.e. x2' = f + g u - d/J). See docs/interpretation.md#4.
enum class DisturbanceEntry { kEq33, kEq31 };
FXSMC_ENUM_NAMES(DisturbanceEntry, {DisturbanceEntry::kEq33, "eq33"},
                 {DisturbanceEntry::kEq31, "eq31"});

/// [plant.truth] of the manipulator (docs/plants.md, "Model error"): the simulated joint's own
/// J, B, MGL of eq. (31)-(32) where they differ from the controller's model. Absent: the model's.
struct ManipulatorTruth {
  std::optional<double> J, B, MGL;
};

/// eq. (32), (35), (36). SI units. J, B, MGL are the controller's model (f, g, delta1, delta2 of
/// eq. 33, 36); `truth` the simulated plant's where it differs.
struct ManipulatorParams {
  double J{1.0};            ///< rotation inertia, kg m^2, eq. (32)
  double B{2.0};            ///< damping, N m s/rad (printed "Ns/m"), eq. (32)
  double MGL{10.0};         ///< M G L, kg m^2/s^2 (= N m), eq. (32)
  double eta{1.0};          ///< bound on |x2|, rad/s, Assumption 1 / Table 1
  double d_dot_bound{1.1};  ///< bound on |d'(t,x)| used in delta2, eq. (36); NOTE(interp-5)
  double d_norm_gain{0.1};  ///< d = d_norm_gain ||x|| + ..., eq. (35)
  double d_sin_amp{0.1};    ///< ... + d_sin_amp sin(d_sin_freq t), eq. (35)
  double d_sin_freq{10.0};  ///< rad/s, eq. (35)
  DisturbanceEntry entry{DisturbanceEntry::kEq33};
  ManipulatorTruth truth{};  ///< the simulated J, B, MGL (model error); absent: J, B, MGL
};

/// The parameters of the simulated joint: p with its truth's J, B, MGL.
[[nodiscard]] inline ManipulatorParams simulated_params(const ManipulatorParams& p) {
  ManipulatorParams s = p;
  s.J = p.truth.J.value_or(p.J);
  s.B = p.truth.B.value_or(p.B);
  s.MGL = p.truth.MGL.value_or(p.MGL);
  s.truth = {};
  return s;
}

/// The numbers a manipulator model evaluates (eq. 33, 36): theta1 = -B/J, theta2 = -MGL/J, 1/J,
/// eta, the |d'| bound and c1, each computed once in double. fxsmc export writes them out so the
/// target's model is the host's to the bit.
struct ManipulatorCoefficients {
  double theta1{-2.0};
  double theta2{-10.0};
  double inv_j{1.0};
  double eta{1.0};
  double d_dot_bound{1.1};
  double c1{1e-4};
};

/// What the designer knows of the manipulator (eq. 33, 36). c1 enters delta2 through eq. (36).
/// V = double: one run; float: the single-precision firmware build (fxsmc export --scalar
/// float); a batch (core/simd.hpp): lane w holds run w's parameters.
template <class V = double>
class BasicManipulatorModel {
  using L = Lanes<V>;

 public:
  BasicManipulatorModel() = default;
  /// From the coefficients of a model built on the host (each rounded once to V).
  explicit BasicManipulatorModel(const ManipulatorCoefficients& k) requires kScalar<V>
      : theta1_(static_cast<V>(k.theta1)),
        theta2_(static_cast<V>(k.theta2)),
        inv_j_(static_cast<V>(k.inv_j)),
        eta_(static_cast<V>(k.eta)),
        d_dot_bound_(static_cast<V>(k.d_dot_bound)),
        c1_(static_cast<V>(k.c1)) {}
  /// The coefficients of a double model (what fxsmc export bakes in).
  [[nodiscard]] ManipulatorCoefficients coefficients()
      const noexcept requires std::is_same_v<V, double> {
    return {theta1_, theta2_, inv_j_, eta_, d_dot_bound_, c1_};
  }
  BasicManipulatorModel(const ManipulatorParams& p, double c1) requires kScalar<V>
      : theta1_(-p.B / p.J),
        theta2_(-p.MGL / p.J),
        inv_j_(1.0 / p.J),
        eta_(p.eta),
        d_dot_bound_(p.d_dot_bound),
        c1_(c1) {}
  /// A batch: lane w is model_of(w).
  template <class F>
  explicit BasicManipulatorModel(const F& model_of) requires(!kScalar<V>)
      : theta1_(L::make([&](int w) { return model_of(w).theta1_; })),
        theta2_(L::make([&](int w) { return model_of(w).theta2_; })),
        inv_j_(L::make([&](int w) { return model_of(w).inv_j_; })),
        eta_(L::make([&](int w) { return model_of(w).eta_; })),
        d_dot_bound_(L::make([&](int w) { return model_of(w).d_dot_bound_; })),
        c1_(L::make([&](int w) { return model_of(w).c1_; })) {}

  /// f(t,x) = theta1 x2 + theta2 sin(x1) (eq. 33); f(t, xhat) is the same with x2 := xhat2.
  [[nodiscard]] V f(double /*t*/, V x1, V x2) const noexcept {
    return theta1_ * x2 + theta2_ * L::sin(x1);
  }
  /// g(t,x1) = 1/J (eq. 33).
  [[nodiscard]] V g(double /*t*/, V /*x1*/) const noexcept { return inv_j_; }
  /// delta1(xhat2) = |theta1| (|xhat2| + eta) (eq. 36).
  [[nodiscard]] V delta1(double /*t*/, V /*x1*/, V xh2) const noexcept {
    return L::abs(theta1_) * (L::abs(xh2) + eta_);
  }
  /// delta2(xhat2) = |theta1| (|c1 xhat2| + delta1 + |d'|) (eq. 36, with |d'| <= d_dot_bound).
  [[nodiscard]] V delta2(double t, V x1, V xh2) const noexcept {
    return L::abs(theta1_) * (L::abs(c1_ * xh2) + delta1(t, x1, xh2) + d_dot_bound_);
  }
  [[nodiscard]] V eta() const noexcept { return eta_; }

 private:
  template <class>
  friend class BasicManipulatorModel;
  V theta1_ = V(-2.0);
  V theta2_ = V(-10.0);
  V inv_j_ = V(1.0);
  V eta_ = V(1.0);
  V d_dot_bound_ = V(1.1);
  V c1_ = V(1e-4);
};
using ManipulatorModel = BasicManipulatorModel<double>;

/// The true plant: model + disturbance. Only the simulator calls d() and accel(). In a batch,
/// the disturbance entry (eq. 33 / 31) is lane 0's for every lane (study/batch.cpp groups so).
/// With [plant.truth] the simulated f, g (and -d/J of eq. 31) are the truth's J, B, MGL, while
/// model() stays the controller's: equal parameters give the same arithmetic as before.
template <class V = double>
class BasicManipulator {
  using L = Lanes<V>;

 public:
  using Model = BasicManipulatorModel<V>;
  using Value = V;
  BasicManipulator() = default;
  BasicManipulator(const ManipulatorParams& p, double c1) requires kScalar<V>
      : entry_(p.entry),
        d_norm_gain_(p.d_norm_gain),
        d_sin_amp_(p.d_sin_amp),
        d_sin_freq_(p.d_sin_freq),
        p_(simulated_params(p)),
        model_(p, c1),
        truth_(p_, c1),
        any_differs_(p_.J != p.J || p_.B != p.B || p_.MGL != p.MGL) {
    j_ = p_.J;
    differs_ = any_differs_ ? 1.0 : 0.0;
  }
  /// A batch: lane w is plant_of(w).
  template <class F>
  explicit BasicManipulator(const F& plant_of) requires(!kScalar<V>)
      : entry_(plant_of(0).params().entry),
        j_(L::make([&](int w) { return plant_of(w).params().J; })),
        d_norm_gain_(L::make([&](int w) { return plant_of(w).params().d_norm_gain; })),
        d_sin_amp_(L::make([&](int w) { return plant_of(w).params().d_sin_amp; })),
        d_sin_freq_(L::make([&](int w) { return plant_of(w).params().d_sin_freq; })),
        p_(plant_of(0).params()),
        freq_common_(L::all(d_sin_freq_ == V(p_.d_sin_freq))),
        model_([&](int w) -> const ManipulatorModel& { return plant_of(w).model(); }),
        truth_([&](int w) -> const ManipulatorModel& { return plant_of(w).truth_model(); }),
        differs_(L::make([&](int w) { return plant_of(w).has_truth() ? 1.0 : 0.0; })) {
    for (int w = 0; w < L::kWidth; ++w) any_differs_ = any_differs_ || plant_of(w).has_truth();
  }

  [[nodiscard]] const Model& model() const noexcept { return model_; }
  /// f and g of the simulated joint (truth J, B, MGL); delta1, delta2 of it are unused.
  [[nodiscard]] const Model& truth_model() const noexcept { return truth_; }
  /// True when [plant.truth] differs from the model (in a batch: in some lane).
  [[nodiscard]] bool has_truth() const noexcept { return any_differs_; }
  /// d(t,x) = 0.1 ||x|| + 0.1 sin(10 t) (eq. 35).
  [[nodiscard]] V d(double t, V x1, V x2) const noexcept {
    if constexpr (kScalar<V>) {
      return p_.d_norm_gain * std::hypot(x1, x2) + p_.d_sin_amp * std::sin(p_.d_sin_freq * t);
    } else {
      // sin(w t) is a function of t alone: one scalar sin for the batch when w is common.
      // Each lane's std::sin(w t), as the scalar plant computes it: one call when w is common.
      const V st = freq_common_
                       ? V(std::sin(p_.d_sin_freq * t))
                       : L::make([&](int w) { return std::sin(L::get(d_sin_freq_, w) * t); });
      return d_norm_gain_ * L::hypot(x1, x2) + d_sin_amp_ * st;
    }
  }
  /// x2' of eq. (33) (or eq. 31 when entry == kEq31).
  [[nodiscard]] V accel(double t, V x1, V x2, V u) const noexcept {
    const V dist = d_effective(t, x1, x2);
    return truth_.f(t, x1, x2) + truth_.g(t, x1) * u + dist;
  }
  /// What the disturbance observer estimates (eq. 15), the part of x2' the model does not
  /// explain: (f_true - f) + (g_true - g) u + d_effective; d_effective without a model error.
  [[nodiscard]] V d_effective(double t, V x1, V x2, V u) const noexcept {
    const V d = d_effective(t, x1, x2);
    if (!any_differs_) return d;
    const V seen =
        (truth_.f(t, x1, x2) - model_.f(t, x1, x2)) + (truth_.g(t, x1) - model_.g(t, x1)) * u + d;
    if constexpr (kScalar<V>) {
      return seen;
    } else {
      return L::select(differs_ > V(0.0), seen, d);
    }
  }
  /// The disturbance as it enters x2' (the quantity d-hat estimates): d or -d/J.
  [[nodiscard]] V d_effective(double t, V x1, V x2) const noexcept {
    if constexpr (kScalar<V>) {
      return p_.entry == DisturbanceEntry::kEq33 ? d(t, x1, x2) : -d(t, x1, x2) / p_.J;
    } else {
      return entry_ == DisturbanceEntry::kEq33 ? d(t, x1, x2) : V(-d(t, x1, x2) / j_);
    }
  }
  /// The simulated joint's parameters (truth J, B, MGL; lane 0's in a batch).
  [[nodiscard]] const ManipulatorParams& params() const noexcept { return p_; }

 private:
  DisturbanceEntry entry_{DisturbanceEntry::kEq33};
  V j_ = V(1.0);
  V d_norm_gain_ = V(0.1);
  V d_sin_amp_ = V(0.1);
  V d_sin_freq_ = V(10.0);
  ManipulatorParams p_{};
  bool freq_common_{true};  ///< every lane has p_.d_sin_freq
  Model model_{};
  Model truth_{};       ///< f, g of the simulated joint ([plant.truth])
  V differs_ = V(0.0);  ///< 1 in the lanes whose truth differs from the model
  bool any_differs_{false};
};
using Manipulator = BasicManipulator<double>;

}  // namespace fxsmc
