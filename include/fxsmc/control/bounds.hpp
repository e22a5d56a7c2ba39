/// @file
/// Settling-time bounds: Lemma 3 (T1 with rho_1..rho_4 of eq. 22), Lemma 4 / eq. (7) and T2 after
/// eq. (24), T = T1 + T2 (Theorem 3); beside them the exact least upper bounds of the scalar
/// comparison systems y' = -alpha y^a - beta y^b (docs/interpretation.md#12).
#pragma once

#include <array>
#include <string>

#include "fxsmc/control/params.hpp"

namespace fxsmc {

/// sup over y(0) of the settling time of y' = -alpha y^a - beta y^b, 0 < a < 1 < b:
///   T* = k^(1-a)/alpha * pi / ((b-a) sin(pi (1-a)/(b-a))),  k = (alpha/beta)^(1/(b-a)).
[[nodiscard]] double exact_fixed_time_bound(double alpha, double a, double beta, double b);

/// Direct integration of eq. (6) (with y(0) = y0 > 0, the printed y(0) = 0 is a typo): the settling
/// time T(y0) = integral over (0, y0) of dy / (alpha y^a + beta y^b), by the trapezoid rule in
/// s = ln(y/k) (step 1e-3 / max(1-a, b-1), Euler-Maclaurin end correction, analytic tails). y0 =
/// +inf gives the least upper bound.
[[nodiscard]] double settling_time_quadrature(double alpha, double a, double beta, double b,
                                              double y0);

/// Lemma 3: 1/(rho1 (1-rho2)) + 1/(rho3 (rho4-1)).
[[nodiscard]] double lemma3_bound(double rho1, double rho2, double rho3, double rho4);

/// eq. (7) as printed: (1/alpha) m/(m-n) + (1/beta) q/(q-p) for y' = -alpha y^(p/q) - beta y^(m/n).
[[nodiscard]] double eq7_bound_as_printed(double alpha, OddRatio pq, double beta, OddRatio mn);

/// The Lemma-3-type bound for the same system: 1/(alpha (1-p/q)) + 1/(beta (m/n-1)).
[[nodiscard]] double eq7_bound_corrected(double alpha, OddRatio pq, double beta, OddRatio mn);

struct Bounds {
  bool applicable{true};  ///< false for FTSMC: finite-time, the bound depends on x(0)
  double omega1{0}, omega2{0};
  std::string omega1_from, omega2_from;  ///< which gain sets the minimum (e.g. "c2")
  double rho1{0}, rho2{0}, rho3{0}, rho4{0};
  double T1{0};                      ///< Lemma 3 with eq. (22), as the paper computes it
  double T1_exact{0};                ///< exact sup for V' = -rho1 V^rho2 - rho3 V^rho4
  std::array<double, 4> T2_terms{};  ///< eq. (24) term j, as printed
  std::array<double, 4> T2_terms_corrected{};
  std::array<double, 4> T2_terms_exact{};
  double T2{0};                ///< eq. (24) sum, as printed
  double T2_exact_cascade{0};  ///< max(T_s1 + T_e1, T_xtilde1, T_Z) with exact terms
  double T{0};                 ///< T1 + T2, Theorem 3
  double T_exact{0};           ///< T1_exact + T2_exact_cascade
};

[[nodiscard]] Bounds compute_bounds(Method method, const Gains& g);

}  // namespace fxsmc
