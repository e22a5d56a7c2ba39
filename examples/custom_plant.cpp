// A user's own plant as a C++ type, run by FFSMC at compiled speed: ship heading, Norrbin's
// nonlinear Nomoto model T r' + r + a r^3 = K delta + w(t) (x1 = heading psi, x2 = yaw rate r).
#include <fmt/format.h>

#include <cmath>

#include "fxsmc/metrics/metrics.hpp"
#include "fxsmc/sim/simulator.hpp"

struct ShipModel {  // what the controller knows (NominalModel): f, g, delta1, delta2, eta
  double T = 10.0, K = 0.5, a = 0.3, eta_ = 1.0;  // s, 1/s, s^2/rad^2, rad/s (illustrative)
  double f(double, double, double r) const { return -(r + a * r * r * r) / T; }
  double g(double, double) const { return K / T; }
  double delta1(double, double, double rh) const {  // |f(x^) - f(x)| with |r| <= eta
    return (std::abs(rh) + eta_ + a * (std::pow(std::abs(rh), 3) + std::pow(eta_, 3))) / T;
  }
  double delta2(double t, double x1, double rh) const { return (delta1(t, x1, rh) + 0.1) / T; }
  double eta() const { return eta_; }
};
struct Ship {  // the truth (Plant): model + a wave yaw moment the controller never sees
  using Model = ShipModel;
  ShipModel m;
  const Model& model() const { return m; }
  double d_effective(double t, double, double) const { return 0.02 * std::sin(0.6 * t) / m.T; }
  double accel(double t, double x1, double x2, double u) const {
    return m.f(t, x1, x2) + m.g(t, x1) * u + d_effective(t, x1, x2);  // eq. (8)
  }
};

int main() {
  const fxsmc::ClosedLoop<Ship, fxsmc::SinusoidReference> loop(Ship{}, {0.3, 0.5, 0.0, 0.0}, {});
  fxsmc::State x0 = fxsmc::State::Zero();
  x0[fxsmc::kX1] = -0.2;  // heading starts 0.5 rad off the reference 0.3 cos(0.5 t)
  const fxsmc::SimResult r = fxsmc::simulate(loop, x0, {0.0, 20.0, 1e-3});
  const fxsmc::Metrics m = fxsmc::compute_metrics(r.log, 1e-3, {});
  fmt::print(
      "ship heading, FFSMC (Table 1 gains): {}, IAE_e1 = {:.4g}, ISV_u = {:.4g}, |e1(20 s)| = "
      "{:.2e} rad\n",
      r.status.describe(), m.IAE_e1, m.ISV_u, std::abs(r.log.back().e1));
  return r.status.ok() && std::abs(r.log.back().e1) < 1e-3 ? 0 : 1;
}
