// report.md's verdict columns (apps/cmd_report.cpp: computed by the stated rule, the "why" from
// one table), docs/reproduction.md generated from the same code, and scripts/check_docs.py (the
// docs check: runs `$ fxsmc ...` lines of the docs and compares their output).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "support/process.hpp"

namespace fs = std::filesystem;
using fxsmc::test::run_cli;
using fxsmc::test::shell;
using fxsmc::test::slurp;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("fxsmc_reportdocs_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// The row of a markdown table whose first cell is `label` (empty if none).
std::string row(const std::string& text, const std::string& label) {
  const std::size_t at = text.find("\n| " + label + " |");
  if (at == std::string::npos) return "";
  return text.substr(at + 1, text.find('\n', at + 1) - at - 1);
}

/// The text between BEGIN and END GENERATED: name.
std::string block(const std::string& text, const std::string& name) {
  const std::string b = "<!-- BEGIN GENERATED: " + name + " -->";
  const std::size_t s = text.find(b);
  const std::size_t e = text.find("<!-- END GENERATED: " + name + " -->");
  if (s == std::string::npos || e == std::string::npos) return "";
  return text.substr(s + b.size(), e - s - b.size());
}

/// One reproduce run (no figures) shared by the report tests of this process.
const fs::path& reproduced() {
  static const fs::path dir = [] {
    const fs::path d = temp_dir("reproduce") / "paper";
    const auto r = run_cli({FXSMC_CLI, "reproduce", "--out", d.string(), "--no-figures"});
    EXPECT_TRUE(r.exited && r.code == 0) << r.describe();
    return d;
  }();
  return dir;
}

}  // namespace

TEST(ReportVerdict, Table2AndConvergenceCarryAVerdictByTheStatedRule) {
  const fs::path d = reproduced();
  const auto r = run_cli({FXSMC_CLI, "report", d.string()});
  ASSERT_TRUE(r.exited && r.code == 0) << r.describe();
  const std::string rep = slurp((d / "report.md").string());
  EXPECT_NE(rep.find("verdict: *agrees* when |ours − paper| <= 25 % of the paper's number"),
            std::string::npos);
  // x̂1 -> x1: 0.089 / 0.1 and 0.172 / 0.2 are within 25 %, OFSMC's 0.092 against 0.4 is not.
  EXPECT_NE(
      row(rep, "x̂1 → x1 (x̃1)")
          .find("| FFSMC, FTSMC agree; OFSMC differs: our OFSMC reading (interpretation.md#11)"),
      std::string::npos)
      << row(rep, "x̂1 → x1 (x̃1)");
  EXPECT_NE(row(rep, "x̂2 → x2 (x̃2)").find("| FFSMC, FTSMC, OFSMC differ: x̃2 is a stable filter"),
            std::string::npos)
      << row(rep, "x̂2 → x2 (x̃2)");
  // e2 settles 70 % later than the paper's figure reading: no explanation is claimed.
  EXPECT_NE(row(rep, "e2 → 0 (x̂2 → x2 → x2d)").find("differ: no known explanation"),
            std::string::npos)
      << row(rep, "e2 → 0 (x̂2 → x2 → x2d)");
  EXPECT_NE(row(rep, "IAE e1 (eq. 29)").find("FFSMC, FTSMC differ: ours/paper = "),
            std::string::npos)
      << row(rep, "IAE e1 (eq. 29)");
  EXPECT_NE(row(rep, "IAE e1 (eq. 29)").find("; OFSMC differs: our OFSMC is a reading"),
            std::string::npos);
  // No verdict states a fixed factor or value any more (issue 27): they are computed.
  for (const char* fixed : {"≈0.26×", "≈0.15×", "≈ −d/2", "converges faster"}) {
    EXPECT_EQ(rep.find(fixed), std::string::npos) << fixed;
  }
}

