// Issue 13, the CLI as a newcomer meets it: invalid sweep / settle runs (item 3), --version and
// unknown commands (item 7), system errors in the fxsmc: error: format (item 10), and the one
// output-folder policy of every command that writes a folder (item 12).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/compare.hpp"
#include "support/process.hpp"

namespace fxsmc {
namespace {

using namespace test;  // tests/support: kCli, kSrc, fs, the process and compare helpers

const std::string kFfsmc = FXSMC_SOURCE_DIR "/configs/paper/ffsmc.toml";
const std::string kPaper = FXSMC_SOURCE_DIR "/configs/paper";

fs::path temp(const std::string& name) { return test::fresh_temp("newcomer", name); }

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

/// PROJECT_VERSION from the top-level CMakeLists.txt: `project(fxsmc VERSION X.Y.Z ...)`.
std::string project_version() {
  const std::string cm = slurp(FXSMC_SOURCE_DIR "/CMakeLists.txt");
  const std::string tag = "project(fxsmc VERSION ";
  const std::size_t at = cm.find(tag);
  if (at == std::string::npos) return "?";
  const std::size_t from = at + tag.size();
  return cm.substr(from, cm.find_first_of(" )", from) - from);
}

bool have_matplotlib() {
  return test::shell("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

/// A sweep of `n` runs of the paper case, every one invalid (|x(0)| > simulation.max_abs).
fs::path invalid_sweep_spec(const fs::path& dir, int n) {
  fs::create_directories(dir);
  const fs::path spec = dir / "spec.toml";
  std::ofstream f(spec);
  f << "base = \"" << kFfsmc << "\"\nset = [\"simulation.t_final=0.1\"]\n[grid]\n"
    << "\"simulation.max_abs\" = [";
  for (int i = 0; i < n; ++i) f << (i ? ", " : "") << "1e-" << (i + 3);
  f << "]\n";
  return spec;
}

// ---------------------------------------------------------------- item 3: invalid runs

TEST(CliNewcomer, SweepWithInvalidRunsListsThemAndExitsTwo) {
  const fs::path d = temp("sweep_invalid");
  const fs::path spec = invalid_sweep_spec(d, 7);
  const fs::path out = d / "out";
  const Outcome o =
      run_cli({kCli, "sweep", spec.string(), "--out", out.string(), "--threads", "1"});
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_NE(o.err.find("fxsmc: error: 7 of 7 runs are invalid"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("  run 0: "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("  run 4: "), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("  run 5: "), std::string::npos) << o.err;  // the first five only
  EXPECT_NE(o.err.find("... and 2 more"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("simulation.max_abs"), std::string::npos) << "no reason given\n" << o.err;
  EXPECT_NE(o.err.find("--allow-invalid"), std::string::npos) << o.err;
  // results.csv is still the complete record
  const std::string csv = slurp((out / "results.csv").string());
  EXPECT_EQ(count(csv, "\n"), 8u) << csv;
  EXPECT_EQ(count(csv, "invalid: "), 7u) << csv;

  // --resume of that folder: the rows found there count as well
  const Outcome r = run_cli({kCli, "sweep", spec.string(), "--out", out.string(), "--resume"});
  EXPECT_EQ(r.code, 2) << r.describe();
  EXPECT_NE(r.err.find("7 of 7 runs are invalid"), std::string::npos) << r.err;

  // --allow-invalid: listed, exit 0
  const Outcome a = run_cli({kCli, "sweep", spec.string(), "--out", (d / "allowed").string(),
                             "--threads", "1", "--allow-invalid"});
  EXPECT_EQ(a.code, 0) << a.describe();
  EXPECT_NE(a.err.find("fxsmc: warning: 7 of 7 runs are invalid"), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("  run 0: "), std::string::npos) << a.err;
  fs::remove_all(d);
}

TEST(CliNewcomer, SettleWithInvalidRunsListsThemAndExitsTwo) {
  const fs::path d = temp("settle_invalid");
  fs::create_directories(d);
  const fs::path spec = d / "settle.toml";
  {
    // |e1(0)| = 1000 puts x1(0) beyond max_abs = 100: that run is invalid, the others are not
    std::ofstream(spec) << "methods = [\"" << kFfsmc << "\"]\n"
                        << "set = [\"simulation.t_final=0.1\", \"simulation.max_abs=100\"]\n"
                        << "e1 = { from = 0.1, to = 1000.0, num = 3 }\n";
  }
  const Outcome o = run_cli(
      {kCli, "settle", spec.string(), "--out", (d / "o").string(), "--no-plot", "--threads", "1"});
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_NE(o.err.find("fxsmc: error: 1 of 3 runs are invalid"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("ffsmc at |e1(0)| = 1000: "), std::string::npos) << o.err;
  EXPECT_TRUE(fs::exists(d / "o" / "settle.csv"));
  const Outcome a = run_cli({kCli, "settle", spec.string(), "--out", (d / "a").string(),
                             "--no-plot", "--threads", "1", "--allow-invalid"});
  EXPECT_EQ(a.code, 0) << a.describe();
  EXPECT_NE(a.err.find("fxsmc: warning: 1 of 3 runs are invalid"), std::string::npos) << a.err;
  fs::remove_all(d);
}

// ---------------------------------------------------------------- item 7: --version, unknown

TEST(CliNewcomer, VersionPrintsVersionBuildAndFeatures) {
  const fs::path log = temp("version");
  for (const char* how : {"--version", "version"}) {
    ASSERT_EQ(test::shell(kCli + " " + how + " > " + log.string()), 0) << how;
    const std::string s = slurp(log.string());
    EXPECT_EQ(s.rfind("fxsmc " + project_version() + "\n", 0), 0u) << s;
    for (const char* k :
         {"build type:", "MPI (sweep/tune):", "Python bindings:", "SIMD batches:", "compiler:"})
      EXPECT_NE(s.find(k), std::string::npos) << how << " lacks " << k << "\n" << s;
  }
  fs::remove(log);
}

TEST(CliNewcomer, UnknownCommandIsNamedWithADidYouMean) {
  const Outcome o = run_cli({kCli, "simulte", kFfsmc});
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_NE(o.err.find("fxsmc: error: unknown command 'simulte'; did you mean 'simulate'?"),
            std::string::npos)
      << o.err;
  const Outcome f = run_cli({kCli, "foo"});
  EXPECT_EQ(f.code, 2) << f.describe();
  EXPECT_NE(f.err.find("fxsmc: error: unknown command 'foo'"), std::string::npos) << f.err;
  EXPECT_EQ(f.err.find("A subcommand is required"), std::string::npos) << f.err;
}

// ---------------------------------------------------------------- item 10: system errors

TEST(CliNewcomer, OutputUnderAFileFailsBeforeRunningForEveryCommand) {
  const fs::path d = temp("under_file");
  fs::create_directories(d);
  const fs::path file = d / "some_file";
  { std::ofstream(file) << "x"; }
  const std::string out = (file / "sub").string();
  const fs::path spec = invalid_sweep_spec(d / "spec", 1);
  const fs::path settle = d / "settle.toml";
  {
    std::ofstream(settle) << "methods = [\"" << kFfsmc
                          << "\"]\nset = [\"simulation.t_final=0.1\"]\n"
                          << "e1 = { from = 0.1, to = 1.0, num = 2 }\n";
  }
  const fs::path run = d / "run";
  ASSERT_EQ(
      run_cli({kCli, "simulate", kFfsmc, "--out", run.string(), "--set", "simulation.t_final=0.1"})
          .code,
      0);
  const std::vector<std::vector<std::string>> commands = {
      {kCli, "simulate", kFfsmc, "--out", out, "--set", "simulation.t_final=0.1"},
      {kCli, "reproduce", "--out", out, "--tf", "0.1", "--no-figures", "--configs", kPaper},
      {kCli, "sweep", spec.string(), "--out", out},
      {kCli, "settle", settle.string(), "--out", out, "--no-plot"},
      {kCli, "plot", run.string(), "--out", out}};
  for (const auto& c : commands) {
    const Outcome o = run_cli(c);
    EXPECT_EQ(o.code, 1) << c[1] << ": " << o.describe();
    EXPECT_NE(o.err.find("fxsmc: error: " + out + ": cannot create the output folder: " +
                         file.string() + " is a file, not a folder"),
              std::string::npos)
        << c[1] << ": " << o.err;
    EXPECT_EQ(o.err.find("filesystem error"), std::string::npos) << c[1] << ": " << o.err;
    EXPECT_EQ(o.err.find(".tmp-"), std::string::npos) << c[1] << ": " << o.err;
  }
  fs::remove_all(d);
}

TEST(CliNewcomer, ReadOnlyOutputFolderFailsBeforeRunning) {
  if (::geteuid() == 0) {
    GTEST_SKIP() << "running as root: permission bits do not stop root's writes (the case of a "
                    "path under a file, above, covers root)";
  }
  const fs::path ro = temp("ro");
  fs::create_directories(ro);
  ::chmod(ro.c_str(), 0555);
  const Outcome sub = run_cli({kCli, "simulate", kFfsmc, "--out", (ro / "sub").string()});
  EXPECT_EQ(sub.code, 1) << sub.describe();
  EXPECT_NE(sub.err.find("fxsmc: error: " + (ro / "sub").string() +
                         ": cannot create the output folder: permission denied"),
            std::string::npos)
      << sub.err;
  // the read-only folder itself: refused before the run (t_f = 3000 s would take long)
  const Outcome in =
      run_cli({kCli, "simulate", kFfsmc, "--out", ro.string(), "--set", "simulation.t_final=3000"});
  EXPECT_EQ(in.code, 1) << in.describe();
  EXPECT_NE(in.err.find("fxsmc: error: " + ro.string() +
                        ": cannot write into the output folder: permission denied"),
            std::string::npos)
      << in.err;
  EXPECT_EQ(in.err.find(".tmp-"), std::string::npos) << in.err;
  ::chmod(ro.c_str(), 0755);
  fs::remove_all(ro);
}

TEST(CliNewcomer, AFolderGivenAsTheConfigurationIsNamedAsSuch) {
  const Outcome o = run_cli({kCli, "validate", kPaper});
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_NE(o.err.find("\"" + kPaper + "\" is a folder, not a configuration file"),
            std::string::npos)
      << o.err;
  EXPECT_EQ(o.err.find("has no settings"), std::string::npos) << o.err;
  const fs::path out = temp("folder_spec");
  for (const char* cmd : {"sweep", "settle"}) {
    const Outcome s = run_cli({kCli, cmd, kPaper, "--out", out.string()});
    EXPECT_EQ(s.code, 2) << cmd << ": " << s.describe();
    EXPECT_NE(s.err.find("\"" + kPaper + "\" is a folder, not a " + cmd + " spec"),
              std::string::npos)
        << cmd << ": " << s.err;
    EXPECT_FALSE(fs::exists(out)) << cmd;
  }
}

TEST(CliNewcomer, CommandLineErrorsUseTheFxsmcFormat) {
  const Outcome o = run_cli({kCli, "simulate", kFfsmc});
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_EQ(o.err.rfind("fxsmc: error: simulate: --out is required", 0), 0u) << o.err;
  const Outcome n = run_cli({kCli, "simulate", kFfsmc, "--out", "x", "--no-such-flag"});
  EXPECT_EQ(n.code, 2) << n.describe();
  EXPECT_EQ(n.err.rfind("fxsmc: error: simulate: ", 0), 0u) << n.err;
  EXPECT_NE(n.err.find("--no-such-flag"), std::string::npos) << n.err;
}

TEST(CliNewcomer, PlotErrorsArePrintedOnceInTheFxsmcFormat) {
  const fs::path empty = temp("plot_empty");
  fs::create_directories(empty);
  const Outcome o = run_cli({kCli, "plot", empty.string()});
  EXPECT_EQ(o.code, 2) << o.describe();
  if (have_matplotlib()) {
    EXPECT_EQ(count(o.err, "holds no run"), 1u) << o.err;
    EXPECT_EQ(count(o.err, "error"), 1u) << o.err;  // one line, no "rejected its input" echo
    EXPECT_NE(o.err.find("fxsmc: error: "), std::string::npos) << o.err;
    EXPECT_EQ(o.err.find("fxsmc_plot: error"), std::string::npos) << o.err;
  }
  const Outcome m = run_cli({kCli, "plot", (empty / "missing").string()});
  EXPECT_EQ(m.code, 2) << m.describe();
  EXPECT_EQ(m.err, "fxsmc: error: " + (empty / "missing").string() +
                       ": does not exist (plot reads run folders)\n");
  fs::remove_all(empty);
}

// ---------------------------------------------------------------- item 12: one folder policy

/// The second run of `args` into the same folder is refused (exit 2, files kept); --force
/// replaces them.
void expect_policy(const std::vector<std::string>& args, const fs::path& out,
                   const std::string& file) {
  const Outcome first = run_cli(args);
  ASSERT_EQ(first.code, 0) << args[1] << ": " << first.describe();
  const std::string before = slurp((out / file).string());
  ASSERT_FALSE(before.empty()) << args[1] << ": no " << file;
  const Outcome again = run_cli(args);
  EXPECT_EQ(again.code, 2) << args[1] << ": " << again.describe();
  EXPECT_NE(again.err.find("--out = \"" + out.string() + "\""), std::string::npos)
      << args[1] << ": " << again.err;
  EXPECT_NE(again.err.find("--force"), std::string::npos) << args[1] << ": " << again.err;
  EXPECT_EQ(slurp((out / file).string()), before) << args[1];
  std::vector<std::string> forced = args;
  forced.emplace_back("--force");
  const Outcome f = run_cli(forced);
  EXPECT_EQ(f.code, 0) << args[1] << ": " << f.describe();
  EXPECT_TRUE(fs::exists(out / file)) << args[1];
}

TEST(CliNewcomer, EveryCommandRefusesAnEarlierOutputUnlessForced) {
  const fs::path d = temp("policy");
  fs::create_directories(d);
  const fs::path sim = d / "sim";
  expect_policy(
      {kCli, "simulate", kFfsmc, "--out", sim.string(), "--set", "simulation.t_final=0.1"}, sim,
      "metrics.json");
  const fs::path rep = d / "rep";
  expect_policy({kCli, "reproduce", "--out", rep.string(), "--tf", "0.1", "--no-figures",
                 "--configs", kPaper},
                rep, "table2.json");
  const fs::path settle = d / "settle.toml";
  {
    std::ofstream(settle) << "methods = [\"" << kFfsmc
                          << "\"]\nset = [\"simulation.t_final=0.1\"]\n"
                          << "e1 = { from = 0.1, to = 1.0, num = 2 }\n";
  }
  const fs::path st = d / "st";
  expect_policy({kCli, "settle", settle.string(), "--out", st.string(), "--no-plot"}, st,
                "settle.csv");
  const fs::path spec = d / "sweep.toml";
  const fs::path sw = d / "sw";
  {
    std::ofstream(spec) << "base = \"" << kFfsmc << "\"\nset = [\"simulation.t_final=0.1\"]\n"
                        << "[grid]\n\"simulation.max_abs\" = [1e8, 1e9]\n";
  }
  expect_policy({kCli, "sweep", spec.string(), "--out", sw.string(), "--threads", "1"}, sw,
                "results.csv");
  if (have_matplotlib()) {
    expect_policy({kCli, "plot", sim.string(), "--formats", "png", "--dpi", "20", "--only", "fig9"},
                  sim / "figures", "fig9.png");
  } else {
    std::printf("plot part skipped: /usr/bin/python3 has no matplotlib\n");
  }
  fs::remove_all(d);
}

// ---------------------------------------------------------------- item 2: which gains ran

TEST(CliNewcomer, SimulateSaysWhichDefaultGainsRan) {
  const fs::path dir = temp("gains_note");
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "ofsmc.toml");
    f << "method = \"ofsmc\"\n[simulation]\nt_final = 0.1\n";
  }
  const fs::path log = dir / "stdout.txt";
  ASSERT_EQ(test::shell(kCli + " simulate " + (dir / "ofsmc.toml").string() + " --out " +
                        (dir / "out").string() + " > " + log.string()),
            0);
  const std::string s = slurp(log.string());
  // OFSMC's own Table 1 column (a = 35, 35, 30, 10), not FFSMC's (a = 7, ...), named as such.
  EXPECT_NE(s.find("gains (none given) from Table 1's ofsmc column: a = "
                   "[35.0,35.0,30.0,10.0]"),
            std::string::npos)
      << s;
  // A configuration that gives every gain gets no note.
  ASSERT_EQ(test::shell(kCli + " simulate " + kFfsmc + " --set simulation.t_final=0.1 --out " +
                        (dir / "out2").string() + " > " + log.string()),
            0);
  EXPECT_EQ(slurp(log.string()).find("from Table 1's"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fxsmc
