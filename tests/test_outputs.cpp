// Issue 3 outputs: figures (scripts/fxsmc_plot.py through `fxsmc plot`), report.md and its
// generated blocks, timeseries.mat. Every run is short (t_f = 1.5 s) to keep the suite fast.
#include <gtest/gtest.h>
#include <matio.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "fxsmc/io/json.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/io/paper.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/sim/closed_loop.hpp"
#include "fxsmc/study/run.hpp"
#include "support/compare.hpp"

namespace fxsmc {
namespace {

using namespace test;  // tests/support: kCli, kSrc, fs, the process and compare helpers
using nlohmann::json;

const std::array<const char*, 3> kMethods = {"ffsmc", "ftsmc", "ofsmc"};

fs::path temp_dir(const std::string& name) { return test::fresh_temp("out", name); }

/// A short reproduce run (no figures unless asked), in its own folder.
fs::path short_reproduce(const std::string& name, const std::string& extra = "--no-figures") {
  const fs::path out = temp_dir(name);
  const int rc = shell("cd " + kSrc + " && " + kCli + " reproduce --tf 1.5 --at 1 --out " +
                       out.string() + " " + extra + " > " + out.string() + ".log 2>&1");
  EXPECT_EQ(rc, 0) << slurp(out.string() + ".log");
  return out;
}

struct PngSize {
  std::uint32_t w{0}, h{0};
};
/// Width and height from the PNG signature + IHDR chunk (bytes 16-23, big endian).
PngSize png_size(const fs::path& p) {
  const std::string b = slurp(p.string());
  if (b.size() < 24 || b.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || b.compare(12, 4, "IHDR") != 0)
    return {};
  const auto be = [&](std::size_t i) {
    return (static_cast<std::uint32_t>(static_cast<unsigned char>(b[i])) << 24) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(b[i + 1])) << 16) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(b[i + 2])) << 8) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(b[i + 3]));
  };
  return {be(16), be(20)};
}

/// The sizes the script documents: 12 in wide, 1.5 + 3.25 rows in high, at the given dpi.
void expect_figures(const fs::path& dir, int dpi, bool svg,
                    const std::vector<std::string>& only = {"fig3", "fig4", "fig5", "fig6", "fig7",
                                                            "fig8", "fig9"}) {
  const std::map<std::string, int> all = {{"fig3", 1}, {"fig4", 1}, {"fig5", 2}, {"fig6", 2},
                                          {"fig7", 1}, {"fig8", 1}, {"fig9", 1}};
  for (const std::string& name : only) {
    const int r = all.at(name);
    const fs::path png = dir / (name + ".png");
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_GT(fs::file_size(png), 5000u) << png;  // a drawn figure, not an empty canvas
    const PngSize s = png_size(png);
    EXPECT_EQ(s.w, static_cast<std::uint32_t>(12 * dpi)) << png;
    EXPECT_EQ(s.h, static_cast<std::uint32_t>((1.5 + 3.25 * r) * dpi)) << png;
    if (svg) {
      const fs::path sv = dir / (name + ".svg");
      ASSERT_TRUE(fs::exists(sv)) << sv;
      const std::string text = slurp(sv.string());
      EXPECT_NE(text.find("<svg"), std::string::npos) << sv;
      EXPECT_NE(text.find("<path"), std::string::npos) << sv;
      EXPECT_GT(text.size(), 10000u) << sv;
    }
  }
}

bool have_matplotlib() {
  return shell("/usr/bin/python3 -c 'import matplotlib, numpy' > /dev/null 2>&1") == 0;
}

// ---------------------------------------------------------------- figures

