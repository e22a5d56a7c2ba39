#include "fxsmc/control/levant.hpp"

#include <fmt/format.h>

namespace fxsmc {

namespace {
// Levant (2003), recursive-form coefficients lambda_0..lambda_5 (valid choice for n <= 5).
constexpr std::array<double, kLevantMaxOrder + 1> kLambda = {1.1, 1.5, 2.0, 3.0, 5.0, 8.0};
}  // namespace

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

double levant_coefficient(int n, int i) noexcept {
  // k_i = prod_{j=0..i} lambda_{n-j}^{(n-i)/(n-j)}: the recursive form (lambda_{n-j}) rewritten
  // in the non-recursive one (Levant 2003, Sec. 3).
  double k = 1.0;
  for (int j = 0; j <= i; ++j) {
    const double lam = kLambda[static_cast<std::size_t>(n - j)];
    k *= j == i ? lam : std::pow(lam, static_cast<double>(n - i) / static_cast<double>(n - j));
  }
  return k;
}

LevantCoefficients levant_coefficients(const LevantParams& p, double tau) noexcept {
  LevantCoefficients c;
  c.n = p.order;
  c.tau = tau;
  c.homogeneous = p.discretisation == LevantDiscretisation::kHomogeneous;
  const auto np1 = static_cast<double>(c.n + 1);
  for (int i = 0; i <= c.n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    c.gain[iu] =
        levant_coefficient(c.n, i) * std::pow(p.lipschitz, static_cast<double>(i + 1) / np1);
    c.expo[iu] = static_cast<double>(c.n - i) / np1;
  }
  double fact = 1.0;
  for (int j = 1; j <= kLevantMaxOrder; ++j) {
    fact *= static_cast<double>(j);
    c.taylor[static_cast<std::size_t>(j)] = std::pow(tau, j) / fact;
  }
  return c;
}

LevantCoefficients checked_levant_coefficients(const LevantParams& p, double tau) {
  Validator v;
  validate(p, v, "levant");
  v.require(tau > 0.0 && std::isfinite(tau), "levant sample period", tau, "must be positive");
  v.throw_if_any();
  return levant_coefficients(p, tau);
}

}  // namespace fxsmc
