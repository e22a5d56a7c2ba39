#include "fxsmc/control/levant.hpp"

#include <fmt/format.h>

namespace fxsmc {

void require_levant_order(int order, Validator& v) {
  v.require_int(order >= 2, "levant.order", order,
                "must be at least 2 for simulation.derivatives = \"levant\" (s2 needs x1'')");
}

void validate_controller_levant(const LevantParams& p, Validator& v) {
  validate(p, v, "levant");
  require_levant_order(p.order, v);
}

void validate(const LevantParams& p, Validator& v, const std::string& prefix) {
  v.require_int(
      p.order >= 1 && p.order <= kLevantMaxOrder, prefix + ".order", p.order,
      fmt::format("must be between 1 and {} (Levant's coefficient table)", kLevantMaxOrder));
  v.require(p.lipschitz > 0.0, prefix + ".lipschitz", p.lipschitz,
            "must be positive (L bounds |f^(order+1)|)");
  v.require(p.lipschitz_q >= 0.0, prefix + ".lipschitz_q", p.lipschitz_q,
            "must be non-negative (0 = the same as lipschitz)");
  v.require(p.noise >= 0.0 && std::isfinite(p.noise), prefix + ".noise", p.noise,
            "must be a non-negative noise bound (rad)");
}

LevantCoefficients checked_levant_coefficients(const LevantParams& p, double tau) {
  Validator v;
  validate(p, v, "levant");
  v.require(tau > 0.0 && std::isfinite(tau), "levant sample period", tau, "must be positive");
  v.throw_if_any();
  return levant_coefficients(p, tau);
}

}  // namespace fxsmc
