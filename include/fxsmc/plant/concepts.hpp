/// @file
/// What a plant of the class (8) must provide. The split is deliberate: a `NominalModel` is what
/// the designer knows and all the controller/observers receive; a `Plant` adds the truth (d and
/// the true acceleration) for the simulator only.
#pragma once

#include <concepts>

namespace fxsmc {

/// The designer's knowledge of eq. (8) and Assumptions 1-2: f, g, delta1, delta2, eta.
template <class M>
concept NominalModel = requires(const M& m, double t, double x1, double x2) {
  { m.f(t, x1, x2) } -> std::convertible_to<double>;       // f(t, x); f(t, x̂) with x2 := x̂2
  { m.g(t, x1) } -> std::convertible_to<double>;           // g(t, x1), invertible
  { m.delta1(t, x1, x2) } -> std::convertible_to<double>;  // Assumption 2, in x̂2
  { m.delta2(t, x1, x2) } -> std::convertible_to<double>;
  { m.eta() } -> std::convertible_to<double>;  // Assumption 1
};

/// A simulated plant: its model plus the truth.
template <class P>
concept Plant = requires(const P& p, double t, double x1, double x2, double u) {
  typename P::Model;
  requires NominalModel<typename P::Model>;
  { p.model() } -> std::convertible_to<const typename P::Model&>;
  { p.accel(t, x1, x2, u) } -> std::convertible_to<double>;     // x2' of eq. (8)
  { p.d_effective(t, x1, x2) } -> std::convertible_to<double>;  // d as it enters x2'
};

}  // namespace fxsmc
