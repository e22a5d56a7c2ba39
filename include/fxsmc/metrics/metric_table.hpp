/// @file
/// The one list of the indexes in Metrics (Section 5): eq. (30) ISV, eq. (29) IAE, the
/// convergence times of the section-5 bullets (and of the proof's surfaces, eq. 12-15) and the
/// chattering indexes (docs/interpretation.md#10). A row of FXSMC_METRIC_ROWS is a Metrics field,
/// a kMetricTable entry and the accumulator's integrand or tracked error (MetricsAccumulator);
/// metrics.json, the sweep CSV, reproduce's tables, report.md, Python, the browser page and the
/// bench all walk kMetricTable, in its order.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string_view>
#include <type_traits>

#include "fxsmc/sim/signals.hpp"

namespace fxsmc {

enum class MetricKind {
  kTime,         ///< t_f the indexes cover
  kIntegral,     ///< eq. (29) IAE / eq. (30) ISV (trapezoid over the logged samples)
  kConvergence,  ///< first time after which |error| <= tol for good; nullopt: never
  kChattering,   ///< docs/interpretation.md#10
};

/// The integrals and convergence times, one row each, in table (and sweep CSV) order:
///   X(name, kind, json, equation, unit, label, text, table2_row, section5_row, section5_bullet,
///     signal)
/// with the meaning of BasicMetricDef's members; `signal` is an expression of the logged sample
/// `s` (parenthesised if it has a comma): a kIntegral row's integrand, a kConvergence row's error
/// (|signal| <= tol counts as converged). t_end and the chattering indexes are computed by hand
/// (MetricsAccumulator) and sit before and after these rows (metric_table()).
#define FXSMC_METRIC_ROWS(X)                                                                       \
  X(ISV_u, kIntegral, "ISV_u", "eq. (30): ∫ u^2 dt", "N^2 m^2 s", "ISV_u (eq. 30)", "", 0, -1, -1, \
    (s.u * s.u))                                                                                   \
  X(IAE_e1, kIntegral, "IAE_e1", "eq. (29): ∫ |e1| dt", "rad s", "IAE e1 (eq. 29)", "", 1, -1, -1, \
    std::abs(s.e1))                                                                                \
  X(IAE_e2, kIntegral, "IAE_e2", "eq. (29): ∫ |e2| dt", "rad", "IAE e2", "", 2, -1, -1,            \
    std::abs(s.e2))                                                                                \
  X(IAE_ehat1, kIntegral, "IAE_ehat1", "eq. (29): ∫ |ê1| dt", "rad s", "IAE ê1", "", 3, -1, -1,    \
    std::abs(s.ehat1))                                                                             \
  X(IAE_ehat2, kIntegral, "IAE_ehat2", "eq. (29): ∫ |ê2| dt", "rad", "IAE ê2", "", 4, -1, -1,      \
    std::abs(s.ehat2))                                                                             \
  X(IAE_xtilde1, kIntegral, "IAE_xtilde1", "eq. (29): ∫ |x̃1| dt", "rad s", "IAE x̃1", "", 5, -1,    \
    -1, std::abs(s.xtilde1))                                                                       \
  X(IAE_xtilde2, kIntegral, "IAE_xtilde2", "eq. (29): ∫ |x̃2| dt", "rad", "IAE x̃2", "", 6, -1, -1,  \
    std::abs(s.xtilde2))                                                                           \
  X(IAE_Z, kIntegral, "IAE_Z", "eq. (29): ∫ |Z| dt", "rad", "IAE Z", "", 7, -1, -1, std::abs(s.Z)) \
  X(IAE_dtilde, kIntegral, "IAE_dtilde", "eq. (29) form: ∫ |d̃| dt", "rad/s", "", "", -1, -1, -1,   \
    std::abs(s.dtilde))                                                                            \
  X(conv_xtilde1, kConvergence, "convergence/xhat1_to_x1", "section 5: x̂1 -> x1", "s",             \
    "x̂1 → x1 (x̃1)", "xhat1->x1", -1, 0, 0, s.xtilde1)                                              \
  X(conv_xtilde2, kConvergence, "convergence/xhat2_to_x2", "section 5: x̂2 -> x2", "s",             \
    "x̂2 → x2 (x̃2)", "xhat2->x2", -1, 1, 1, s.xtilde2)                                              \
  X(conv_e1, kConvergence, "convergence/e1", "section 5: e1 -> 0", "s", "e1 → 0 (x̂1 → x1 → x1d)",  \
    "e1->0", -1, 2, 2, s.e1)                                                                       \
  X(conv_e2, kConvergence, "convergence/e2", "section 5: e2 -> 0", "s", "e2 → 0 (x̂2 → x2 → x2d)",  \
    "e2->0", -1, 3, 3, s.e2)                                                                       \
  X(conv_Z, kConvergence, "convergence/Z",                                                         \
    "section 5: Z -> 0 (the d̂ -> d bullet, \"i.e. Z = 0\")", "s",                                  \
    "Z → 0 (paper: the d̂ → d bullet, \"i.e. Z = 0\")", "Z->0", -1, 5, 4, s.Z)                      \
  X(conv_dtilde, kConvergence, "convergence/dhat_to_d", "section 5: d̂ -> d", "s", "d̂ → d",         \
    "dhat->d", -1, 4, 4, s.dtilde)                                                                 \
  X(conv_s1, kConvergence, "", "eq. (12): s1 -> 0", "s", "", "", -1, -1, -1, s.s1)                 \
  X(conv_s2, kConvergence, "", "eq. (13): s2 -> 0", "s", "", "", -1, -1, -1, s.s2)                 \
  X(conv_sigma, kConvergence, "", "eq. (14): σ -> 0", "s", "", "", -1, -1, -1, s.sigma)            \
  X(conv_xi, kConvergence, "", "eq. (15): ξ -> 0", "s", "", "", -1, -1, -1, s.xi)

/// A row's Metrics field: double for an integral, optional for a convergence time.
template <MetricKind K>
using metric_value_t =
    std::conditional_t<K == MetricKind::kConvergence, std::optional<double>, double>;
#define FXSMC_METRIC_FIELD(name, kind, ...) \
  ::fxsmc::metric_value_t<::fxsmc::MetricKind::kind> name{};

struct ChatterIndex {
  double tv_per_s{0.0};  ///< total variation per second, sum |x_{k+1} - x_k| / T
  double hf_share{0.0};  ///< share of (mean-removed) power above hf_cutoff_hz, in [0, 1]
};

struct Metrics {
  double t_final{0.0};  ///< the t_f the integrals run to (the last logged sample)
  /// One field per row of FXSMC_METRIC_ROWS: ISV_u (eq. 30), IAE_e1 ... IAE_dtilde (eq. 29);
  /// the convergence times conv_xtilde1 ... conv_dtilde (s; nullopt when the error is outside
  /// tol at t_final) and those of the proof's surfaces conv_s1 ... conv_xi (eq. 12-15, same rule
  /// and tolerance; fxsmc settle).
  FXSMC_METRIC_ROWS(FXSMC_METRIC_FIELD)
  ChatterIndex chatter_u, chatter_dhat;
  /// The run diverged before t_final: every index covers [t0, t_final] only (the samples
  /// before the bad one) and the convergence times are unknown (nullopt).
  bool partial{false};
};

/// One index of the table of the value struct M (Metrics, or a test's extension of it).
template <class M>
struct BasicMetricDef {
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
  std::optional<double> (*get)(const M&){nullptr};
  /// kIntegral: the integrand; kConvergence: the error. nullptr for the hand-computed rows.
  double (*signal)(const Signals&){nullptr};
  double M::*integral{nullptr};                    ///< kIntegral: the field the accumulator fills
  std::optional<double> M::*convergence{nullptr};  ///< kConvergence: likewise
};
using MetricDef = BasicMetricDef<Metrics>;

template <class M, auto Field>
constexpr std::optional<double> metric_field_value(const M& m) {
  return m.*Field;
}

/// A row without a signal (t_end, chattering).
template <class M>
constexpr BasicMetricDef<M> metric_row(std::string_view name, MetricKind kind,
                                       std::string_view json, std::string_view equation,
                                       std::string_view unit,
                                       std::optional<double> (*get)(const M&)) {
  BasicMetricDef<M> d;
  d.name = name;
  d.kind = kind;
  d.json = json;
  d.equation = equation;
  d.unit = unit;
  d.get = get;
  return d;
}

/// A row of FXSMC_METRIC_ROWS: its field Field of M and its signal.
template <class M, MetricKind K, auto Field>
constexpr BasicMetricDef<M> metric_entry(std::string_view name, std::string_view json,
                                         std::string_view equation, std::string_view unit,
                                         std::string_view label, std::string_view text,
                                         int table2_row, int section5_row, int section5_bullet,
                                         double (*signal)(const Signals&)) {
  static_assert(K == MetricKind::kIntegral || K == MetricKind::kConvergence);
  BasicMetricDef<M> d = metric_row<M>(name, K, json, equation, unit, &metric_field_value<M, Field>);
  d.label = label;
  d.text = text;
  d.table2_row = table2_row;
  d.section5_row = section5_row;
  d.section5_bullet = section5_bullet;
  d.signal = signal;
  if constexpr (K == MetricKind::kIntegral) {
    d.integral = Field;
  } else {
    d.convergence = Field;
  }
  return d;
}

/// Expands a row of a row list where M names the value struct (FXSMC_METRIC_TABLE).
#define FXSMC_METRIC_ENTRY(name, kind, json, equation, unit, label, text, table2_row,      \
                           section5_row, section5_bullet, signal)                          \
  ::fxsmc::metric_entry<M, ::fxsmc::MetricKind::kind, &M::name>(                           \
      #name, json, equation, unit, label, text, table2_row, section5_row, section5_bullet, \
      [](const ::fxsmc::Signals& s) -> double { return signal; }),

