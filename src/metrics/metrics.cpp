#include "fxsmc/metrics/metrics.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <unsupported/Eigen/FFT>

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

MetricsAccumulator::MetricsAccumulator(double step, const MetricsSettings& ms, bool keep_spectrum)
    : h_(step), ms_(ms), keep_spectrum_(keep_spectrum) {}

void MetricsAccumulator::reserve(std::size_t n) {
  if (!keep_spectrum_) return;
  u_.reserve(n);
  dhat_.reserve(n);
}

void MetricsAccumulator::add(const Signals& s) {
  // eq. (30) and (29): integrands in the order of Metrics
  const std::array<double, kNInt> f = {s.u * s.u,           std::abs(s.e1),    std::abs(s.e2),
                                       std::abs(s.ehat1),   std::abs(s.ehat2), std::abs(s.xtilde1),
                                       std::abs(s.xtilde2), std::abs(s.Z),     std::abs(s.dtilde)};
  const std::array<double, kNConv> c = {s.xtilde1, s.xtilde2, s.e1, s.e2,    s.Z,
                                        s.dtilde,  s.s1,      s.s2, s.sigma, s.xi};
  const std::array<double, 2> ch = {s.u, s.dhat};
  if (count_ == 0) {
    t_first_ = s.t;
    for (std::size_t i = 0; i < kNInt; ++i) sum_[i] = 0.5 * f[i];
    conv_t_.fill(s.t);
    from_nominal_ = std::lround((ms_.steady_from - s.t) / h_);
  } else {
    if (count_ >= 2) {
      for (std::size_t i = 0; i < kNInt; ++i) sum_[i] += last_[i];
    }
    const long k = static_cast<long>(count_);
    for (std::size_t i = 0; i < 2; ++i) {
      const double d = std::abs(ch[i] - prev_[i]);
      tv_all_[i] += d;
      if (k - 1 >= from_nominal_) tv_from_[i] += d;
    }
  }
  last_ = f;
  prev_ = ch;
  for (std::size_t i = 0; i < kNConv; ++i) {
    const bool out = !(std::abs(c[i]) <= ms_.convergence_tol);  // NaN counts as outside
    if (!out && outside_[i]) conv_t_[i] = s.t;
    outside_[i] = out;
  }
  if (keep_spectrum_) {
    u_.push_back(s.u);
    dhat_.push_back(s.dhat);
  }
  t_last_ = s.t;
  ++count_;
}

Metrics MetricsAccumulator::finish() const {
  Metrics m;
  if (count_ == 0) {
    if (!keep_spectrum_) {
      m.chatter_u.hf_share = m.chatter_dhat.hf_share = std::numeric_limits<double>::quiet_NaN();
    }
    return m;
  }
  m.t_final = t_last_;
  std::array<double, kNInt> I{};
  if (count_ >= 2) {
    for (std::size_t i = 0; i < kNInt; ++i) I[i] = (sum_[i] + 0.5 * last_[i]) * h_;
  }
  m.ISV_u = I[0];
  m.IAE_e1 = I[1];
  m.IAE_e2 = I[2];
  m.IAE_ehat1 = I[3];
  m.IAE_ehat2 = I[4];
  m.IAE_xtilde1 = I[5];
  m.IAE_xtilde2 = I[6];
  m.IAE_Z = I[7];
  m.IAE_dtilde = I[8];
  std::array<std::optional<double>, kNConv> conv;
  for (std::size_t i = 0; i < kNConv; ++i) {
    if (!outside_[i]) conv[i] = conv_t_[i];
  }
  m.conv_xtilde1 = conv[0];
  m.conv_xtilde2 = conv[1];
  m.conv_e1 = conv[2];
  m.conv_e2 = conv[3];
  m.conv_Z = conv[4];
  m.conv_dtilde = conv[5];
  m.conv_s1 = conv[6];
  m.conv_s2 = conv[7];
  m.conv_sigma = conv[8];
  m.conv_xi = conv[9];
  // Chattering over t >= steady_from when steady_from < t_final, else over the whole run.
  const std::size_t from = ms_.steady_from < m.t_final && from_nominal_ > 0
                               ? static_cast<std::size_t>(from_nominal_)
                               : 0;
  if (keep_spectrum_) {
    const auto tail = [from](const std::vector<double>& v) {
      return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(std::min(from, v.size())),
                                 v.end());
    };
    m.chatter_u = chatter_index(tail(u_), h_, ms_.hf_cutoff_hz);
    m.chatter_dhat = chatter_index(tail(dhat_), h_, ms_.hf_cutoff_hz);
  } else {
    const std::size_t len = count_ - std::min(from, count_);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m.chatter_u.hf_share = m.chatter_dhat.hf_share = nan;
    if (len >= 4) {  // as chatter_index: fewer than 4 samples give zeros
      const double span = static_cast<double>(len - 1) * h_;
      m.chatter_u.tv_per_s = (from > 0 ? tv_from_[0] : tv_all_[0]) / span;
      m.chatter_dhat.tv_per_s = (from > 0 ? tv_from_[1] : tv_all_[1]) / span;
    }
  }
  return m;
}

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
    m.conv_xtilde1 = m.conv_xtilde2 = m.conv_e1 = m.conv_e2 = m.conv_Z = m.conv_dtilde =
        std::nullopt;
    m.conv_s1 = m.conv_s2 = m.conv_sigma = m.conv_xi = std::nullopt;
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
