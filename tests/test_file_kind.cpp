// Issue 28 item 2: one recogniser of a file's kind (run configuration, sweep, settle or tune
// spec) and one message for a file given to the wrong command, naming the command that runs it.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/study/sweep.hpp"
#include "support/compare.hpp"
#include "support/process.hpp"

namespace fxsmc {
namespace {

using namespace test;  // tests/support: kCli, kSrc, fs, the process and compare helpers

/// One shipped file of each kind, the command that runs it and its page.
struct Kind {
  std::string name, file, command, doc;
};
const std::vector<Kind> kKinds = {
    {"run configuration", FXSMC_SOURCE_DIR "/configs/paper/ffsmc.toml", "simulate",
     "docs/config.md"},
    {"sweep spec", FXSMC_SOURCE_DIR "/configs/sweeps/paper_ic.toml", "sweep", "docs/sweeps.md"},
    {"settle spec", FXSMC_SOURCE_DIR "/configs/sweeps/settle.toml", "settle", "docs/fixed-time.md"},
    {"tune spec", FXSMC_SOURCE_DIR "/configs/tune/paper_ffsmc.toml", "tune", "docs/tuning.md"},
};

/// Every command that reads a file, the kind it takes, and whether it takes --out.
struct Command {
  std::string name, takes;
  bool out;
};
const std::vector<Command> kCommands = {
    {"simulate", "run configuration", true},
    {"validate", "run configuration", false},
    {"check", "run configuration", true},
    {"bounds", "run configuration", false},
    {"sweep", "sweep spec", true},
    {"settle", "settle spec", true},
    {"tune", "tune spec", true},
};

std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> out;
  std::istringstream is(err);
  for (std::string l; std::getline(is, l);) {
    if (l.rfind("fxsmc: error:", 0) == 0) out.push_back(l);
  }
  return out;
}

TEST(FileKind, EveryKindGivenToEveryWrongCommandNamesTheRightOne) {
  for (const Command& c : kCommands) {
    for (const Kind& k : kKinds) {
      if (k.name == c.takes) continue;
      const fs::path out = test::fresh_temp("file_kind", c.name);
      std::vector<std::string> args = {kCli, c.name, k.file};
      if (c.out) args.insert(args.end(), {"--out", out.string()});
      const test::Outcome o = test::run_cli(args);
      SCOPED_TRACE(c.name + " " + k.file);
      EXPECT_EQ(o.code, 2) << o.describe();
      const std::vector<std::string> lines = error_lines(o.err);
      ASSERT_EQ(lines.size(), 1U) << o.err;
      const std::string rule =
          fmt::format("is a {}, not a {}: run it with `fxsmc {} {} --out DIR` ({})", k.name,
                      c.takes, k.command, k.file, k.doc);
      EXPECT_EQ(lines[0].rfind("fxsmc: error: " + k.file + ": (file) = (keys ", 0), 0U) << lines[0];
      EXPECT_TRUE(lines[0].ends_with(") " + rule)) << lines[0] << "\nwanted: " << rule;
      EXPECT_FALSE(fs::exists(out)) << "wrote " << out;
    }
  }
}

TEST(FileKind, TheMessageListsTheKeysThatTellInFileOrder) {
  try {
    (void)parse_config("base = \"ffsmc.toml\"\nseed = 1\n[optimizer]\nalgorithm = \"cmaes\"\n",
                       "t.toml");
    FAIL() << "a tune spec parsed as a run configuration";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.violations().size(), 1U);
    EXPECT_EQ(e.violations()[0].message(),
              "t.toml: (file) = (keys base, seed, optimizer) is a tune spec, not a run "
              "configuration: run it with `fxsmc tune t.toml --out DIR` (docs/tuning.md)");
  }
}

/// The messages of a sweep spec (empty when it parses).
std::string sweep_errors(const std::string& text) {
  try {
    (void)parse_sweep_spec(text, "s.toml", FXSMC_SOURCE_DIR "/configs/paper");
  } catch (const ConfigError& e) {
    std::string s;
    for (const Violation& v : e.violations()) s += v.message() + "\n";
    return s;
  }
  return "";
}

TEST(FileKind, MostKeysDecideATieIsNoKind) {
  // A sweep spec with a stray run-configuration section stays a sweep spec: its key is listed.
  std::string e = sweep_errors("base = \"ffsmc.toml\"\nruns = 1\n[initial]\nx1 = 1.0\n");
  EXPECT_NE(e.find("s.toml: initial = "), std::string::npos) << e;
  EXPECT_NE(e.find("is not a sweep spec key (base, set, seed, runs, hf_share, [grid], [random])"),
            std::string::npos)
      << e;
  EXPECT_EQ(e.find("(file)"), std::string::npos) << e;
  // base and seed are a sweep's and a tune's keys alike: no kind, a valid sweep.
  EXPECT_EQ(sweep_errors("base = \"ffsmc.toml\"\nseed = 1\n"), "");
  // One key of each (a tie): no kind, the sweep lists the stranger.
  e = sweep_errors("base = \"ffsmc.toml\"\nmethod = \"ffsmc\"\n");
  EXPECT_EQ(e.find("(file)"), std::string::npos) << e;
  EXPECT_NE(e.find("method = 'ffsmc' is not a sweep spec key"), std::string::npos) << e;
  // More keys of a run configuration than of a sweep spec: a run configuration.
  e = sweep_errors("base = \"ffsmc.toml\"\nmethod = \"ffsmc\"\n[simulation]\nt_final = 1.0\n");
  EXPECT_NE(e.find("s.toml: (file) = (keys method, simulation) is a run configuration, not a "
                   "sweep spec: run it with `fxsmc simulate s.toml --out DIR` (docs/config.md)"),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace fxsmc