/// The table of M: t_end, `rows`, then the chattering indexes.
template <class M, std::size_t N>
constexpr std::array<BasicMetricDef<M>, N + 5> metric_table(
    const std::array<BasicMetricDef<M>, N>& rows) {
  using V = std::optional<double>;
  std::array<BasicMetricDef<M>, N + 5> t{};
  t[0] = metric_row<M>("t_end", MetricKind::kTime, "t_final", "t_f: the last logged sample", "s",
                       [](const M& m) -> V { return m.t_final; });
  for (std::size_t i = 0; i < N; ++i) t[1 + i] = rows[i];
  t[N + 1] = metric_row<M>("tv_u", MetricKind::kChattering, "chattering/u/tv_per_s",
                           "total variation of u per second", "N m/s",
                           [](const M& m) -> V { return m.chatter_u.tv_per_s; });
  t[N + 2] = metric_row<M>("hf_u", MetricKind::kChattering, "chattering/u/hf_share",
                           "share of the power of u above hf_cutoff_hz", "1",
                           [](const M& m) -> V { return m.chatter_u.hf_share; });
  t[N + 3] = metric_row<M>("tv_dhat", MetricKind::kChattering, "chattering/dhat/tv_per_s",
                           "total variation of d̂ per second", "rad/s^3",
                           [](const M& m) -> V { return m.chatter_dhat.tv_per_s; });
  t[N + 4] = metric_row<M>("hf_dhat", MetricKind::kChattering, "chattering/dhat/hf_share",
                           "share of the power of d̂ above hf_cutoff_hz", "1",
                           [](const M& m) -> V { return m.chatter_dhat.hf_share; });
  return t;
}

