/// @file
/// The one list of the indexes in Metrics (Section 5): eq. (30) ISV, eq. (29) IAE, the
/// convergence times of the section-5 bullets (and of the proof's surfaces, eq. 12-15) and the
/// chattering indexes (docs/interpretation.md#10). metrics.json, the sweep CSV, reproduce's
/// tables, report.md, Python and the bench all walk kMetricTable, in its order.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "fxsmc/metrics/metrics.hpp"

namespace fxsmc {

enum class MetricKind {
  kTime,         ///< t_f the indexes cover
  kIntegral,     ///< eq. (29) IAE / eq. (30) ISV (trapezoid over the logged samples)
  kConvergence,  ///< first time after which |error| <= tol for good; nullopt: never
  kChattering,   ///< docs/interpretation.md#10
};

struct MetricDef {
  std::string_view name;  ///< sweep CSV column (the contract: never renamed)
  MetricKind kind{MetricKind::kTime};
  /// metrics.json path ('/'-separated: "convergence/e1"); empty: not in metrics.json.
  std::string_view json;
  std::string_view equation;  ///< where the paper defines it
  std::string_view unit;
  std::string_view label;  ///< report.md row label (Table 2 rows, convergence rows)
  std::string_view text;   ///< reproduce's stdout label (convergence rows; else the name)
  /// Row of the paper's Table 2 (io/paper.hpp kTable2Rows), -1: none.
  int table2_row{-1};
  /// Section-5 convergence listing: print position, -1: not listed; and the paper bullet
  /// (io/paper.hpp kConvergenceBullets) it is read against.
  int section5_row{-1};
  int section5_bullet{-1};
  /// The value; nullopt only for a convergence time that never came (null / an empty cell).
  std::optional<double> (*get)(const Metrics&){nullptr};
};

inline constexpr std::array<MetricDef, 24> kMetricTable = {{
    {"t_end", MetricKind::kTime, "t_final", "t_f: the last logged sample", "s", "", "", -1, -1, -1,
     [](const Metrics& m) -> std::optional<double> { return m.t_final; }},
    {"ISV_u", MetricKind::kIntegral, "ISV_u", "eq. (30): ∫ u^2 dt", "N^2 m^2 s", "ISV_u (eq. 30)",
     "", 0, -1, -1, [](const Metrics& m) -> std::optional<double> { return m.ISV_u; }},
    {"IAE_e1", MetricKind::kIntegral, "IAE_e1", "eq. (29): ∫ |e1| dt", "rad s", "IAE e1 (eq. 29)",
     "", 1, -1, -1, [](const Metrics& m) -> std::optional<double> { return m.IAE_e1; }},
    {"IAE_e2", MetricKind::kIntegral, "IAE_e2", "eq. (29): ∫ |e2| dt", "rad", "IAE e2", "", 2, -1,
     -1, [](const Metrics& m) -> std::optional<double> { return m.IAE_e2; }},
    {"IAE_ehat1", MetricKind::kIntegral, "IAE_ehat1", "eq. (29): ∫ |ê1| dt", "rad s", "IAE ê1", "",
     3, -1, -1, [](const Metrics& m) -> std::optional<double> { return m.IAE_ehat1; }},
    {"IAE_ehat2", MetricKind::kIntegral, "IAE_ehat2", "eq. (29): ∫ |ê2| dt", "rad", "IAE ê2", "", 4,
     -1, -1, [](const Metrics& m) -> std::optional<double> { return m.IAE_ehat2; }},
    {"IAE_xtilde1", MetricKind::kIntegral, "IAE_xtilde1", "eq. (29): ∫ |x̃1| dt", "rad s", "IAE x̃1",
     "", 5, -1, -1, [](const Metrics& m) -> std::optional<double> { return m.IAE_xtilde1; }},
    {"IAE_xtilde2", MetricKind::kIntegral, "IAE_xtilde2", "eq. (29): ∫ |x̃2| dt", "rad", "IAE x̃2",
     "", 6, -1, -1, [](const Metrics& m) -> std::optional<double> { return m.IAE_xtilde2; }},
    {"IAE_Z", MetricKind::kIntegral, "IAE_Z", "eq. (29): ∫ |Z| dt", "rad", "IAE Z", "", 7, -1, -1,
     [](const Metrics& m) -> std::optional<double> { return m.IAE_Z; }},
    {"IAE_dtilde", MetricKind::kIntegral, "IAE_dtilde", "eq. (29) form: ∫ |d̃| dt", "rad/s", "", "",
     -1, -1, -1, [](const Metrics& m) -> std::optional<double> { return m.IAE_dtilde; }},
    {"conv_xtilde1", MetricKind::kConvergence, "convergence/xhat1_to_x1", "section 5: x̂1 -> x1",
     "s", "x̂1 → x1 (x̃1)", "xhat1->x1", -1, 0, 0, [](const Metrics& m) { return m.conv_xtilde1; }},
    {"conv_xtilde2", MetricKind::kConvergence, "convergence/xhat2_to_x2", "section 5: x̂2 -> x2",
     "s", "x̂2 → x2 (x̃2)", "xhat2->x2", -1, 1, 1, [](const Metrics& m) { return m.conv_xtilde2; }},
    {"conv_e1", MetricKind::kConvergence, "convergence/e1", "section 5: e1 -> 0", "s",
     "e1 → 0 (x̂1 → x1 → x1d)", "e1->0", -1, 2, 2, [](const Metrics& m) { return m.conv_e1; }},
    {"conv_e2", MetricKind::kConvergence, "convergence/e2", "section 5: e2 -> 0", "s",
     "e2 → 0 (x̂2 → x2 → x2d)", "e2->0", -1, 3, 3, [](const Metrics& m) { return m.conv_e2; }},
    {"conv_Z", MetricKind::kConvergence, "convergence/Z",
     "section 5: Z -> 0 (the d̂ -> d bullet, \"i.e. Z = 0\")", "s",
     "Z → 0 (paper: the d̂ → d bullet, \"i.e. Z = 0\")", "Z->0", -1, 5, 4,
     [](const Metrics& m) { return m.conv_Z; }},
    {"conv_dtilde", MetricKind::kConvergence, "convergence/dhat_to_d", "section 5: d̂ -> d", "s",
     "d̂ → d", "dhat->d", -1, 4, 4, [](const Metrics& m) { return m.conv_dtilde; }},
    {"conv_s1", MetricKind::kConvergence, "", "eq. (12): s1 -> 0", "s", "", "", -1, -1, -1,
     [](const Metrics& m) { return m.conv_s1; }},
    {"conv_s2", MetricKind::kConvergence, "", "eq. (13): s2 -> 0", "s", "", "", -1, -1, -1,
     [](const Metrics& m) { return m.conv_s2; }},
    {"conv_sigma", MetricKind::kConvergence, "", "eq. (14): σ -> 0", "s", "", "", -1, -1, -1,
     [](const Metrics& m) { return m.conv_sigma; }},
    {"conv_xi", MetricKind::kConvergence, "", "eq. (15): ξ -> 0", "s", "", "", -1, -1, -1,
     [](const Metrics& m) { return m.conv_xi; }},
    {"tv_u", MetricKind::kChattering, "chattering/u/tv_per_s", "total variation of u per second",
     "N m/s", "", "", -1, -1, -1,
     [](const Metrics& m) -> std::optional<double> { return m.chatter_u.tv_per_s; }},
    {"hf_u", MetricKind::kChattering, "chattering/u/hf_share",
     "share of the power of u above hf_cutoff_hz", "1", "", "", -1, -1, -1,
     [](const Metrics& m) -> std::optional<double> { return m.chatter_u.hf_share; }},
    {"tv_dhat", MetricKind::kChattering, "chattering/dhat/tv_per_s",
     "total variation of d̂ per second", "rad/s^3", "", "", -1, -1, -1,
     [](const Metrics& m) -> std::optional<double> { return m.chatter_dhat.tv_per_s; }},
    {"hf_dhat", MetricKind::kChattering, "chattering/dhat/hf_share",
     "share of the power of d̂ above hf_cutoff_hz", "1", "", "", -1, -1, -1,
     [](const Metrics& m) -> std::optional<double> { return m.chatter_dhat.hf_share; }},
}};

/// The entries with a paper Table 2 row, in the paper's row order.
[[nodiscard]] constexpr std::array<const MetricDef*, 8> table2_metrics() {
  std::array<const MetricDef*, 8> out{};
  for (const MetricDef& d : kMetricTable) {
    if (d.table2_row >= 0) out[static_cast<std::size_t>(d.table2_row)] = &d;
  }
  return out;
}

/// The section-5 convergence rows, in their printing order.
[[nodiscard]] constexpr std::array<const MetricDef*, 6> section5_metrics() {
  std::array<const MetricDef*, 6> out{};
  for (const MetricDef& d : kMetricTable) {
    if (d.section5_row >= 0) out[static_cast<std::size_t>(d.section5_row)] = &d;
  }
  return out;
}

/// The entry named `name` (sweep CSV name), nullptr if none.
[[nodiscard]] constexpr const MetricDef* find_metric(std::string_view name) {
  for (const MetricDef& d : kMetricTable) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

}  // namespace fxsmc
