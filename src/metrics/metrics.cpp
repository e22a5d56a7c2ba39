#include "fxsmc/metrics/metrics.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <unsupported/Eigen/FFT>

#include "fxsmc/metrics/accumulator_impl.hpp"

namespace fxsmc {

std::optional<double> convergence_time(const std::vector<double>& t, const std::vector<double>& x,
                                       double tol) {
  if (x.empty()) return std::nullopt;
  if (!(std::abs(x.back()) <= tol)) return std::nullopt;
  for (std::size_t i = x.size(); i-- > 0;) {
    if (!(std::abs(x[i]) <= tol)) return t[i + 1];
  }
  return t.front();
}

namespace {
/// Largest m <= n whose prime factors are 2, 3 and 5 only. Eigen's (kiss) FFT is O(n^2) for a
/// prime n (9001 samples took ~0.4 s); a 5-smooth length keeps it O(n log n).
std::size_t fft_friendly_length(std::size_t n) {
  for (std::size_t m = n; m > 1; --m) {
    std::size_t r = m;
    for (std::size_t f : {2u, 3u, 5u}) {
      while (r % f == 0) r /= f;
    }
    if (r == 1) return m;
  }
  return n;
}
}  // namespace

ChatterIndex chatter_index(const std::vector<double>& x, double step, double hf_cutoff_hz) {
  ChatterIndex c;
  if (x.size() < 4) return c;
  double tv = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) tv += std::abs(x[i] - x[i - 1]);
  c.tv_per_s = tv / (static_cast<double>(x.size() - 1) * step);
  // The spectrum uses the last m samples, m = the largest 5-smooth length <= n (at most a few
  // samples fewer; docs/interpretation.md#10).
  const std::size_t m = fft_friendly_length(x.size());
  const std::size_t off = x.size() - m;
  double mean = 0.0;
  for (std::size_t i = off; i < x.size(); ++i) mean += x[i];
  mean /= static_cast<double>(m);
  std::vector<double> y(m);
  for (std::size_t i = 0; i < m; ++i) y[i] = x[off + i] - mean;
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

// The one instantiation every library file calls (metrics.hpp declares it extern).
template class BasicMetricsAccumulator<Metrics>;

Metrics compute_metrics(const std::vector<Signals>& log, double h, const MetricsSettings& ms) {
  MetricsAccumulator acc(h, ms);
  acc.reserve(log.size());
  for (const Signals& s : log) acc.add(s);
  return acc.finish();
}

Metrics finish_run(const MetricsAccumulator& acc, const SimStatus& status) {
  Metrics m = acc.finish();
  if (status.partial()) {
    m.partial = true;
    // Unknown: the run ended before it could be seen to stay within the tolerance.
    for (const MetricDef& d : kMetricTable) {
      if (d.convergence) m.*d.convergence = std::nullopt;
    }
  }
  return m;
}

namespace {
/// Metrics of log[0, n) of a stored run; a diverged run's bad last sample never enters.
Metrics metrics_of_prefix(const SimResult& sim, std::size_t n, const MetricsSettings& ms) {
  const bool stopped_inside = sim.status.partial() && n >= sim.log.size();
  // A diverged run's last sample is the bad one (it may be inf / NaN); a g-failure logs nothing
  // at its step.
  if (stopped_inside && sim.status.diverged() && n > 0) n = sim.log.size() - 1;
  MetricsAccumulator acc(sim.step, ms);
  acc.reserve(n);
  for (std::size_t i = 0; i < n; ++i) acc.add(sim.log[i]);
  return finish_run(acc, stopped_inside ? sim.status : SimStatus{});
}
}  // namespace

Metrics metrics_of(const SimResult& sim, const MetricsSettings& ms) {
  return metrics_of_prefix(sim, sim.log.size(), ms);
}

Metrics metrics_up_to(const SimResult& sim, double t_final, const MetricsSettings& ms) {
  std::size_t n = 0;
  while (n < sim.log.size() && sim.log[n].t <= t_final + 0.5 * sim.step) ++n;
  return metrics_of_prefix(sim, n, ms);
}

}  // namespace fxsmc
