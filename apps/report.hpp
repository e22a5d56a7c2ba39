// report.md and docs/reproduction.md from a `fxsmc reproduce` output folder. Every number is
// read from DIR/table2.json and DIR/{ffsmc,ftsmc,ofsmc}/metrics.json (rounded for display); the
// paper's numbers (include/fxsmc/io/paper.hpp) appear only in columns labelled as the paper's.
#pragma once

#include <map>
#include <stdexcept>
#include <string>

namespace fxsmc::cli {

/// Bad input to the report (missing/invalid JSON, malformed markers): exit code 2.
struct ReportInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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