TEST(Figures, ReproduceDrawsFig3To9AsPngAndSvg) {
  if (!have_matplotlib())
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib (make deps installs it)";
  const fs::path out = short_reproduce("fig", "");
  expect_figures(out / "figures", 100, true);
  const std::string report = slurp((out / "report.md").string());
  EXPECT_NE(report.find("![Fig. 9: control signal u](figures/fig9.png)"), std::string::npos);
  EXPECT_NE(report.find("[SVG](figures/fig9.svg)"), std::string::npos);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

TEST(Figures, PlotWorksForOneRunAndForAComparisonOfFolders) {
  if (!have_matplotlib())
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib (make deps installs it)";
  const fs::path a = temp_dir("plot_a"), b = temp_dir("plot_b"), cmp = temp_dir("plot_cmp");
  const std::string cfg = kSrc + "/configs/paper/ffsmc.toml --set simulation.t_final=1.5";
  ASSERT_EQ(shell(kCli + " simulate " + cfg + " --out " + a.string() + " > /dev/null"), 0);
  ASSERT_EQ(shell(kCli + " simulate " + cfg + " --set gains.a='[9, 9, 30, 10]' --out " +
                  b.string() + " > /dev/null"),
            0);
  // one run folder -> its figures/ sub-folder; PNG only at a lower resolution, a subset
  ASSERT_EQ(
      shell(kCli + " plot " + a.string() + " --formats png --dpi 40 --only fig6,fig9 > /dev/null"),
      0);
  expect_figures(a / "figures", 40, false, {"fig6", "fig9"});
  EXPECT_FALSE(fs::exists(a / "figures" / "fig9.svg"));
  EXPECT_FALSE(fs::exists(a / "figures" / "fig3.png"));
  // two folders compared: --out is required, and both runs are in the legend (SVG text)
  EXPECT_EQ(shell(kCli + " plot " + a.string() + " " + b.string() + " > /dev/null 2>&1"), 2);
  ASSERT_EQ(shell(kCli + " plot " + a.string() + " " + b.string() + " --out " + cmp.string() +
                  " --dpi 40 --only fig3,fig5 > " + cmp.string() + ".log"),
            0);
  expect_figures(cmp, 40, true, {"fig3", "fig5"});
  const std::string log = slurp(cmp.string() + ".log");
  EXPECT_NE(log.find("for 2 run(s)"), std::string::npos) << log;
  for (const fs::path& p : {a, b, cmp}) fs::remove_all(p);
  fs::remove(cmp.string() + ".log");
}

// Issue 30: the configuration's units (plant.position_unit, plant.input_unit) label the figures;
// without them the built-in plant's rad and N m.
TEST(Figures, AxisLabelsUseTheConfigurationsUnits) {
  if (!have_matplotlib())
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib (make deps installs it)";
  const fs::path a = temp_dir("plot_units");
  ASSERT_EQ(shell(kCli + " simulate " + kSrc +
                  "/configs/paper/ffsmc.toml --set simulation.t_final=0.5 --set "
                  "plant.position_unit=m --set plant.input_unit=N --out " +
                  a.string() + " > /dev/null"),
            0);
  ASSERT_EQ(shell(kCli + " plot " + a.string() + " --formats svg --only fig3,fig9 > /dev/null"), 0);
  const std::string fig9 = slurp((a / "figures" / "fig9.svg").string());
  const std::string fig3 = slurp((a / "figures" / "fig3.svg").string());
  EXPECT_NE(fig9.find("u [N]"), std::string::npos);
  EXPECT_EQ(fig9.find("N m"), std::string::npos);
  EXPECT_NE(fig3.find("[m]"), std::string::npos);
  EXPECT_EQ(fig3.find("[rad"), std::string::npos);
  fs::remove_all(a);
}

TEST(Figures, FolderOfRunFoldersIsFoundOneAndTwoLevelsDown) {
  if (!have_matplotlib())
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib (make deps installs it)";
  // multi-joint layout: DIR/joint1, DIR/joint2 (each a single-run folder), and DIR/x/joint1
  const fs::path d = temp_dir("nested");
  const std::string cfg = kSrc + "/configs/paper/ofsmc.toml --set simulation.t_final=1.5";
  for (const char* sub : {"joint1", "joint2"}) {
    ASSERT_EQ(shell(kCli + " simulate " + cfg + " --out " + (d / sub).string() + " > /dev/null"),
              0);
  }
  ASSERT_EQ(shell(kCli + " plot " + d.string() + " --formats png --dpi 20 --only fig9 > " +
                  d.string() + ".log"),
            0);
  EXPECT_NE(slurp(d.string() + ".log").find("for 2 run(s): joint1, joint2"), std::string::npos)
      << slurp(d.string() + ".log");
  const fs::path deep = temp_dir("deep");
  fs::create_directories(deep);
  fs::rename(d, deep / "x");
  ASSERT_EQ(shell(kCli + " plot " + deep.string() + " --formats png --dpi 20 --only fig9 > " +
                  d.string() + ".log"),
            0);
  EXPECT_NE(slurp(d.string() + ".log").find("x/joint1, x/joint2"), std::string::npos)
      << slurp(d.string() + ".log");
  // a folder without runs is bad input
  const fs::path empty = temp_dir("empty");
  fs::create_directories(empty);
  EXPECT_EQ(shell(kCli + " plot " + empty.string() + " > /dev/null 2>&1"), 2);
  for (const fs::path& p : {deep, empty}) fs::remove_all(p);
  fs::remove(d.string() + ".log");
}

TEST(Figures, MissingPythonLeavesDataAndSaysHowToGetFigures) {
  const fs::path out = temp_dir("nopy");
  ASSERT_EQ(shell("cd " + kSrc + " && FXSMC_PYTHON=/nonexistent/python3 " + kCli +
                  " reproduce --tf 1.5 --out " + out.string() + " > " + out.string() + ".log 2>&1"),
            0);  // reproduce still succeeds
  const std::string log = slurp(out.string() + ".log");
  EXPECT_NE(log.find("figures not drawn"), std::string::npos) << log;
  EXPECT_NE(log.find("python3-matplotlib"), std::string::npos) << log;
  EXPECT_NE(log.find("fxsmc plot " + out.string()), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(out / "table2.json"));
  EXPECT_TRUE(fs::exists(out / "ffsmc" / "timeseries.mat"));
  EXPECT_FALSE(fs::exists(out / "figures" / "fig3.png"));
  const std::string report = slurp((out / "report.md").string());
  EXPECT_NE(report.find("figures were not drawn"), std::string::npos);
  // `fxsmc plot` itself fails clearly
  EXPECT_EQ(shell("FXSMC_PYTHON=/nonexistent/python3 " + kCli + " plot " + out.string() + " 2> " +
                  out.string() + ".err"),
            1);
  EXPECT_NE(slurp(out.string() + ".err").find("install matplotlib"), std::string::npos);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
  fs::remove(out.string() + ".err");
}

TEST(Figures, ScriptsStartWithoutAShellFromFxsmcPythonOrPath) {
  // A stand-in interpreter that records its argument vector, one argument a line.
  const fs::path bin = temp_dir("fakepy");
  const fs::path dir = bin / "run dir \"q\" $HOME;x";  // would break a shell command line
  fs::create_directories(dir);
  const fs::path argv_file = bin / "argv.txt";
  for (const char* name : {"mypython", "python3"}) {
    std::ofstream f(bin / name);
    f << "#!/bin/sh\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done > '" << argv_file.string()
      << "'\n";
    f.close();
    fs::permissions(bin / name, fs::perms::owner_all);
  }
  const std::string path_env = "PATH='" + bin.string() + "':\"$PATH\" ";
  const auto args = [&] { return slurp(argv_file.string()); };
  // FXSMC_PYTHON as a bare name is looked up on PATH
  ASSERT_EQ(shell(path_env + "FXSMC_PYTHON=mypython " + kCli + " plot '" + dir.string() +
                  "' --dpi 50 > /dev/null"),
            0);
  std::string a = args();
  EXPECT_NE(a.find("fxsmc_plot.py\n--dpi\n50\n--formats\npng,svg\n--\n" + dir.string() + "\n"),
            std::string::npos)
      << a;
  fs::remove(argv_file);
  // FXSMC_PYTHON as a path
  ASSERT_EQ(shell("FXSMC_PYTHON='" + (bin / "python3").string() + "' " + kCli + " plot '" +
                  dir.string() + "' --only fig9 > /dev/null"),
            0);
  a = args();
  EXPECT_NE(a.find("--only\nfig9\n--\n" + dir.string() + "\n"), std::string::npos) << a;
  // an interpreter that does not exist is a clear error naming it
  EXPECT_EQ(shell("FXSMC_PYTHON=no-such-python-fxsmc " + kCli + " plot '" + dir.string() +
                  "' 2> '" + (bin / "err").string() + "'"),
            1);
  EXPECT_NE(slurp((bin / "err").string()).find("no-such-python-fxsmc is not an executable Python"),
            std::string::npos)
      << slurp((bin / "err").string());
  fs::remove_all(bin);
}

TEST(MetricTable, MetricsJsonHoldsEveryDeclaredIndexAndNothingElse) {
  const RunConfig cfg = load_config(kSrc + "/configs/paper/ofsmc.toml", {"simulation.t_final=0.3"});
  const Metrics m = run(cfg).metrics;
  ASSERT_FALSE(m.conv_Z.has_value());  // a null key is checked too (Z is not settled at 0.3 s)
  const json j = metrics_json(m);
  std::size_t leaves = 0;
  for (const MetricDef& d : kMetricTable) {
    if (d.json.empty()) continue;
    ++leaves;
    std::string path(1, '/');
    path += d.json;
    const json& v = j.at(json::json_pointer(path));
    const std::optional<double> x = d.get(m);
    if (x) {
      EXPECT_EQ(v.get<double>(), *x) << d.name;
    } else {
      EXPECT_TRUE(v.is_null()) << d.name;
    }
  }
  // the leaves of metrics.json besides "partial" are exactly the table's
  std::size_t found = 0;
  const json flat = j.flatten();
  for (const auto& [k, v] : flat.items()) found += k == "/partial" ? 0 : 1;
  EXPECT_EQ(found, leaves);
  // the contract names, in the sweep CSV's order
  std::string names;
  for (const MetricDef& d : kMetricTable) names += std::string(d.name) + ",";
  EXPECT_EQ(
      names,
      "t_end,ISV_u,IAE_e1,IAE_e2,IAE_ehat1,IAE_ehat2,IAE_xtilde1,IAE_xtilde2,IAE_Z,IAE_dtilde,"
      "conv_xtilde1,conv_xtilde2,conv_e1,conv_e2,conv_Z,conv_dtilde,conv_s1,conv_s2,"
      "conv_sigma,conv_xi,tv_u,hf_u,tv_dhat,hf_dhat,");
  // Table 2's rows in the paper's order, each read against the paper's row of the same name
  std::size_t row = 0;
  for (const MetricDef* d : table2_metrics()) {
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->table2_row, static_cast<int>(row));
    const std::string_view key = paper::kTable2Rows.at(row).key;
    EXPECT_TRUE(key == d->name || (d->name == "ISV_u" && key == "ISV_u_printed_row_x1e6")) << key;
    ++row;
  }
  for (const MetricDef* d : section5_metrics()) ASSERT_NE(d, nullptr);
}

