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

#include "fxsmc/core/enum_names.hpp"

namespace fxsmc {

/// Where d enters: eq. (33) (x2' = f + g u + d, the default) or eq. (31) (J q'' + ... + d = u,
/// i.e. x2' = f + g u - d/J). See docs/interpretation.md#4.
enum class DisturbanceEntry { kEq33, kEq31 };
template <>
struct EnumNames<DisturbanceEntry> {
  static constexpr std::array<EnumName<DisturbanceEntry>, 2> kList{
      {{DisturbanceEntry::kEq33, "eq33"}, {DisturbanceEntry::kEq31, "eq31"}}};
};
[[nodiscard]] inline std::string_view to_string(DisturbanceEntry v) noexcept {
  return enum_name(v);
}

/// eq. (32), (35), (36). SI units.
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
};

/// What the designer knows of the manipulator (eq. 33, 36). c1 enters delta2 through eq. (36).
class ManipulatorModel {
 public:
  ManipulatorModel() = default;
  ManipulatorModel(const ManipulatorParams& p, double c1)
      : theta1_(-p.B / p.J),
        theta2_(-p.MGL / p.J),
        inv_j_(1.0 / p.J),
        eta_(p.eta),
        d_dot_bound_(p.d_dot_bound),
        c1_(c1) {}

  /// f(t,x) = theta1 x2 + theta2 sin(x1) (eq. 33); f(t, xhat) is the same with x2 := xhat2.
  [[nodiscard]] double f(double /*t*/, double x1, double x2) const noexcept {
    return theta1_ * x2 + theta2_ * std::sin(x1);
  }
  /// g(t,x1) = 1/J (eq. 33).
  [[nodiscard]] double g(double /*t*/, double /*x1*/) const noexcept { return inv_j_; }
  /// delta1(xhat2) = |theta1| (|xhat2| + eta) (eq. 36).
  [[nodiscard]] double delta1(double /*t*/, double /*x1*/, double xh2) const noexcept {
    return std::abs(theta1_) * (std::abs(xh2) + eta_);
  }
  /// delta2(xhat2) = |theta1| (|c1 xhat2| + delta1 + |d'|) (eq. 36, with |d'| <= d_dot_bound).
  [[nodiscard]] double delta2(double t, double x1, double xh2) const noexcept {
    return std::abs(theta1_) * (std::abs(c1_ * xh2) + delta1(t, x1, xh2) + d_dot_bound_);
  }
  [[nodiscard]] double eta() const noexcept { return eta_; }

 private:
  double theta1_{-2.0};
  double theta2_{-10.0};
  double inv_j_{1.0};
  double eta_{1.0};
  double d_dot_bound_{1.1};
  double c1_{1e-4};
};

/// The true plant: model + disturbance. Only the simulator calls d() and accel().
class Manipulator {
 public:
  using Model = ManipulatorModel;
  Manipulator() = default;
  Manipulator(const ManipulatorParams& p, double c1) : p_(p), model_(p, c1) {}

  [[nodiscard]] const Model& model() const noexcept { return model_; }
  /// d(t,x) = 0.1 ||x|| + 0.1 sin(10 t) (eq. 35).
  [[nodiscard]] double d(double t, double x1, double x2) const noexcept {
    return p_.d_norm_gain * std::hypot(x1, x2) + p_.d_sin_amp * std::sin(p_.d_sin_freq * t);
  }
  /// x2' of eq. (33) (or eq. 31 when entry == kEq31).
  [[nodiscard]] double accel(double t, double x1, double x2, double u) const noexcept {
    const double dist = p_.entry == DisturbanceEntry::kEq33 ? d(t, x1, x2) : -d(t, x1, x2) / p_.J;
    return model_.f(t, x1, x2) + model_.g(t, x1) * u + dist;
  }
  /// The disturbance as it enters x2' (the quantity d-hat estimates): d or -d/J.
  [[nodiscard]] double d_effective(double t, double x1, double x2) const noexcept {
    return p_.entry == DisturbanceEntry::kEq33 ? d(t, x1, x2) : -d(t, x1, x2) / p_.J;
  }
  [[nodiscard]] const ManipulatorParams& params() const noexcept { return p_; }

 private:
  ManipulatorParams p_{};
  Model model_{};
};

}  // namespace fxsmc
