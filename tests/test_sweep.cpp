// Sweep engine: counter-based randoms, spec parsing, streaming metrics = stored-log metrics,
// thread-count independence, recorded failures, interrupt (SIGTERM, kill -9) and --resume.
#include "fxsmc/study/sweep.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <set>
#include <sstream>
#include <string>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/study/run.hpp"
#include "fxsmc/study/settle.hpp"
#include "support/compare.hpp"

namespace fxsmc {
namespace {

using namespace test;  // tests/support: kCli, kSrc, fs, the process and compare helpers

fs::path temp_dir(const std::string& name) { return test::fresh_temp("sweep", name); }

long count_lines(const std::string& s) {
  return static_cast<long>(std::count(s.begin(), s.end(), '\n'));
}

TEST(Sweep, Splitmix64MatchesTheReferenceSequence) {
  // Vigna's splitmix64.c seeded with 0: the first outputs are the mix of k * 0x9E3779B97F4A7C15.
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64(0x9E3779B97F4A7C15ULL), 0x6E789E6AA1B965F4ULL);
}

TEST(Sweep, UniformDrawsAreInRangeDeterministicAndRoughlyUniform) {
  double mean = 0.0;
  const int n = 20000;
  for (int r = 0; r < n; ++r) {
    const double u = uniform01(42, 1, static_cast<std::uint64_t>(r));
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    EXPECT_EQ(u, uniform01(42, 1, static_cast<std::uint64_t>(r)));
    mean += u / n;
  }
  EXPECT_NEAR(mean, 0.5, 4.0 * std::sqrt(1.0 / 12.0 / n));  // 4 sigma of the sample mean
  EXPECT_NE(uniform01(42, 1, 0), uniform01(42, 2, 0));      // streams differ
  EXPECT_NE(uniform01(42, 1, 0), uniform01(43, 1, 0));      // seeds differ
}

TEST(Sweep, StreamingMetricsEqualTheStoredLogMetrics) {
  RunConfig cfg = load_config(kSrc + "/configs/paper/ffsmc.toml", {"simulation.t_final=2"});
  const RunOutput full = run(cfg);
  const RunSummary s = run_summary(cfg, true);
  const RunSummary lean = run_summary(cfg, false);
  const Metrics& a = full.metrics;
  const Metrics& b = s.metrics;
  EXPECT_EQ(a.ISV_u, b.ISV_u);
  EXPECT_EQ(a.IAE_e1, b.IAE_e1);
  EXPECT_EQ(a.IAE_Z, b.IAE_Z);
  EXPECT_EQ(a.conv_e1, b.conv_e1);
  EXPECT_EQ(a.chatter_u.hf_share, b.chatter_u.hf_share);
  EXPECT_EQ(a.chatter_dhat.hf_share, b.chatter_dhat.hf_share);
  EXPECT_EQ(lean.metrics.ISV_u, a.ISV_u);
  EXPECT_EQ(lean.metrics.chatter_u.tv_per_s, a.chatter_u.tv_per_s);
  EXPECT_EQ(lean.metrics.chatter_dhat.tv_per_s, a.chatter_dhat.tv_per_s);
  EXPECT_TRUE(std::isnan(lean.metrics.chatter_u.hf_share));
  // The surfaces' times against the column-wise convergence_time over the stored log.
  std::vector<double> t, s1, xi;
  for (const Signals& x : full.sim.log) {
    t.push_back(x.t);
    s1.push_back(x.s1);
    xi.push_back(x.xi);
  }
  EXPECT_EQ(convergence_time(t, s1, cfg.metrics.convergence_tol), b.conv_s1);
  EXPECT_EQ(convergence_time(t, xi, cfg.metrics.convergence_tol), b.conv_xi);
  // Trapezoid by hand over the stored log (an independent sum).
  double isv = 0.0;
  for (std::size_t k = 0; k + 1 < full.sim.log.size(); ++k) {
    isv += 0.5 *
           (full.sim.log[k].u * full.sim.log[k].u + full.sim.log[k + 1].u * full.sim.log[k + 1].u);
  }
  EXPECT_NEAR(b.ISV_u, isv * cfg.sim.step, 1e-12 * std::abs(isv * cfg.sim.step));
}

std::vector<std::string> split_cells(const std::string& row) {
  std::vector<std::string> cells;
  std::stringstream ss(row);
  std::string c;
  while (std::getline(ss, c, ',')) cells.push_back(c);
  if (!row.empty() && row.back() == ',') cells.emplace_back();
  return cells;
}

TEST(Sweep, SingleJointColumnsAreTheContract) {
  const SweepSpec s = parse_sweep_spec(
      "base = \"configs/paper/ffsmc.toml\"\n[grid]\nmethod = [\"ffsmc\", \"ftsmc\"]\n", "inline",
      kSrc);
  EXPECT_EQ(sweep_joints(s), 1);
  std::string cols;
  for (const std::string& c : sweep_columns(s)) cols += c + ",";
  EXPECT_EQ(cols,
            "run,method,status,partial,derivatives,t_end,ISV_u,IAE_e1,IAE_e2,IAE_ehat1,IAE_ehat2,"
            "IAE_xtilde1,IAE_xtilde2,IAE_Z,IAE_dtilde,conv_xtilde1,conv_xtilde2,conv_e1,conv_e2,"
            "conv_Z,conv_dtilde,conv_s1,conv_s2,conv_sigma,conv_xi,tv_u,hf_u,tv_dhat,hf_dhat,");
  EXPECT_EQ(split_cells(sweep_row(s, 1)).size(), sweep_columns(s).size());
}

TEST(Sweep, TwoLinkBaseGetsPerJointColumnsEqualToRunMulti) {
  const SweepSpec s = parse_sweep_spec(R"(
base = "configs/examples/two_link.toml"
set = ["simulation.t_final=1"]
hf_share = true
[grid]
method = ["ffsmc", "ofsmc"]
)",
                                       "inline", kSrc);
  ASSERT_EQ(sweep_joints(s), 2);
  const std::vector<std::string> cols = sweep_columns(s);
  EXPECT_EQ(std::count(cols.begin(), cols.end(), "IAE_e1"), 0);
  ASSERT_EQ(cols.size(), 5 + 2 * kMetricTable.size());  // run, method, status, partial, derivatives
  for (long i = 0; i < s.runs(); ++i) {
    const std::vector<std::string> cells = split_cells(sweep_row(s, i));
    ASSERT_EQ(cells.size(), cols.size());
    EXPECT_EQ(cells[2], "ok");
    const RunPoint p = run_point(s, i);
    const MultiRunOutput ref =
        run_multi(parse_config(s.bases[0].text, s.bases[0].path, p.overrides));
    ASSERT_EQ(ref.metrics.size(), 2u);
    for (std::size_t j = 0; j < 2; ++j) {
      for (const MetricDef& d : kMetricTable) {
        const std::string name = std::string(d.name) + "_" + std::to_string(j + 1);
        const auto at = std::find(cols.begin(), cols.end(), name);
        ASSERT_NE(at, cols.end()) << name;
        const std::string& cell = cells[static_cast<std::size_t>(at - cols.begin())];
        const std::optional<double> want = d.get(ref.metrics[j]);
        if (!want) {
          EXPECT_EQ(cell, "") << name;
        } else if (std::isnan(*want)) {
          EXPECT_EQ(cell, "nan") << name;
        } else {
          ASSERT_FALSE(cell.empty()) << name;
          EXPECT_EQ(std::stod(cell), *want) << name << " run " << i;  // shortest round trip
        }
      }
    }
    // the two joints are different joints
    EXPECT_NE(ref.metrics[0].IAE_e1, ref.metrics[1].IAE_e1);
  }
}

