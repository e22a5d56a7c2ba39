/// @file
/// Derivative sources: how the quantities the laws need but nobody measures (e1' in s1 and in
/// dA1/dt, e1'' in s2, x1' inside sigma, q' inside d-hat; see docs/interpretation.md#7) are
/// obtained. The controller never reads the true x2, x2' or d; the oracle source (a diagnostic,
/// labelled in every output) is the only place where truth is handed to it, and it is built by
/// the simulator, not by the controller.
#pragma once

#include <string_view>

#include "fxsmc/core/enum_names.hpp"

namespace fxsmc {

enum class DerivativeSource {
  kBackwardDifference,  ///< differences of the sampled x1, once per step, held over RK4 stages
  kObserver,            ///< unknowns replaced by the observers' estimates only
  kOracle,              ///< DIAGNOSTIC: true x2, x2' (reads the plant; not a realisable controller)
  kLevant,      ///< Levant's robust exact differentiator of the sampled x1 (control/levant.hpp)
  kKnownInput,  ///< sampled mode: observer with the known input f̂ + g u (control/known_input.hpp)
};

FXSMC_ENUM_NAMES(DerivativeSource, {DerivativeSource::kBackwardDifference, "backward-difference"},
                 {DerivativeSource::kObserver, "observer"}, {DerivativeSource::kOracle, "oracle"},
                 {DerivativeSource::kLevant, "levant"},
                 {DerivativeSource::kKnownInput, "known-input"});
[[nodiscard]] inline bool parse_derivative_source(std::string_view s,
                                                  DerivativeSource& out) noexcept {
  return parse_enum(s, out);
}

/// Estimates handed to the controller for one evaluation (ignored by the observer source, which
/// forms its own from the observer states).
template <class V>
struct BasicDerivativeEstimate {
  V x1_dot = V(0.0);         ///< estimate of x1' (rad/s)
  V x1_ddot = V(0.0);        ///< estimate of x1'' without the u term (rad/s^2)
  V x1_ddot_per_u = V(0.0);  ///< coefficient of u in x1'' (oracle only; 0 for held estimates)
  V q_dot = V(0.0);          ///< estimate of q' (eq. 15)
};
using DerivativeEstimate = BasicDerivativeEstimate<double>;

/// Backward differences of the sampled x1 and of the DO's q = e1' - int p dt, updated once per
/// step at t_k and held over the RK4 stages (a zero-order hold, as a Simulink Derivative block
/// followed by a hold would give). Start-up rule (NOTE(interp-7)): a difference whose stencil
/// lacks samples is 0 (x1' from k >= 1; x1'' and q' from k >= 2). V: double (one run, the code
/// as it was), float, or a batch of runs (one per lane, all started at the same sample).
template <class V>
class BasicBackwardDifference {
 public:
  using Estimate = BasicDerivativeEstimate<V>;
  explicit BasicBackwardDifference(double h) : inv_h_(V(1.0 / h)) {}

  /// Push the samples taken at t_k: measured x1, the x2d(t_k) of the reference and the DO
  /// state P = int p dt. Returns the held estimate for the step [t_k, t_k+1].
  Estimate push(V x1, V x2d, V p_int) noexcept {
    y2_ = y1_;
    y1_ = y0_;
    y0_ = x1;
    const V q_prev = q0_;
    ++count_;
    Estimate e{};
    if (count_ >= 2) e.x1_dot = (y0_ - y1_) * inv_h_;                           // x1'(t_k)
    if (count_ >= 3) e.x1_ddot = (y0_ - V(2.0) * y1_ + y2_) * inv_h_ * inv_h_;  // x1''
    q0_ = (e.x1_dot - x2d) - p_int;                                             // q = e1' - ∫p
    if (count_ >= 3) e.q_dot = (q0_ - q_prev) * inv_h_;                         // q'(t_k)
    return e;
  }

 private:
  V inv_h_;
  V y0_ = V(0.0), y1_ = V(0.0), y2_ = V(0.0);
  V q0_ = V(0.0);
  long count_{0};
};
using BackwardDifference = BasicBackwardDifference<double>;

}  // namespace fxsmc
