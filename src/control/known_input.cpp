#include "fxsmc/control/known_input.hpp"

#include <fmt/format.h>

#include "fxsmc/control/levant.hpp"

namespace fxsmc {

void validate(const KnownInputParams& p, double tau, Validator& v) {
  v.require(p.lipschitz > 0.0 && std::isfinite(p.lipschitz), "known_input.lipschitz", p.lipschitz,
            "must be a positive bound on |w'| (rad/s^3)");
  v.require(p.noise >= 0.0 && std::isfinite(p.noise), "known_input.noise", p.noise,
            "must be a non-negative noise bound (rad)");
  v.require(p.accuracy >= 0.0 && std::isfinite(p.accuracy), "known_input.accuracy", p.accuracy,
            "must be non-negative (0: no requirement)");
  if (p.lipschitz > 0.0 && p.noise >= 0.0 && p.accuracy > 0.0 && tau > 0.0) {
    const double b = known_input_w_bound(p, tau);
    v.require(b <= p.accuracy, "known_input.accuracy", p.accuracy,
              fmt::format("cannot be met: with sample time {} s, noise {} rad and lipschitz {} "
                          "the observer's bound is |w_hat - w| <= {:.3g} (mu2 L rho, rho = "
                          "max(Ts, (noise/L)^(1/3)), docs/discretisation.md); lower the sample "
                          "time or the noise, or accept a larger error",
                          tau, p.noise, p.lipschitz, b));
  }
}

KnownInputGains checked_known_input_gains(const KnownInputParams& p, double tau) {
  Validator v;
  validate(p, tau, v);
  v.require(tau > 0.0, "simulation.sample_time", tau, "must be positive");
  v.throw_if_any();
  return known_input_gains(p, tau);
}

}  // namespace fxsmc