TEST(Settle, TwoLinkGivesOneRowPerJointWithThatJointsTimes) {
  SettleSpec spec;
  spec.methods = {kSrc + "/configs/examples/two_link.toml"};
  spec.sets = {"simulation.t_final=1"};
  spec.e1_from = 0.1;
  spec.e1_to = 0.3;
  spec.num = 2;
  const std::vector<SettleRow> rows = run_settle(spec, 2);
  ASSERT_EQ(rows.size(), 4u);  // 2 E x 2 joints
  const RunConfig base = load_config(spec.methods[0], spec.sets);
  for (std::size_t k = 0; k < 2; ++k) {
    const double E = rows[2 * k].e1_0;  // log spaced: exp(log(0.1)) need not be 0.1 exactly
    EXPECT_NEAR(E, k == 0 ? 0.1 : 0.3, 1e-15);
    const RefSample r1 = base.two_link.reference[0](0.0), r2 = base.two_link.reference[1](0.0);
    const RunConfig cfg =
        load_config(spec.methods[0], {"simulation.t_final=1",
                                      fmt::format("initial.x1=[{}, {}]", r1.x1d + E, r2.x1d + E),
                                      fmt::format("initial.x2=[{}, {}]", r1.x2d, r2.x2d)});
    const MultiRunOutput ref = run_multi(cfg);
    for (std::size_t j = 0; j < 2; ++j) {
      const SettleRow& row = rows[2 * k + j];
      EXPECT_EQ(row.joint, static_cast<int>(j) + 1);
      EXPECT_EQ(row.e1_0, E);
      EXPECT_EQ(row.status, "ok");
      EXPECT_EQ(row.T[0], ref.metrics[j].conv_e1);
      EXPECT_EQ(row.T[1], ref.metrics[j].conv_xtilde1);
      EXPECT_EQ(row.T[6], ref.metrics[j].conv_xi);
      EXPECT_EQ(row.bounds.T, ref.bounds[j].T);
    }
  }
  const std::string csv = settle_csv(rows);
  EXPECT_EQ(csv.rfind("method,joint,config,", 0), 0u) << csv.substr(0, 80);
}

