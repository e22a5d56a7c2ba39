/// @file
/// The definitions of BasicMetricsAccumulator (metrics.hpp), for the table of any value struct
/// M. Included by metrics.cpp, which instantiates them once for Metrics (every library file then
/// calls that copy), and by a test that extends the table (tests/test_metric_table.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "fxsmc/metrics/metrics.hpp"

namespace fxsmc {

template <class M>
BasicMetricsAccumulator<M>::BasicMetricsAccumulator(double step, const MetricsSettings& ms,
                                                    bool keep_spectrum)
    : h_(step), ms_(ms), keep_spectrum_(keep_spectrum) {}

template <class M>
void BasicMetricsAccumulator<M>::reserve(std::size_t n) {
  if (!keep_spectrum_) return;
  u_.reserve(n);
  dhat_.reserve(n);
}

template <class M>
void BasicMetricsAccumulator<M>::add(const Signals& s) {
  // eq. (30) and (29): the integrands and the tracked errors of the table's rows, in its order
  // (constant function pointers: direct calls, inlined).
  const auto f = [&s]<std::size_t... I>(std::index_sequence<I...>) {
    return std::array<double, kNInt>{kIntegrals[I].signal(s)...};
  }
  (std::make_index_sequence<kNInt>{});
  const auto c = [&s]<std::size_t... I>(std::index_sequence<I...>) {
    return std::array<double, kNConv>{kTrackers[I].signal(s)...};
  }
  (std::make_index_sequence<kNConv>{});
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

template <class M>
M BasicMetricsAccumulator<M>::finish() const {
  M m;
  if (count_ == 0) {
    if (!keep_spectrum_) {
      m.chatter_u.hf_share = m.chatter_dhat.hf_share = std::numeric_limits<double>::quiet_NaN();
    }
    return m;
  }
  m.t_final = t_last_;
  // eq. (29)-(30), trapezoid
  std::array<double, kNInt> I{};
  if (count_ >= 2) {
    for (std::size_t i = 0; i < kNInt; ++i) I[i] = (sum_[i] + 0.5 * last_[i]) * h_;
  }
  for (std::size_t i = 0; i < kNInt; ++i) m.*kIntegrals[i].integral = I[i];
  for (std::size_t i = 0; i < kNConv; ++i) {
    if (!outside_[i]) m.*kTrackers[i].convergence = conv_t_[i];
  }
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

}  // namespace fxsmc
