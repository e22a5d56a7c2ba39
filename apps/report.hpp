// report.md and docs/reproduction.md from a `fxsmc reproduce` output folder. Every number is
// read from DIR/table2.json and DIR/{ffsmc,ftsmc,ofsmc}/metrics.json, or averaged from their
// timeseries.csv (rounded for display); the paper's numbers (include/fxsmc/io/paper.hpp) appear
// only in columns labelled as the paper's and in the verdicts' comparisons.
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fxsmc::cli {

/// Bad input to the report (missing/invalid JSON, malformed markers): exit code 2.
struct ReportInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The verdict rule of the report's "verdict" columns (Table 2 and the Section 5 convergence
/// times): ours agrees with the paper's number when |ours - paper| <= kAgreeTolerance * |paper|;
/// a convergence time we never reach ("never") differs.
inline constexpr double kAgreeTolerance = 0.25;

/// The numbers of one reproduce folder that the verdicts are computed from (methods in the
/// order ffsmc, ftsmc, ofsmc).
struct ReportNumbers {
  /// Per row (a MetricDef::name of metrics/metric_table.hpp: the Table 2 indexes and the
  /// Section 5 convergence times): ours (empty: a time never reached) and the paper's.
  std::map<std::string, std::array<std::optional<double>, 3>> ours;
  std::map<std::string, std::array<double, 3>> paper;
  double t_final{0.0};  ///< table2.json "t_final"
  /// table2.json "by_t_final": t_f -> Table 2 index (MetricDef::name) -> ours.
  std::map<double, std::map<std::string, std::array<double, 3>>> by_t_final;
  /// Means over the second half of a run (t >= (t0 + t_f) / 2, past the transients) of
  /// DIR/METHOD/timeseries.csv.
  struct Means {
    double xtilde2{0.0}, d{0.0}, dhat{0.0};
  };
  std::array<std::optional<Means>, 3> second_half;  ///< empty: no timeseries.csv
  std::array<double, 3> dhat_hf_share{};            ///< metrics.json "chattering/dhat/hf_share"
  double hf_cutoff_hz{0.0};                         ///< metrics.json "run/hf_cutoff_hz"
};

/// Why a known difference arises, in one line computed from the report's numbers: the one
/// place for that text (docs/reproduction.md explains each at length). `metric` is a
/// MetricDef::name, `methods` the methods it applies to ("ffsmc,ftsmc", or "*" for all three);
/// `why` writes the line for the differing methods `group` (indexes 0-2) of that row.
struct KnownDifference {
  const char* metric;
  const char* methods;
  std::string (*why)(const ReportNumbers& n, const std::string& metric,
                     const std::vector<std::size_t>& group);
};

/// Every known difference (the first entry matching a metric and method is used).
[[nodiscard]] const std::vector<KnownDifference>& known_differences();

/// The verdict cell of row `metric`: "agrees" when every method agrees by the rule above, else
/// which methods agree and which differ, with the known difference's line for them (or "no
/// known explanation").
[[nodiscard]] std::string verdict_cell(const ReportNumbers& n, const std::string& metric);

/// Named generated blocks: settings, table2, convergence, bounds, chattering, figures.
using ReportBlocks = std::map<std::string, std::string>;

/// Builds the blocks for the reproduce output `dir`. Figures are embedded as
/// `<fig_rel>/figN.png` when `fig_abs`/figN.png exists (SVG linked when `link_svg` and it exists).
/// Throws ReportInputError naming the file on missing/unreadable input.
ReportBlocks report_blocks(const std::string& dir, const std::string& fig_abs,
                           const std::string& fig_rel, bool link_svg);

/// The whole report.md: headings around every block, each between its markers.
std::string full_report(const std::string& dir, const ReportBlocks& blocks);

/// Replaces the content between `<!-- BEGIN GENERATED: NAME -->` and `<!-- END GENERATED: NAME -->`
/// for every NAME in `blocks`, leaving all other text as it is. Throws ReportInputError (naming
/// `file` and the line) on an unknown NAME, a BEGIN without END, or a nested/mismatched marker.
std::string update_generated(const std::string& text, const ReportBlocks& blocks,
                             const std::string& file);

/// Writes DIR/report.md (figures from DIR/figures). Returns the path.
std::string write_report(const std::string& dir);

}  // namespace fxsmc::cli