TEST(Sweep, GridAndRandomDecodeRunIndices) {
  const std::string spec = R"(
base = "configs/paper/ffsmc.toml"
seed = 3
runs = 2
[grid]
method = ["ffsmc", "ftsmc"]
"gains.beta1" = { from = 0.25, to = 0.75, num = 3 }
[random]
initial.x1 = [-1.0, 1.0]
)";
  const SweepSpec s = parse_sweep_spec(spec, "inline", kSrc);
  ASSERT_EQ(s.runs(), 2 * 3 * 2);
  // run 9 = grid point 4 (method 1 = ftsmc, beta1 level 1 = 0.5), draw 1
  const RunPoint p = run_point(s, 9);
  ASSERT_EQ(p.cells.size(), 3u);
  EXPECT_EQ(p.cells[0], "ftsmc");
  EXPECT_EQ(p.cells[1], "0.5");
  const double x1 = std::stod(p.cells[2]);
  EXPECT_EQ(x1, -1.0 + 2.0 * uniform01(3, 0, 1));
  // common random numbers: the same draw at every grid point
  EXPECT_EQ(run_point(s, 1).cells[2], p.cells[2]);
  EXPECT_NE(run_point(s, 0).cells[2], p.cells[2]);
  EXPECT_EQ(p.overrides.back(), "initial.x1=" + p.cells[2]);
}

