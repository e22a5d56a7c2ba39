/// @file
/// What a plant of the class (8) must provide. The split is deliberate: a `NominalModel` is what
/// the designer knows and all the controller/observers receive; a `Plant` adds the truth (d and
/// the true acceleration) for the simulator only.
#pragma once

#include <concepts>

namespace fxsmc {

/// The designer's knowledge of eq. (8) and Assumptions 1-2: f, g, delta1, delta2, eta, for
/// values of type V (double: one run; a batch: one run per lane, core/simd.hpp). Time is one
/// double for every lane.
template <class M, class V>
concept NominalModelFor = requires(const M& m, double t, V x1, V x2) {
  { m.f(t, x1, x2) } -> std::convertible_to<V>;       // f(t, x); f(t, x̂) with x2 := x̂2
  { m.g(t, x1) } -> std::convertible_to<V>;           // g(t, x1), invertible
  { m.delta1(t, x1, x2) } -> std::convertible_to<V>;  // Assumption 2, in x̂2
  { m.delta2(t, x1, x2) } -> std::convertible_to<V>;
  { m.eta() } -> std::convertible_to<V>;  // Assumption 1
};
template <class M>
concept NominalModel = NominalModelFor<M, double>;

/// A simulated plant: its model plus the truth, for values of type V.
template <class P, class V>
concept PlantFor = requires(const P& p, double t, V x1, V x2, V u) {
  typename P::Model;
  requires NominalModelFor<typename P::Model, V>;
  { p.model() } -> std::convertible_to<const typename P::Model&>;
  { p.accel(t, x1, x2, u) } -> std::convertible_to<V>;     // x2' of eq. (8)
  { p.d_effective(t, x1, x2) } -> std::convertible_to<V>;  // d as it enters x2'
};
template <class P>
concept Plant = PlantFor<P, double>;

}  // namespace fxsmc