namespace {

/// printf's %.3g: the verdicts' rounding (3 significant digits).
std::string g3(double v) {
  std::array<char, 32> b{};
  std::snprintf(b.data(), b.size(), "%.3g", v);
  return b.data();
}

/// ours / paper of `metric` for `method` in a reproduce folder's table2.json.
double ratio(const nlohmann::json& t2, const std::string& metric, const std::string& method) {
  return t2[method][metric].get<double>() / t2["paper_as_printed"][method][metric].get<double>();
}

/// The transient rows' verdict must quote ours/paper of this row and the range over every row
/// it covers (IAE_e1, IAE_xtilde1 of FFSMC/FTSMC, IAE_e2 of all three), computed here from
/// table2.json; returns the range's largest / smallest.
double expect_transient_verdict(const fs::path& dir, const std::string& rep) {
  std::ifstream in(dir / "table2.json");
  const nlohmann::json t2 = nlohmann::json::parse(in);
  double lo = 1e300, hi = 0.0;
  for (const auto& [metric, methods] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"IAE_e1", {"ffsmc", "ftsmc"}},
           {"IAE_e2", {"ffsmc", "ftsmc", "ofsmc"}},
           {"IAE_xtilde1", {"ffsmc", "ftsmc"}}}) {
    for (const std::string& m : methods) {
      lo = std::min(lo, ratio(t2, metric, m));
      hi = std::max(hi, ratio(t2, metric, m));
    }
  }
  const std::string e2 = row(rep, "IAE e2");
  EXPECT_NE(e2.find("ours/paper = " + g3(ratio(t2, "IAE_e2", "ffsmc")) + " (FFSMC), " +
                    g3(ratio(t2, "IAE_e2", "ftsmc")) + " (FTSMC), " +
                    g3(ratio(t2, "IAE_e2", "ofsmc")) + " (OFSMC) on this row and " + g3(lo) + "-" +
                    g3(hi) + " on all the rows this line covers"),
            std::string::npos)
      << e2;
  EXPECT_NE(e2.find("largest / smallest = " + g3(hi / lo)), std::string::npos) << e2;
  return hi / lo;
}

}  // namespace

// The transient rows' factor is the one this run computed: ours / paper from table2.json.
TEST(ReportVerdict, TransientFactorIsTheRatioOfTheReportedNumbers) {
  const fs::path d = reproduced();
  const auto r = run_cli({FXSMC_CLI, "report", d.string()});
  ASSERT_TRUE(r.exited && r.code == 0) << r.describe();
  const std::string rep = slurp((d / "report.md").string());
  EXPECT_LE(expect_transient_verdict(d, rep), 1.25);
  EXPECT_NE(row(rep, "IAE e2").find(": one factor ("), std::string::npos) << row(rep, "IAE e2");
  std::ifstream in(d / "table2.json");
  const nlohmann::json t2 = nlohmann::json::parse(in);
  EXPECT_NE(row(rep, "IAE e1 (eq. 29)")
                .find("FFSMC, FTSMC differ: ours/paper = " + g3(ratio(t2, "IAE_e1", "ffsmc")) +
                      " (FFSMC), " + g3(ratio(t2, "IAE_e1", "ftsmc")) + " (FTSMC) on this row"),
            std::string::npos)
      << row(rep, "IAE e1 (eq. 29)");
}

TEST(ReportVerdict, VerdictFollowsTheNumbersNotAFixedText) {
  // The same folder with FFSMC's IAE_e1 set to the paper's 0.555 * 1.2 (within 25 %) and its
  // x̂1 -> x1 time to 0.2 (twice the paper's 0.1): the two verdicts flip.
  const fs::path src = reproduced();
  const fs::path d = temp_dir("edited") / "paper";
  fs::copy(src, d, fs::copy_options::recursive);
  {
    std::ifstream in(d / "table2.json");
    nlohmann::json j = nlohmann::json::parse(in);
    j["ffsmc"]["IAE_e1"] = 0.555 * 1.2;
    std::ofstream(d / "table2.json") << j.dump(2);
  }
  {
    std::ifstream in(d / "ffsmc" / "metrics.json");
    nlohmann::json j = nlohmann::json::parse(in);
    j["convergence"]["xhat1_to_x1"] = 0.2;
    std::ofstream(d / "ffsmc" / "metrics.json") << j.dump(2);
  }
  const auto r = run_cli({FXSMC_CLI, "report", d.string()});
  ASSERT_TRUE(r.exited && r.code == 0) << r.describe();
  const std::string rep = slurp((d / "report.md").string());
  EXPECT_NE(row(rep, "IAE e1 (eq. 29)").find("| FFSMC agrees; FTSMC differs:"), std::string::npos)
      << row(rep, "IAE e1 (eq. 29)");
  EXPECT_NE(row(rep, "x̂1 → x1 (x̃1)").find("| FTSMC agrees; FFSMC differs: no known explanation"),
            std::string::npos)
      << row(rep, "x̂1 → x1 (x̃1)");
  // FFSMC's IAE_e1 ratio is now 1.2: the transient rows are no longer one factor.
  EXPECT_GT(expect_transient_verdict(d, rep), 1.25);
  EXPECT_NE(row(rep, "IAE e2").find(": not one factor ("), std::string::npos) << row(rep, "IAE e2");
}