TEST(Sweep, BadSpecsNameKeyValueAndRule) {
  const auto message = [](const std::string& text) {
    try {
      (void)parse_sweep_spec(text, "spec.toml", kSrc);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message("base = \"configs/paper/ffsmc.toml\"\nrnus = 3\n").find("rnus"),
            std::string::npos);
  EXPECT_NE(message("base = \"nope.toml\"\n").find("cannot be opened"), std::string::npos);
  EXPECT_NE(
      message(
          "base = \"configs/paper/ffsmc.toml\"\nruns = 5\n[random]\n\"initial.x1\" = [2.0, 1.0]\n")
          .find("random.initial.x1"),
      std::string::npos);
  // a misspelt configuration key is a spec error, not N invalid runs
  const std::string typo =
      message("base = \"configs/paper/ffsmc.toml\"\n[grid]\n\"initial.x3\" = [1.0]\n");
  EXPECT_NE(typo.find("grid.initial.x3"), std::string::npos) << typo;
  EXPECT_NE(typo.find("did you mean"), std::string::npos) << typo;
  EXPECT_NE(message("base = \"configs/paper/ffsmc.toml\"\nruns = 4\n").find("without a [random]"),
            std::string::npos);
}

TEST(Sweep, OneAndTwoThreadsGiveByteIdenticalResults) {
  const fs::path a = temp_dir("t1"), b = temp_dir("t2");
  const std::string spec = kSrc + "/tests/data/sweep_small.toml";
  ASSERT_EQ(shell(kCli + " sweep " + spec + " --out " + a.string() + " --threads 1 > /dev/null"),
            0);
  ASSERT_EQ(shell(kCli + " sweep " + spec + " --out " + b.string() + " --threads 2 > /dev/null"),
            0);
  const std::string ra = slurp((a / "results.csv").string());
  EXPECT_EQ(ra, slurp((b / "results.csv").string()));
  EXPECT_EQ(count_lines(ra), 41);  // header + 40 runs
  EXPECT_FALSE(fs::exists(a / "results.partial.csv"));
  // rows in index order
  std::istringstream in(ra);
  std::string line;
  std::getline(in, line);
  for (long i = 0; std::getline(in, line); ++i)
    EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(i));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Sweep, InvalidAndDivergedRunsAreRecordedNotFatal) {
  const fs::path d = temp_dir("bad");
  fs::create_directories(d);
  {
    std::ofstream(d / "spec.toml")
        << "base = \"" << kSrc << "/configs/paper/ffsmc.toml\"\n"
        << "set = [\"simulation.t_final=1\"]\n[grid]\n"
        << "\"gains.beta1\" = [0.5, 1.5]\n\"simulation.max_abs\" = [1e9, 50.0]\n";
  }
  // invalid runs exit 2 unless --allow-invalid (issue 13 item 3); the CSV records them either way
  ASSERT_EQ(shell(kCli + " sweep " + (d / "spec.toml").string() + " --out " + (d / "o").string() +
                  " --allow-invalid > /dev/null 2>&1"),
            0);
  const std::string r = slurp((d / "o" / "results.csv").string());
  EXPECT_EQ(count_lines(r), 5);
  EXPECT_NE(r.find("\n0,0.5,1000000000.0,ok,"), std::string::npos) << r;
  // max_abs = 50 is exceeded by the start-up u(0) = -188 N m: diverged at t = 0 in u
  EXPECT_NE(r.find("\n1,0.5,50.0,diverged at t = "), std::string::npos) << r;
  // beta1 = 1.5 breaks 0 < beta1 < 1: both of its runs are invalid, with the key and the rule
  EXPECT_NE(r.find("\n2,1.5,1000000000.0,invalid: gains.beta1 = 1.5"), std::string::npos) << r;
  EXPECT_NE(r.find("\n3,1.5,50.0,invalid: gains.beta1 = 1.5"), std::string::npos) << r;
  fs::remove_all(d);
}