/// The table of the value struct VALUES (declared with ROWS(FXSMC_METRIC_FIELD)) over ROWS.
#define FXSMC_METRIC_TABLE(VALUES, ROWS)                                          \
  ::fxsmc::metric_table<VALUES>([] {                                              \
    using M = VALUES;                                                             \
    return std::to_array<::fxsmc::BasicMetricDef<M>>({ROWS(FXSMC_METRIC_ENTRY)}); \
  }())

inline constexpr auto kMetricTable = FXSMC_METRIC_TABLE(Metrics, FXSMC_METRIC_ROWS);

/// The table of a value struct; specialise it for a struct that extends Metrics (a test).
template <class M>
struct MetricTableOf;
template <>
struct MetricTableOf<Metrics> {
  static constexpr const auto& rows = kMetricTable;
};
template <class M>
concept MetricValues = requires {
  MetricTableOf<M>::rows;
};

/// The rows of kind K of M's table, in table order (the accumulator's integrals, trackers).
template <class M, MetricKind K>
constexpr std::size_t metric_count() {
  std::size_t n = 0;
  for (const auto& d : MetricTableOf<M>::rows) {
    if (d.kind == K) ++n;
  }
  return n;
}
template <class M, MetricKind K>
constexpr std::array<BasicMetricDef<M>, metric_count<M, K>()> metric_rows_of_kind() {
  std::array<BasicMetricDef<M>, metric_count<M, K>()> out{};
  std::size_t n = 0;
  for (const auto& d : MetricTableOf<M>::rows) {
    if (d.kind == K) out[n++] = d;
  }
  return out;
}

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

/// The entries named `names`, in that order (a summary's choice of indexes); a name that is not
/// in the table does not compile.
template <std::size_t N>
[[nodiscard]] consteval std::array<const MetricDef*, N> metrics_named(
    const std::string_view (&names)[N]) {
  std::array<const MetricDef*, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    out[i] = find_metric(names[i]);
    if (out[i] == nullptr) throw "metrics_named: not a name of kMetricTable";
  }
  return out;
}

}  // namespace fxsmc