TEST(ReportVerdict, ReproductionMdTablesComeFromTheSameCode) {
  // docs/reproduction.md's generated Table 2 and convergence blocks are what `fxsmc report
  // --update` writes now (regenerate with `make docs`).
  const fs::path d = temp_dir("update");
  fs::copy_file(FXSMC_SOURCE_DIR "/docs/reproduction.md", d / "reproduction.md");
  const auto r = run_cli(
      {FXSMC_CLI, "report", reproduced().string(), "--update", (d / "reproduction.md").string()});
  ASSERT_TRUE(r.exited && r.code == 0) << r.describe();
  const std::string now = slurp((d / "reproduction.md").string());
  const std::string doc = slurp(FXSMC_SOURCE_DIR "/docs/reproduction.md");
  for (const char* name : {"table2", "convergence"}) {
    ASSERT_FALSE(block(doc, name).empty()) << name;
    // The source folder's name differs (results/paper there): compare from the table on.
    const std::string a = block(doc, name), b = block(now, name);
    EXPECT_EQ(a.substr(a.find("\n|")), b.substr(b.find("\n|"))) << name << " is stale";
    EXPECT_NE(a.find(" verdict |"), std::string::npos) << name;
  }
}

namespace {

int check_docs(const fs::path& md, const std::string& extra, const fs::path& log) {
  return shell("/usr/bin/python3 " FXSMC_SOURCE_DIR "/scripts/check_docs.py --fxsmc " FXSMC_CLI
               " " +
               extra + " " + md.string() + " > " + log.string() + " 2>&1");
}

}  // namespace

TEST(DocsCheck, FailsWithADiffOnStaleOutputAndUpdateRewritesIt) {
  const fs::path d = temp_dir("check");
  const fs::path md = d / "doc.md";
  std::ofstream(md) << "Text.\n\n```\n$ fxsmc validate configs/paper/nope.toml\nstale line\n"
                       "```\n\n<!-- not-run: an example that is not run -->\n```\n$ fxsmc "
                       "simulate x.toml --out out/x\n```\n\n```\n$ fxsmc simulate "
                       "configs/paper/ffsmc.toml --out out/f   # not-run: one command skipped\n"
                       "```\n";
  const fs::path log = d / "log.txt";
  EXPECT_EQ(check_docs(md, "", log), 1);
  std::string out = slurp(log.string());
  EXPECT_NE(out.find("-stale line"), std::string::npos) << out;
  EXPECT_NE(out.find("+fxsmc: error: "), std::string::npos) << out;
  EXPECT_NE(out.find("+(exit 2)"), std::string::npos) << out;
  EXPECT_NE(out.find("ran 1 block(s) (1 command(s)), skipped 2:"), std::string::npos) << out;
  EXPECT_NE(out.find("an example that is not run"), std::string::npos) << out;
  EXPECT_NE(out.find("(one command): one command skipped"), std::string::npos) << out;

  EXPECT_EQ(check_docs(md, "--update", log), 0) << slurp(log.string());
  const std::string text = slurp(md.string());
  EXPECT_EQ(text.find("stale line"), std::string::npos) << text;
  EXPECT_NE(text.find("configs/paper/nope.toml\nfxsmc: error: "), std::string::npos) << text;
  EXPECT_EQ(check_docs(md, "", log), 0) << slurp(log.string());
}

TEST(DocsCheck, OutFoldersAreTemporaryAndEllipsisMatchesAnyLines) {
  const fs::path d = temp_dir("out");
  const fs::path md = d / "doc.md";
  std::ofstream(md)
      << "```\n$ build/bin/fxsmc simulate configs/paper/ffsmc.toml --out "
         "out/docs_check_probe\n...\n  wrote out/docs_check_probe/timeseries.csv, "
         "...\n$ fxsmc simulate configs/paper/ffsmc.toml --out out/docs_check_probe2\n"
         "ffsmc ... h = 0.001 s: ok\n...\n```\n";
  const fs::path log = d / "log.txt";
  EXPECT_EQ(check_docs(md, "", log), 0) << slurp(log.string());
  // Nothing was written into the repository's out/.
  EXPECT_FALSE(fs::exists(FXSMC_SOURCE_DIR "/out/docs_check_probe"));
  EXPECT_FALSE(fs::exists(FXSMC_SOURCE_DIR "/out/docs_check_probe2"));
}