// ---------------------------------------------------------------- report

std::vector<std::string> split_row(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  std::getline(ss, c, '|');  // before the first '|'
  while (std::getline(ss, c, '|')) {
    const auto b = c.find_first_not_of(' '), e = c.find_last_not_of(' ');
    cells.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
  }
  if (!cells.empty() && cells.back().empty()) cells.pop_back();
  return cells;
}

/// The table row whose first cell is `label`.
std::vector<std::string> row(const std::string& md, const std::string& label) {
  std::istringstream in(md);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| " + label + " |", 0) == 0) return split_row(line);
  }
  ADD_FAILURE() << "no row " << label;
  return {};
}

double to_d(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  EXPECT_TRUE(end != s.c_str() && *end == '\0') << "not a number: '" << s << "'";
  return v;
}

/// Shown to 5 significant digits: relative difference below 5e-5 (half a unit in the 5th digit).
::testing::AssertionResult shown_as(const std::string& cell, double value) {
  return near(to_d(cell), value, 5.01e-5 * std::abs(value) + 1e-300, Tol::kAbs);
}

json load(const fs::path& p) { return json::parse(slurp(p.string())); }

TEST(Report, NumbersAreTheOnesInTheJsonTheyCameFrom) {
  const fs::path out = short_reproduce("rep");
  const std::string md = slurp((out / "report.md").string());
  const json t2 = load(out / "table2.json");
  std::array<json, 3> m;
  for (std::size_t i = 0; i < 3; ++i) m[i] = load(out / kMethods[i] / "metrics.json");

  const std::vector<std::pair<std::string, std::string>> idx = {
      {"ISV_u (eq. 30)", "ISV_u"}, {"IAE e1 (eq. 29)", "IAE_e1"},
      {"IAE e2", "IAE_e2"},        {"IAE ê1", "IAE_ehat1"},
      {"IAE ê2", "IAE_ehat2"},     {"IAE x̃1", "IAE_xtilde1"},
      {"IAE x̃2", "IAE_xtilde2"},   {"IAE Z", "IAE_Z"}};
  for (const auto& [label, key] : idx) {
    const auto r = row(md, label);
    ASSERT_EQ(r.size(), 11u) << label;  // index, 3 x (ours, paper, ratio), verdict
    for (std::size_t i = 0; i < 3; ++i) {
      const double ours = t2[kMethods[i]][key].get<double>();
      EXPECT_EQ(ours, m[i][key].get<double>());  // table2.json and metrics.json agree
      EXPECT_TRUE(shown_as(r[1 + 3 * i], ours)) << label << " " << kMethods[i];
      const std::string pkey = key == "ISV_u" ? "ISV_u_printed_row_x1e6" : key;
      const double paper = t2["paper_as_printed"][kMethods[i]][pkey].get<double>();
      EXPECT_TRUE(shown_as(r[2 + 3 * i], paper)) << label << " paper " << kMethods[i];
      EXPECT_TRUE(shown_as(r[3 + 3 * i], ours / paper)) << label << " ratio " << kMethods[i];
    }
  }
  // Table 2 at the other t_f (--at 1)
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string upper = i == 0 ? "FFSMC" : i == 1 ? "FTSMC" : "OFSMC";
    const auto r = row(md, "1 | " + upper);  // first cells "1" and the method
    ASSERT_EQ(r.size(), 10u);
    EXPECT_TRUE(shown_as(r[2], t2["by_t_final"]["1"][kMethods[i]]["ISV_u"].get<double>()));
    EXPECT_TRUE(shown_as(r[9], t2["by_t_final"]["1"][kMethods[i]]["IAE_Z"].get<double>()));
  }
  // convergence times: ours, or "never" exactly when metrics.json has null
  const std::vector<std::pair<std::string, std::string>> conv = {{"x̂1 → x1 (x̃1)", "xhat1_to_x1"},
                                                                 {"x̂2 → x2 (x̃2)", "xhat2_to_x2"},
                                                                 {"e1 → 0 (x̂1 → x1 → x1d)", "e1"},
                                                                 {"e2 → 0 (x̂2 → x2 → x2d)", "e2"},
                                                                 {"d̂ → d", "dhat_to_d"}};
  for (const auto& [label, key] : conv) {
    const auto r = row(md, label);
    ASSERT_EQ(r.size(), 8u) << label;  // signal, 3 x (ours, paper), verdict
    for (std::size_t i = 0; i < 3; ++i) {
      const json& v = m[i]["convergence"][key];
      if (v.is_null()) {
        EXPECT_EQ(r[1 + 2 * i], "never") << label;
      } else {
        EXPECT_TRUE(shown_as(r[1 + 2 * i], v.get<double>())) << label << " " << kMethods[i];
      }
    }
  }
  // chattering
  for (std::size_t i = 0; i < 3; ++i) {
    const auto r = row(md, i == 0 ? "FFSMC" : i == 1 ? "FTSMC" : "OFSMC");
    ASSERT_EQ(r.size(), 5u);
    const json& c = m[i]["chattering"];
    EXPECT_TRUE(shown_as(r[1], c["u"]["tv_per_s"].get<double>()));
    EXPECT_TRUE(shown_as(r[2], c["u"]["hf_share"].get<double>()));
    EXPECT_TRUE(shown_as(r[3], c["dhat"]["tv_per_s"].get<double>()));
    EXPECT_TRUE(shown_as(r[4], c["dhat"]["hf_share"].get<double>()));
  }
  // bounds: fixed-time methods show T, FTSMC has none
  const auto rT = row(md, "**T = T1 + T2 (paper's formulas)**");
  ASSERT_EQ(rT.size(), 4u);
  EXPECT_TRUE(shown_as(rT[1], m[0]["bounds"]["T"].get<double>()));
  EXPECT_EQ(rT[2], "— (finite-time)");
  EXPECT_TRUE(shown_as(rT[3], m[2]["bounds"]["T"].get<double>()));
  // settings
  const auto rs = row(md, "step h [s]");
  ASSERT_EQ(rs.size(), 4u);
  EXPECT_TRUE(shown_as(rs[1], m[0]["run"]["step"].get<double>()));
  EXPECT_EQ(row(md, "t_f [s]").at(1), "1.5");
  EXPECT_EQ(row(md, "derivative reading (`simulation.derivatives`)").at(1),
            "`backward-difference`");
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

