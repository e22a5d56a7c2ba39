// Issue 7: divergence (kept and marked), the output-folder policy, interruption (SIGINT/SIGTERM
// leave the previous complete files or none) and determinism (byte-identical output).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "fxsmc/core/error.hpp"
#include "fxsmc/core/stop.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/json.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/study/run.hpp"
#include "support/compare.hpp"
#include "support/process.hpp"

namespace fxsmc {
namespace {

using namespace test;  // tests/support: kCli, kSrc, fs, the process and compare helpers

const std::string kFfsmc = kSrc + "/configs/paper/ffsmc.toml";
const std::string kUnstable = kSrc + "/configs/examples/unstable.toml";

fs::path temp(const std::string& name) { return test::fresh_temp("rob", name); }

std::vector<std::string> split(const std::string& line, char sep = ',') {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, sep);) out.push_back(f);
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    return header.size();
  }
};

Csv read_csv(const fs::path& p) {
  std::ifstream in(p);
  Csv c;
  std::string line;
  std::getline(in, line);
  c.header = split(line);
  while (std::getline(in, line)) c.rows.push_back(split(line));
  return c;
}

// ---------------------------------------------------------------- divergence

TEST(Divergence, UnstableConfigStopsWithStatusAndKeepsAMarkedPartialSeries) {
  const fs::path out = temp("unstable");
  const Outcome o = run_cli({kCli, "simulate", kUnstable, "--out", out.string()});
  ASSERT_TRUE(o.exited) << o.describe();
  EXPECT_EQ(o.code, 3) << o.describe();
  std::smatch mt;
  const std::regex re(R"(diverged at t = ([0-9.eE+-]+) s in ([A-Za-z0-9_]+))");
  ASSERT_TRUE(std::regex_search(o.err, mt, re)) << o.err;
  const double t_bad = std::stod(mt[1].str());
  const std::string signal = mt[2].str();

  const auto m = nlohmann::json::parse(slurp((out / "metrics.json").string()));
  EXPECT_EQ(m["status"], "diverged");
  EXPECT_TRUE(m["partial"].get<bool>());
  EXPECT_EQ(m["diverged"]["signal"], signal);
  EXPECT_NEAR(m["diverged"]["t"].get<double>(), t_bad,
              1e-5 * std::max(1.0, t_bad));  // printed with 6 digits
  for (const auto& [k, v] : m["convergence"].items()) EXPECT_TRUE(v.is_null()) << k;

  // The series: the contract columns plus `status`; every row "ok" but the last, "diverged".
  const Csv csv = read_csv(out / "timeseries.csv");
  for (const char* c : {"t", "x1", "x2", "x1d", "x2d", "xhat1", "xhat2", "d", "dhat", "u", "e1",
                        "e2", "s1", "s2", "sigma", "Z", "xi"}) {
    EXPECT_LT(csv.col(c), csv.header.size()) << c;
  }
  ASSERT_EQ(csv.header.back(), "status");
  ASSERT_GE(csv.rows.size(), 3u);
  for (std::size_t i = 0; i + 1 < csv.rows.size(); ++i)
    ASSERT_EQ(csv.rows[i].back(), "ok") << "row " << i;
  EXPECT_EQ(csv.rows.back().back(), "diverged");
  const std::size_t ct = csv.col("t");
  EXPECT_DOUBLE_EQ(std::stod(csv.rows.back()[ct]), m["diverged"]["t"].get<double>());

  // The named signal really is bad in the last row and fine before it (when it is a CSV column).
  const double max_abs = load_config(kUnstable).sim.max_abs;
  const std::size_t cs = csv.col(signal);
  if (cs < csv.header.size()) {
    const double last = std::stod(csv.rows.back()[cs]);
    EXPECT_TRUE(!std::isfinite(last) || std::abs(last) > max_abs) << signal << " = " << last;
    const double before = std::stod(csv.rows[csv.rows.size() - 2][cs]);
    EXPECT_TRUE(std::isfinite(before) && std::abs(before) <= max_abs) << before;
  }

  // Metrics are partial: they cover the rows before the bad one. ISV_u = trapezoid of u^2 (eq. 30)
  // recomputed here from the CSV (shortest round-trip numbers, so only summation order differs).
  const double h = load_config(kUnstable).sim.step;
  const std::size_t cu = csv.col("u");
  const std::size_t n = csv.rows.size() - 1;
  double isv = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = std::stod(csv.rows[i][cu]);
    isv += (i == 0 || i + 1 == n ? 0.5 : 1.0) * u * u * h;
  }
  EXPECT_TRUE(test::near(m["ISV_u"].get<double>(), isv, 1e-12, test::Tol::kRel));
  EXPECT_DOUBLE_EQ(m["t_final"].get<double>(), std::stod(csv.rows[n - 1][ct]));
  fs::remove_all(out);
}

