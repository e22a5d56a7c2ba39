/// @file
/// Performance indexes of Section 5: IAE (eq. 29) and ISV (eq. 30), convergence times (the
/// section-5 bullets) and chattering indexes of u and d̂ (docs/interpretation.md#10).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/sim/engine.hpp"
#include "fxsmc/sim/signals.hpp"
#include "fxsmc/sim/simulator.hpp"

namespace fxsmc {

struct MetricsSettings {
  double convergence_tol{0.01};  ///< |error| <= tol from then on counts as converged
  double hf_cutoff_hz{50.0};     ///< chattering: share of power above this frequency
  double steady_from{1.0};       ///< s; chattering indexes use t >= steady_from (if < t_final)
};

/// Streaming form of compute_metrics (the one implementation): add() every sample of a uniformly
/// sampled run in time order, then finish(). Keeps O(1) state, plus the u and d̂ columns when the
/// spectral chattering share is wanted (it needs an FFT over the steady part). With
/// keep_spectrum = false, hf_share is NaN and tv_per_s is still exact.
/// The integrals and convergence trackers are those of the rows of M's table
/// (metric_table.hpp); the definitions are in metrics/accumulator_impl.hpp, instantiated for
/// Metrics in metrics.cpp.
template <class M>
class BasicMetricsAccumulator {
 public:
  BasicMetricsAccumulator(double step, const MetricsSettings& ms, bool keep_spectrum = true);
  /// Reserve room for n samples of the u and d̂ columns (no allocation inside add() then).
  void reserve(std::size_t n);
  void add(const Signals& s);
  [[nodiscard]] M finish() const;

 private:
  static constexpr auto kIntegrals = metric_rows_of_kind<M, MetricKind::kIntegral>();
  static constexpr auto kTrackers = metric_rows_of_kind<M, MetricKind::kConvergence>();
  static constexpr std::size_t kNInt = kIntegrals.size();  // eq. (30) ISV_u, eq. (29) IAE_*
  static constexpr std::size_t kNConv = kTrackers.size();  // signals with a convergence time
  double h_;
  MetricsSettings ms_;
  bool keep_spectrum_;
  std::size_t count_{0};
  double t_first_{0.0}, t_last_{0.0};
  std::array<double, kNInt> sum_{}, last_{};  // trapezoid: 0.5 f_0 + f_1 + ... + f_{N-2}; f_{N-1}
  std::array<double, kNConv> conv_t_{};       // first time after the latest sample outside tol
  std::array<bool, kNConv> outside_{};        // the latest sample was outside tol
  long from_nominal_{0};                      // index of steady_from (used when < t_final)
  std::array<double, 2> prev_{}, tv_all_{}, tv_from_{};  // u, d̂: streaming total variation
  std::vector<double> u_, dhat_;                         // only with keep_spectrum
};
using MetricsAccumulator = BasicMetricsAccumulator<Metrics>;
extern template class BasicMetricsAccumulator<Metrics>;

/// The partial-run rule, the one place it is written, for every early stop (status.partial():
/// diverged, g-failure, interrupted): the metrics cover the samples before the stop (a diverged
/// run's bad sample and a g-failure's step are never added), are marked partial, and have no
/// convergence times (the run ended before it could be seen to stay within the tolerance).
[[nodiscard]] Metrics finish_run(const MetricsAccumulator& acc, const SimStatus& status);

/// Metrics of a stored run under the same rule (the bad last sample of a diverged run is left
/// out).
[[nodiscard]] Metrics metrics_of(const SimResult& sim, const MetricsSettings& ms);

/// The same over the prefix t <= t_final of a stored run (Table 2 at several t_f).
[[nodiscard]] Metrics metrics_up_to(const SimResult& sim, double t_final,
                                    const MetricsSettings& ms);

/// The engine's metric sink (sim/engine.hpp): one accumulator per lane and joint; bad samples
/// are skipped, the lane's status is kept for finish_run.
template <int N>
class MetricsSink {
 public:
  MetricsSink(int lanes, double step, const MetricsSettings& ms, bool keep_spectrum,
              std::size_t reserve = 0)
      : status_(static_cast<std::size_t>(lanes)) {
    acc_.reserve(static_cast<std::size_t>(lanes) * static_cast<std::size_t>(N));
    for (std::size_t i = 0; i < static_cast<std::size_t>(lanes) * static_cast<std::size_t>(N);
         ++i) {
      acc_.emplace_back(step, ms, keep_spectrum);
      acc_.back().reserve(reserve);
    }
  }
  void add(int lane, const std::array<Signals, N>& s, bool good) {
    if (!good) return;
    for (int i = 0; i < N; ++i) acc_[index(lane, i)].add(s[static_cast<std::size_t>(i)]);
  }
  void end(int lane, const SimStatus& status) { status_[static_cast<std::size_t>(lane)] = status; }
  [[nodiscard]] Metrics metrics(int lane, int joint) const {
    return finish_run(acc_[index(lane, joint)], status_[static_cast<std::size_t>(lane)]);
  }

 private:
  [[nodiscard]] static std::size_t index(int lane, int joint) noexcept {
    return static_cast<std::size_t>(lane) * static_cast<std::size_t>(N) +
           static_cast<std::size_t>(joint);
  }
  std::vector<MetricsAccumulator> acc_;
  std::vector<SimStatus> status_;
};

/// Trapezoidal integrals over the logged samples (uniform step), eq. (29)-(30).
[[nodiscard]] Metrics compute_metrics(const std::vector<Signals>& log, double step,
                                      const MetricsSettings& ms);

/// First time after which |x(t)| <= tol for every later sample; nullopt if the last sample
/// is outside tol.
[[nodiscard]] std::optional<double> convergence_time(const std::vector<double>& t,
                                                     const std::vector<double>& x, double tol);

/// Chattering index of a uniformly sampled signal (see MetricsSettings).
[[nodiscard]] ChatterIndex chatter_index(const std::vector<double>& x, double step,
                                         double hf_cutoff_hz);

}  // namespace fxsmc