TEST(Report, UpdateRewritesOnlyTheMarkedBlocks) {
  const fs::path out = short_reproduce("upd");
  const fs::path doc_dir = temp_dir("doc");
  fs::create_directories(doc_dir);
  const fs::path doc = doc_dir / "reproduction.md";
  const std::string prose1 = "# Title\n\nHand-written analysis, kept as is.\n\n";
  const std::string prose2 = "\nMore prose between blocks | with a pipe.\n\n";
  const std::string prose3 = "\nTrailing words.";
  const std::string text =
      prose1 + "<!-- BEGIN GENERATED: table2 -->\nstale table\n<!-- END GENERATED: table2 -->\n" +
      prose2 + "<!-- BEGIN GENERATED: chattering -->\n<!-- END GENERATED: chattering -->\n" +
      prose3;
  { std::ofstream(doc) << text; }
  ASSERT_EQ(shell(kCli + " report " + out.string() + " --update " + doc.string() + " > /dev/null"),
            0);
  const std::string got = slurp(doc.string());
  EXPECT_EQ(got.rfind(prose1, 0), 0u);
  EXPECT_NE(got.find(prose2), std::string::npos);
  EXPECT_EQ(got.substr(got.size() - prose3.size()), prose3);
  EXPECT_EQ(got.find("stale table"), std::string::npos);
  EXPECT_NE(got.find("| IAE e1 (eq. 29) |"), std::string::npos);
  EXPECT_NE(got.find("| OFSMC |"), std::string::npos);  // chattering table
  // running it again changes nothing (idempotent)
  ASSERT_EQ(shell(kCli + " report " + out.string() + " --update " + doc.string() + " > /dev/null"),
            0);
  EXPECT_EQ(slurp(doc.string()), got);
  // an unknown block or an unclosed one is bad input, and the file is left alone
  const std::string bad =
      text + "\n<!-- BEGIN GENERATED: nonsense -->\n<!-- END GENERATED: nonsense -->\n";
  { std::ofstream(doc) << bad; }
  EXPECT_EQ(shell(kCli + " report " + out.string() + " --update " + doc.string() + " 2> " +
                  doc.string() + ".err"),
            2);
  EXPECT_NE(slurp(doc.string() + ".err").find("unknown generated block \"nonsense\""),
            std::string::npos);
  EXPECT_EQ(slurp(doc.string()), bad);
  const std::string unclosed = prose1 + "<!-- BEGIN GENERATED: bounds -->\nx\n";
  { std::ofstream(doc) << unclosed; }
  EXPECT_EQ(shell(kCli + " report " + out.string() + " --update " + doc.string() + " 2> /dev/null"),
            2);
  EXPECT_EQ(slurp(doc.string()), unclosed);
  fs::remove_all(out);
  fs::remove_all(doc_dir);
  fs::remove(out.string() + ".log");
}