TEST(Divergence, DecimatedPartialSeriesStillEndsWithTheBadSample) {
  std::vector<Signals> log(5);
  for (std::size_t i = 0; i < log.size(); ++i) log[i].t = static_cast<double>(i);
  log.back().u = std::nan("");
  SimStatus st{SimStatus::Reason::kNonFinite, 4.0, "u"};
  const std::string csv = timeseries_csv(log, 3, false, st);
  std::vector<std::string> lines;
  std::stringstream ss(csv);
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 4u);  // header, t = 0, 3, 4
  EXPECT_EQ(split(lines[1])[0], "0");
  EXPECT_EQ(split(lines[2])[0], "3");
  EXPECT_EQ(split(lines[3])[0], "4");
  EXPECT_EQ(split(lines[2]).back(), "ok");
  EXPECT_EQ(split(lines[3]).back(), "diverged");
  // A complete run keeps the plain header (no status column).
  EXPECT_EQ(timeseries_csv(log, 1, false).find("status"), std::string::npos);
}

TEST(Divergence, MetricsUpToBeforeTheDivergenceAreComplete) {
  RunConfig cfg = load_config(kUnstable);
  const RunOutput r = run(cfg);
  ASSERT_TRUE(r.sim.status.diverged());
  EXPECT_TRUE(r.metrics.partial);
  EXPECT_FALSE(metrics_up_to(r.sim, r.sim.status.t / 2, cfg.metrics).partial);
  EXPECT_TRUE(metrics_up_to(r.sim, cfg.sim.t_final, cfg.metrics).partial);
  EXPECT_TRUE(metrics_json(r.metrics)["partial"].get<bool>());
}

// ---------------------------------------------------------------- output folder policy

TEST(OutputFolder, RefusesANonEmptyForeignFolderUnlessForced) {
  const fs::path out = temp("foreign");
  fs::create_directories(out);
  { std::ofstream(out / "thesis.tex") << "precious\n"; }
  const Outcome o =
      run_cli({kCli, "simulate", kFfsmc, "--out", out.string(), "--set", "simulation.t_final=0.1"});
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_NE(o.err.find("--out = \"" + out.string() +
                       "\" is a non-empty folder that is not an fxsmc output folder"),
            std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("--force"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(out / kOutputMarker));
  EXPECT_EQ(slurp((out / "thesis.tex").string()), "precious\n");

  const Outcome r = run_cli({kCli, "reproduce", "--out", out.string(), "--tf", "0.1"});
  EXPECT_EQ(r.code, 2) << r.describe();
  EXPECT_FALSE(fs::exists(out / "table2.json"));

  const Outcome f = run_cli({kCli, "simulate", kFfsmc, "--out", out.string(), "--force", "--set",
                             "simulation.t_final=0.1"});
  EXPECT_EQ(f.code, 0) << f.describe();
  EXPECT_TRUE(fs::exists(out / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(out / kOutputMarker));
  EXPECT_EQ(slurp((out / "thesis.tex").string()), "precious\n");
  fs::remove_all(out);
}

TEST(OutputFolder, ReplacesItsOwnOutputWithForceAndAcceptsAnEmptyFolder) {
  const fs::path out = temp("own");
  fs::create_directories(out);  // empty: fine
  ASSERT_EQ(
      run_cli({kCli, "simulate", kFfsmc, "--out", out.string(), "--set", "simulation.t_final=0.1"})
          .code,
      0);
  EXPECT_TRUE(is_fxsmc_output_dir(out.string()));
  // an earlier output is not replaced silently (issue 13 item 12): --force replaces it
  const Outcome again = run_cli({kCli, "simulate", kFfsmc, "--out", out.string(), "--force",
                                 "--set", "simulation.t_final=0.2"});
  EXPECT_EQ(again.code, 0) << again.describe();
  EXPECT_EQ(read_csv(out / "timeseries.csv").rows.size(), 201u);  // t = 0 .. 0.2 at h = 1e-3
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << "temporary left: " << e.path();
  }
  fs::remove_all(out);
}

TEST(OutputFolder, RejectsAFileAsOutputFolder) {
  const fs::path out = temp("file");
  { std::ofstream(out) << "x"; }
  EXPECT_THAT(
      [&] { prepare_output_dir(out.string(), true); },
      ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr("exists and is not a folder")));
  fs::remove(out);
}

// ---------------------------------------------------------------- interruption

TEST(Interrupt, RequestStopsTheSimulationAndCommitsNothing) {
  const RunConfig cfg = load_config(kFfsmc, {"simulation.t_final=1"});
  StopSource stop;
  stop.request(SIGINT);
  const RunOutput r = run(cfg, &stop);
  EXPECT_TRUE(r.sim.status.interrupted());
  EXPECT_THAT(r.sim.status.describe(), ::testing::HasSubstr("interrupted by SIGINT"));
  const fs::path out = temp("commit");
  fs::create_directories(out);
  { std::ofstream(out / "metrics.json") << "old\n"; }
  FileSet files;
  files.add((out / "metrics.json").string(), "new\n");
  files.add((out / "timeseries.csv").string(), "new\n");
  EXPECT_THROW(files.commit(&stop), Interrupted);
  EXPECT_EQ(slurp((out / "metrics.json").string()), "old\n");
  EXPECT_FALSE(fs::exists(out / "timeseries.csv"));
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << "temporary left: " << e.path();
  }
  fs::remove_all(out);
}

