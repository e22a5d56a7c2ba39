#include "fxsmc/metrics/metrics.hpp"

#include <cmath>
#include <complex>
#include <unsupported/Eigen/FFT>

namespace fxsmc {
namespace {

template <class F>
double trapz(const std::vector<Signals>& log, double h, F&& f) {
  if (log.size() < 2) return 0.0;
  double acc = 0.5 * (f(log.front()) + f(log.back()));
  for (std::size_t i = 1; i + 1 < log.size(); ++i) acc += f(log[i]);
  return acc * h;
}

template <class F>
std::vector<double> column(const std::vector<Signals>& log, F&& f, std::size_t from = 0) {
  std::vector<double> v;
  v.reserve(log.size() - std::min(from, log.size()));
  for (std::size_t i = from; i < log.size(); ++i) v.push_back(f(log[i]));
  return v;
}

}  // namespace

std::optional<double> convergence_time(const std::vector<double>& t, const std::vector<double>& x,
                                       double tol) {
  if (x.empty()) return std::nullopt;
  if (!(std::abs(x.back()) <= tol)) return std::nullopt;
  for (std::size_t i = x.size(); i-- > 0;) {
    if (!(std::abs(x[i]) <= tol)) return t[i + 1];
  }
  return t.front();
}

ChatterIndex chatter_index(const std::vector<double>& x, double step, double hf_cutoff_hz) {
  ChatterIndex c;
  if (x.size() < 4) return c;
  double tv = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) tv += std::abs(x[i] - x[i - 1]);
  c.tv_per_s = tv / (static_cast<double>(x.size() - 1) * step);
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  std::vector<double> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] - mean;
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spec;
  fft.fwd(spec, y);
  const auto n = static_cast<double>(y.size());
  double total = 0.0, high = 0.0;
  for (std::size_t k = 1; k <= y.size() / 2; ++k) {
    const double f = static_cast<double>(k) / (n * step);
    const double p = std::norm(spec[k]);
    total += p;
    if (f > hf_cutoff_hz) high += p;
  }
  c.hf_share = total > 0.0 ? high / total : 0.0;
  return c;
}

Metrics compute_metrics(const std::vector<Signals>& log, double h, const MetricsSettings& ms) {
  Metrics m;
  if (log.empty()) return m;
  m.t_final = log.back().t;
  m.ISV_u = trapz(log, h, [](const Signals& s) { return s.u * s.u; });
  m.IAE_e1 = trapz(log, h, [](const Signals& s) { return std::abs(s.e1); });
  m.IAE_e2 = trapz(log, h, [](const Signals& s) { return std::abs(s.e2); });
  m.IAE_ehat1 = trapz(log, h, [](const Signals& s) { return std::abs(s.ehat1); });
  m.IAE_ehat2 = trapz(log, h, [](const Signals& s) { return std::abs(s.ehat2); });
  m.IAE_xtilde1 = trapz(log, h, [](const Signals& s) { return std::abs(s.xtilde1); });
  m.IAE_xtilde2 = trapz(log, h, [](const Signals& s) { return std::abs(s.xtilde2); });
  m.IAE_Z = trapz(log, h, [](const Signals& s) { return std::abs(s.Z); });
  m.IAE_dtilde = trapz(log, h, [](const Signals& s) { return std::abs(s.dtilde); });
  const auto t = column(log, [](const Signals& s) { return s.t; });
  const double tol = ms.convergence_tol;
  m.conv_xtilde1 = convergence_time(t, column(log, [](const Signals& s) { return s.xtilde1; }), tol);
  m.conv_xtilde2 = convergence_time(t, column(log, [](const Signals& s) { return s.xtilde2; }), tol);
  m.conv_e1 = convergence_time(t, column(log, [](const Signals& s) { return s.e1; }), tol);
  m.conv_e2 = convergence_time(t, column(log, [](const Signals& s) { return s.e2; }), tol);
  m.conv_Z = convergence_time(t, column(log, [](const Signals& s) { return s.Z; }), tol);
  m.conv_dtilde = convergence_time(t, column(log, [](const Signals& s) { return s.dtilde; }), tol);
  std::size_t from = 0;
  if (ms.steady_from < m.t_final) {
    from = static_cast<std::size_t>(std::lround((ms.steady_from - log.front().t) / h));
  }
  m.chatter_u = chatter_index(column(log, [](const Signals& s) { return s.u; }, from), h, ms.hf_cutoff_hz);
  m.chatter_dhat =
      chatter_index(column(log, [](const Signals& s) { return s.dhat; }, from), h, ms.hf_cutoff_hz);
  return m;
}

}  // namespace fxsmc
