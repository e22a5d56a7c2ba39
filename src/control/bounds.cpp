#include "fxsmc/control/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace fxsmc {

double exact_fixed_time_bound(double alpha, double a, double beta, double b) {
  const double nu = b - a;
  const double k = std::pow(alpha / beta, 1.0 / nu);
  return std::pow(k, 1.0 - a) / alpha * std::numbers::pi /
         (nu * std::sin(std::numbers::pi * (1.0 - a) / nu));
}

double settling_time_quadrature(double alpha, double a, double beta, double b, double y0) {
  if (!(y0 > 0.0)) return 0.0;
  // y = k e^s with alpha k^a = beta k^b: dy/(alpha y^a + beta y^b) = (k^(1-a)/alpha) g(s) ds,
  // g(s) = 1 / (e^((a-1) s) + e^((b-1) s)): smooth, exponentially decaying both ways.
  const double k = std::pow(alpha / beta, 1.0 / (b - a));
  const double scale = std::pow(k, 1.0 - a) / alpha;
  const double lo = -40.0 / (1.0 - a);  // e^(-40) below: left tail e^((1-a) lo)/(1-a)
  const double hi = std::min(std::log(y0 / k), 40.0 / (b - 1.0));
  const auto g = [a, b](double s) {
    return 1.0 / (std::exp((a - 1.0) * s) + std::exp((b - 1.0) * s));
  };
  double tails = std::exp((1.0 - a) * lo) / (1.0 - a);
  if (std::isinf(y0) || hi < std::log(y0 / k)) tails += std::exp((1.0 - b) * hi) / (b - 1.0);
  if (hi <= lo) return scale * std::exp((1.0 - a) * hi) / (1.0 - a);
  const double ds = 1e-3 / std::max(1.0 - a, b - 1.0);
  const long n = std::max(2L, static_cast<long>(std::ceil((hi - lo) / ds)));
  const double h = (hi - lo) / static_cast<double>(n);
  double acc = 0.5 * (g(lo) + g(hi));
  for (long i = 1; i < n; ++i) acc += g(lo + static_cast<double>(i) * h);
  // Euler-Maclaurin end correction: the cut at s = ln(y0/k) is not in the decaying tail.
  const auto dg = [a, b, &g](double x) {
    const double v = g(x);
    return -v * v * ((a - 1.0) * std::exp((a - 1.0) * x) + (b - 1.0) * std::exp((b - 1.0) * x));
  };
  return scale * (acc * h - h * h / 12.0 * (dg(hi) - dg(lo)) + tails);
}

double lemma3_bound(double rho1, double rho2, double rho3, double rho4) {
  return 1.0 / (rho1 * (1.0 - rho2)) + 1.0 / (rho3 * (rho4 - 1.0));
}

double eq7_bound_as_printed(double alpha, OddRatio pq, double beta, OddRatio mn) {
  return (1.0 / alpha) * mn.num / static_cast<double>(mn.num - mn.den) +
         (1.0 / beta) * pq.den / static_cast<double>(pq.den - pq.num);
}

double eq7_bound_corrected(double alpha, OddRatio pq, double beta, OddRatio mn) {
  return 1.0 / (alpha * (1.0 - pq.value())) + 1.0 / (beta * (mn.value() - 1.0));
}

Bounds compute_bounds(Method method, const Gains& g) {
  Bounds b;
  b.applicable = traits_of(method).fixed_time;
  const auto argmin = [](std::initializer_list<std::pair<const char*, double>> xs) {
    auto best = *xs.begin();
    for (const auto& x : xs)
      if (x.second < best.second) best = x;
    return best;
  };
  // eq. (21): omega1 = min(r1, c2, c3, iota1), omega2 = min(r2, c4, c5, iota2)
  const auto w1 = argmin({{"r1", g.r[0]}, {"c2", g.c[1]}, {"c3", g.c[2]}, {"iota1", g.iota[0]}});
  const auto w2 = argmin({{"r2", g.r[1]}, {"c4", g.c[3]}, {"c5", g.c[4]}, {"iota2", g.iota[1]}});
  b.omega1 = w1.second;
  b.omega1_from = w1.first;
  b.omega2 = w2.second;
  b.omega2_from = w2.first;
  // eq. (22): rho1 = omega1, rho2 = beta1, rho3 = 4^(1-beta2) omega2, rho4 = beta2
  b.rho1 = b.omega1;
  b.rho2 = g.beta1;
  b.rho3 = std::pow(4.0, 1.0 - g.beta2) * b.omega2;
  b.rho4 = g.beta2;
  b.T1 = lemma3_bound(b.rho1, b.rho2, b.rho3, b.rho4);
  b.T1_exact = exact_fixed_time_bound(b.rho1, b.rho2, b.rho3, b.rho4);
  for (int j = 0; j < 4; ++j) {
    const OddRatio pq = pq_ratio(g, j), mn = mn_ratio(g, j);
    b.T2_terms[j] = eq7_bound_as_printed(g.a[j], pq, g.b[j], mn);  // eq. (24), term j
    b.T2_terms_corrected[j] = eq7_bound_corrected(g.a[j], pq, g.b[j], mn);
    b.T2_terms_exact[j] = exact_fixed_time_bound(g.a[j], pq.value(), g.b[j], mn.value());
  }
  b.T2 = b.T2_terms[0] + b.T2_terms[1] + b.T2_terms[2] + b.T2_terms[3];
  // e1 settles after s1 (cascade j=2 then j=1); x̃1 (j=3) and Z (j=4) settle in parallel.
  b.T2_exact_cascade = std::max(
      {b.T2_terms_exact[1] + b.T2_terms_exact[0], b.T2_terms_exact[2], b.T2_terms_exact[3]});
  b.T = b.T1 + b.T2;
  b.T_exact = b.T1_exact + b.T2_exact_cascade;
  return b;
}

}  // namespace fxsmc
