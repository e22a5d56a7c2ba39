/// @file
/// Settling time against the size of the initial error (Definition 3, Lemmas 3-4, Remark 7):
/// per method, runs from e1(0) = E over log-spaced E (e2(0) = ratio E, observer at the origin as
/// in eq. 34, or started at the true state) and measures, for each error the proof uses
/// (e1, x̃1, Z, s1, s2, σ, ξ), the first time after which |error| <= tol for good
/// (metrics.convergence_tol), beside the paper's bound T and the exact one (control/bounds.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fxsmc/control/bounds.hpp"
#include "fxsmc/core/stop.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/study/batch.hpp"

namespace fxsmc {

struct SettleSpec {
  std::string source;
  std::vector<std::string> methods;  ///< configuration paths (resolved), one curve each
  std::vector<std::string> sets;     ///< overrides applied to every run
  double e1_from{1e-2}, e1_to{1e3};  ///< |e1(0)| range, log spaced
  int num{11};
  double e2_ratio{0.0};        ///< e2(0) = e2_ratio e1(0)
  bool observer_exact{false};  ///< false: x̂(0) = 0 (eq. 34); true: x̂(0) = x(0)
};

/// Throws ConfigError (key, value, rule); paths relative to the spec file.
[[nodiscard]] SettleSpec load_settle_spec(const std::string& path);

/// The settling times measured: convergence rows of metrics/metric_table.hpp, by name.
inline constexpr auto kSettleMetrics = metrics_named(
    {"conv_e1", "conv_xtilde1", "conv_Z", "conv_s1", "conv_s2", "conv_sigma", "conv_xi"});
/// Their errors (the names after "conv_"): settle.csv's T_<error> columns.
inline constexpr auto kSettleSignals = [] {
  std::array<std::string_view, kSettleMetrics.size()> out{};
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::string_view name = kSettleMetrics[i]->name;
    out[i] = name.substr(name.find('_') + 1);
  }
  return out;
}();

struct SettleRow {
  std::string method;  ///< ffsmc / ftsmc / ofsmc (+ the config path in `config`)
  std::string config;
  int joint{0};  ///< 1, 2, ... for a joint of a multi-joint plant (two-link); 0 for one joint
  double e1_0{0}, e2_0{0}, x1_0{0}, x2_0{0}, x0_norm{0};
  std::string status;  ///< ok / diverged at t = ... / invalid: ...
  double t_final{0};
  std::array<std::optional<double>, kSettleMetrics.size()> T{};  ///< in kSettleSignals order
  std::optional<double> T_all;  ///< max of the seven (none if one never settles)
  Bounds bounds;
  double tol{0};
};

/// Runs every (method, E) point on `threads` threads; rows ordered method-major, E ascending. A
/// multi-joint base (two-link) starts every joint at e1(0) = E from its own reference and gives
/// one row per joint (its gains' bounds), joint ascending.
/// A stop request ends the runs in flight with status "interrupted" (the caller writes nothing).
[[nodiscard]] std::vector<SettleRow> run_settle(const SettleSpec& spec, int threads,
                                                const StopSource* stop = nullptr,
                                                EngineKind engine = kDefaultEngine);

/// settle.csv; a `joint` column (after method) only when a row is a joint of a multi-joint plant.
[[nodiscard]] std::string settle_csv(const std::vector<SettleRow>& rows);

}  // namespace fxsmc