TEST(Report, CommittedDocHasEveryGeneratedBlock) {
  const std::string doc = slurp(kSrc + "/docs/reproduction.md");
  for (const char* name :
       {"settings", "table2", "convergence", "bounds", "chattering", "figures"}) {
    EXPECT_NE(doc.find(std::string("<!-- BEGIN GENERATED: ") + name + " -->"), std::string::npos)
        << name;
    EXPECT_NE(doc.find(std::string("<!-- END GENERATED: ") + name + " -->"), std::string::npos)
        << name;
  }
}

// ---------------------------------------------------------------- timeseries.mat

/// CSV -> column name -> values (strtod of the shortest round-trip text the CSV holds).
std::map<std::string, std::vector<double>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) names.push_back(c);
  }
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c;
    for (const auto& n : names) {
      std::getline(ss, c, ',');
      cols[n].push_back(std::strtod(c.c_str(), nullptr));
    }
  }
  return cols;
}

TEST(Mat, ReadsBackThroughMatioWithTheCsvValues) {
  const fs::path out = temp_dir("mat");
  // output.mat from the config key; decimation 3 must give the same samples as the CSV
  ASSERT_EQ(
      shell(kCli + " simulate " + kSrc + "/configs/paper/ofsmc.toml --set simulation.t_final=1.5 " +
            "--set output.mat=true --set output.decimation=3 --out " + out.string() +
            " > /dev/null"),
      0);
  const auto csv = read_csv(out / "timeseries.csv");
  ASSERT_EQ(csv.size(), kSignalColumns.size());
  ASSERT_EQ(csv.at("t").size(), 501u);  // 1500 steps / 3 + 1
  mat_t* mat = Mat_Open((out / "timeseries.mat").string().c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(mat, nullptr);
  EXPECT_EQ(Mat_GetVersion(mat), MAT_FT_MAT5);
  for (const auto& [name, values] : csv) {
    matvar_t* v = Mat_VarRead(mat, name.c_str());
    ASSERT_NE(v, nullptr) << name;
    EXPECT_EQ(v->class_type, MAT_C_DOUBLE) << name;
    ASSERT_EQ(v->rank, 2) << name;
    EXPECT_EQ(v->dims[0], values.size()) << name;
    EXPECT_EQ(v->dims[1], 1u) << name;
    const auto* d = static_cast<const double*>(v->data);
    std::size_t diff = 0;
    for (std::size_t k = 0; k < values.size(); ++k) diff += d[k] != values[k] ? 1 : 0;
    EXPECT_EQ(diff, 0u) << name << ": " << diff << " samples differ from the CSV";
    Mat_VarFree(v);
  }
  EXPECT_EQ(Mat_VarRead(mat, "ORACLE_DIAGNOSTIC"), nullptr);
  Mat_Close(mat);
  fs::remove_all(out);
  // --mat on the command line; without it (and without the key) there is no .mat
  ASSERT_EQ(shell(kCli + " simulate " + kSrc +
                  "/configs/paper/ffsmc.toml --set simulation.t_final=1 --mat --out " +
                  out.string() + " > /dev/null"),
            0);
  EXPECT_TRUE(fs::exists(out / "timeseries.mat"));
  EXPECT_TRUE(load(out / "metrics.json")["run"]["mat"].get<bool>());
  fs::remove_all(out);
  ASSERT_EQ(shell(kCli + " simulate " + kSrc +
                  "/configs/paper/ffsmc.toml --set simulation.t_final=1 --out " + out.string() +
                  " > /dev/null"),
            0);
  EXPECT_FALSE(fs::exists(out / "timeseries.mat"));
  fs::remove_all(out);
  // a non-boolean is rejected with the key, value and rule
  EXPECT_EQ(shell(kCli + " validate " + kSrc + "/configs/paper/ffsmc.toml --set output.mat=1 2> " +
                  out.string() + ".err"),
            2);
  EXPECT_NE(slurp(out.string() + ".err").find("output.mat = 1 must be true or false"),
            std::string::npos)
      << slurp(out.string() + ".err");
  fs::remove(out.string() + ".err");
}

TEST(Mat, ReproduceWritesOneForEveryMethodAndScipyLoadsIt) {
  const fs::path out = short_reproduce("matrep");
  for (const char* m : kMethods) EXPECT_TRUE(fs::exists(out / m / "timeseries.mat")) << m;
  if (shell("/usr/bin/python3 -c 'import scipy.io, numpy' > /dev/null 2>&1") != 0) {
    fs::remove_all(out);
    GTEST_SKIP() << "/usr/bin/python3 has no scipy: the scipy.io.loadmat check is skipped";
  }
  const std::string py =
      "import sys, numpy, scipy.io\n"
      "rc = 0\n"
      "for d in sys.argv[1:]:\n"
      "    m = scipy.io.loadmat(d + '/timeseries.mat')\n"
      "    names = open(d + '/timeseries.csv').readline().strip().split(',')\n"
      "    csv = numpy.loadtxt(d + '/timeseries.csv', delimiter=',', skiprows=1)\n"
      "    bad = [n for i, n in enumerate(names) if n not in m or m[n].shape != (csv.shape[0], 1)\n"
      "           or not numpy.array_equal(m[n][:, 0], csv[:, i])]\n"
      "    if bad or len(names) != " +
      std::to_string(kSignalColumns.size()) +
      " or csv.shape[0] != 1501:\n"
      "        print(d, 'columns differing or missing:', bad, csv.shape)\n"
      "        rc = 1\n"
      "sys.exit(rc)\n";
  const fs::path script = out / "check_mat.py";
  { std::ofstream(script) << py; }
  std::string dirs;
  for (const char* m : kMethods) dirs.append(" ").append((out / m).string());
  EXPECT_EQ(shell("/usr/bin/python3 " + script.string() + dirs), 0);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

}  // namespace
}  // namespace fxsmc