/// Starts a long simulation into `out`, signals it after it has surely started, returns how it
/// ended.
Outcome interrupt_long_run(const fs::path& out, int signo) {
  const std::string err =
      (fs::temp_directory_path() / ("fxsmc_int_" + std::to_string(::getpid()))).string();
  // 3e6 steps: many seconds in any build; the simulator polls the flag every 4096 steps.
  const pid_t pid =
      test::spawn({kCli, "simulate", kFfsmc, "--out", out.string(), "--force", "--set",
                   "simulation.t_final=3000", "--set", "output.decimation=1000"},
                  err);
  EXPECT_TRUE(test::wait_until_catches(pid, signo, std::chrono::seconds(30)))
      << "no handler installed";
  std::this_thread::sleep_for(
      std::chrono::milliseconds(200));  // let the run start (either way is valid)
  ::kill(pid, signo);
  return test::wait_for(pid, err);
}

TEST(Interrupt, SigintLeavesNoFilesInAFreshFolder) {
  const fs::path out = temp("sigint");
  const Outcome o = interrupt_long_run(out, SIGINT);
  ASSERT_TRUE(o.exited) << o.describe();
  EXPECT_EQ(o.code, 128 + SIGINT) << o.describe();
  EXPECT_NE(o.err.find("interrupted by SIGINT"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("no new output was written"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(out / "metrics.json"));
  fs::remove_all(out);
}

TEST(Interrupt, SigtermKeepsThePreviousCompleteFiles) {
  const fs::path out = temp("sigterm");
  ASSERT_EQ(
      run_cli({kCli, "simulate", kFfsmc, "--out", out.string(), "--set", "simulation.t_final=0.5"})
          .code,
      0);
  const std::string csv = slurp((out / "timeseries.csv").string());
  const std::string js = slurp((out / "metrics.json").string());
  const Outcome o = interrupt_long_run(out, SIGTERM);
  ASSERT_TRUE(o.exited) << o.describe();
  EXPECT_EQ(o.code, 128 + SIGTERM) << o.describe();
  EXPECT_EQ(slurp((out / "timeseries.csv").string()), csv);
  EXPECT_EQ(slurp((out / "metrics.json").string()), js);
  fs::remove_all(out);
}

// ---------------------------------------------------------------- determinism

std::vector<std::pair<std::string, std::string>> tree(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file())
      files.emplace_back(fs::relative(e.path(), dir).string(), slurp(e.path().string()));
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Determinism, SimulateTwiceGivesByteIdenticalFiles) {
  const fs::path a = temp("det_a"), b = temp("det_b");
  for (const auto& d : {a, b}) {
    ASSERT_EQ(
        run_cli({kCli, "simulate", kFfsmc, "--out", d.string(), "--set", "simulation.t_final=2"})
            .code,
        0);
  }
  const auto ta = tree(a), tb = tree(b);
  ASSERT_EQ(ta.size(), 3u);  // timeseries.csv, metrics.json, marker
  for (std::size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].first, tb[i].first);
    EXPECT_TRUE(ta[i].second == tb[i].second) << ta[i].first << " differs between two runs";
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Determinism, ReproduceTwiceGivesByteIdenticalFiles) {
  const fs::path a = temp("rdet_a"), b = temp("rdet_b");
  for (const auto& d : {a, b}) {
    ASSERT_EQ(run_cli({kCli, "reproduce", "--out", d.string(), "--tf", "1", "--at", "0.5",
                       "--configs", kSrc + "/configs/paper", "--no-figures"})
                  .code,
              0);
  }
  const auto ta = tree(a), tb = tree(b);
  // table2.json, report.md, marker; 3 x (timeseries.csv, timeseries.mat, metrics.json, marker)
  ASSERT_EQ(ta.size(), 15u);
  for (std::size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].first, tb[i].first);
    // report.md names its own folder; compare it with the folder names replaced.
    std::string xa = ta[i].second, xb = tb[i].second;
    if (ta[i].first == "report.md") {
      for (auto [s, d] : {std::pair{&xa, a.string()}, std::pair{&xb, b.string()}}) {
        for (std::size_t p = s->find(d); p != std::string::npos; p = s->find(d, p))
          s->replace(p, d.size(), "DIR");
      }
    }
    EXPECT_TRUE(xa == xb) << ta[i].first << " differs between two runs";
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

}  // namespace
}  // namespace fxsmc