TEST(Sweep, RefusesForeignOrFinishedFoldersAndChangedSpecs) {
  const fs::path d = temp_dir("refuse");
  const std::string spec = kSrc + "/tests/data/sweep_small.toml";
  fs::create_directories(d / "foreign");
  std::ofstream(d / "foreign" / "notes.txt") << "mine\n";
  EXPECT_EQ(
      shell(kCli + " sweep " + spec + " --out " + (d / "foreign").string() + " > /dev/null 2>&1"),
      2);
  EXPECT_EQ(slurp((d / "foreign" / "notes.txt").string()), "mine\n");
  EXPECT_FALSE(fs::exists(d / "foreign" / "results.csv"));
  ASSERT_EQ(shell(kCli + " sweep " + spec + " --out " + (d / "s").string() + " > /dev/null"), 0);
  EXPECT_EQ(shell(kCli + " sweep " + spec + " --out " + (d / "s").string() + " > /dev/null 2>&1"),
            2);
  EXPECT_EQ(shell(kCli + " sweep " + kSrc + "/tests/data/sweep_resume.toml --out " +
                  (d / "s").string() + " --resume > /dev/null 2>&1"),
            2);
  // --resume of a complete sweep computes nothing and rewrites the same file
  const std::string before = slurp((d / "s" / "results.csv").string());
  ASSERT_EQ(shell(kCli + " sweep " + spec + " --out " + (d / "s").string() + " --resume > " +
                  (d / "log").string()),
            0);
  EXPECT_NE(slurp((d / "log").string()).find("0 computed now, 40 resumed"), std::string::npos);
  EXPECT_EQ(slurp((d / "s" / "results.csv").string()), before);
  fs::remove_all(d);
}

/// Starts the sweep in the background, waits until the first batch is on disk, sends `sig`.
int interrupted_sweep(const fs::path& out, const std::string& sig, const fs::path& log) {
  const std::string cmd = "( " + kCli + " sweep " + kSrc + "/tests/data/sweep_resume.toml --out " +
                          out.string() + " --threads 1 > " + log.string() +
                          " 2>&1 & pid=$!; for i in $(seq 1 3000); do [ -s " +
                          (out / "results.partial.csv").string() +
                          " ] && break; sleep 0.005; done; kill -" + sig + " $pid; wait $pid )";
  return shell(cmd);
}

TEST(Sweep, KilledOrTerminatedSweepResumesToTheUninterruptedResult) {
  const fs::path ref = temp_dir("ref");
  const std::string spec = kSrc + "/tests/data/sweep_resume.toml";
  ASSERT_EQ(shell(kCli + " sweep " + spec + " --out " + ref.string() + " --threads 2 > /dev/null"),
            0);
  const std::string want = slurp((ref / "results.csv").string());
  ASSERT_EQ(count_lines(want), 161);
  EXPECT_NE(want.find(",diverged at t = "), std::string::npos);  // max_abs = 50 level
  for (const std::string sig : {"TERM", "KILL"}) {
    const fs::path out = temp_dir("int_" + sig), log = temp_dir("log_" + sig);
    const int rc = interrupted_sweep(out, sig, log);
    ASSERT_FALSE(fs::exists(out / "results.csv"))
        << sig << ": the sweep finished before the signal";
    const std::string partial = slurp((out / "results.partial.csv").string());
    const long done = count_lines(partial);
    EXPECT_GT(done, 0);
    EXPECT_LT(done, 160);
    if (sig == "TERM") {
      EXPECT_EQ(rc, 128 + 15);
      EXPECT_NE(slurp(log.string()).find("interrupted by SIGTERM"), std::string::npos)
          << slurp(log.string());
      EXPECT_NE(slurp(log.string()).find("--resume"), std::string::npos);
    } else {
      // a torn last line, as a kill -9 in the middle of a write could leave, is dropped on resume
      std::ofstream(out / "results.partial.csv", std::ios::app) << "159,-0.5,0.1,o";
    }
    ASSERT_EQ(shell(kCli + " sweep " + spec + " --out " + out.string() +
                    " --threads 2 --resume > " + log.string()),
              0);
    EXPECT_NE(slurp(log.string()).find(std::to_string(done) + " resumed"), std::string::npos)
        << slurp(log.string());
    EXPECT_EQ(slurp((out / "results.csv").string()), want) << sig;
    fs::remove_all(out);
    fs::remove(log);
  }
  fs::remove_all(ref);
}

}  // namespace
}  // namespace fxsmc
