// The corpus of broken configurations (tests/data/bad_configs/*.toml, issue 7): each file's first
// line says the rule it breaks and a substring its message must contain. `fxsmc validate` and
// `fxsmc simulate --out` must both exit 2 (not a signal), print that message naming the file,
// and create no output folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/compare.hpp"
#include "support/process.hpp"

namespace fxsmc {
namespace {

using namespace test;  // tests/support: kCli, kSrc, fs, the process and compare helpers

const fs::path kCorpus = fs::path(FXSMC_SOURCE_DIR) / "tests/data/bad_configs";

std::vector<std::string> corpus() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kCorpus)) {
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// "# breaks: RULE | expect: SUBSTRING" on the first line.
std::string expected_message(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string first;
  std::getline(in, first);
  const std::string tag = "| expect: ";
  const auto at = first.find(tag);
  return at == std::string::npos ? std::string() : first.substr(at + tag.size());
}

fs::path out_dir(const std::string& name) {
  return fs::temp_directory_path() / ("fxsmc_badcfg_" + name + "_" + std::to_string(::getpid()));
}

void expect_rejected(const Outcome& o, const std::string& file, const std::string& expect) {
  EXPECT_TRUE(o.exited) << "crashed: " << o.describe();
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_NE(o.err.find(file + ": "), std::string::npos) << "message does not name the file\n"
                                                        << o.err;
  EXPECT_NE(o.err.find(expect), std::string::npos) << "expected \"" << expect << "\" in\n" << o.err;
  EXPECT_NE(o.err.find("nothing was run or written"), std::string::npos) << o.err;
}

class BadConfig : public ::testing::TestWithParam<std::string> {};

TEST_P(BadConfig, ValidateAndSimulateRejectItWithItsMessage) {
  const fs::path file = kCorpus / (GetParam() + ".toml");
  const std::string expect = expected_message(file);
  ASSERT_FALSE(expect.empty()) << file << ": first line must be \"# breaks: ... | expect: ...\"";

  expect_rejected(run_cli({kCli, "validate", file.string()}), file.string(), expect);

  const fs::path out = out_dir(GetParam());
  fs::remove_all(out);
  expect_rejected(run_cli({kCli, "simulate", file.string(), "--out", out.string()}), file.string(),
                  expect);
  EXPECT_FALSE(fs::exists(out)) << "an output folder was created for a rejected configuration";
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadConfig, ::testing::ValuesIn(corpus()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

TEST(BadConfigCorpus, HasAtLeastFortyFiles) { EXPECT_GE(corpus().size(), 40u); }

TEST(BadConfigCorpus, ValidateAndSimulatePrintTheSameErrors) {
  const fs::path file = kCorpus / "p_even.toml";
  const fs::path out = out_dir("same");
  const Outcome v = run_cli({kCli, "validate", file.string()});
  const Outcome s = run_cli({kCli, "simulate", file.string(), "--out", out.string()});
  EXPECT_EQ(v.err, s.err);
  EXPECT_FALSE(fs::exists(out));
}

TEST(BadConfigCorpus, ZeroByteFileIsRejected) {
  const fs::path file =
      fs::temp_directory_path() / ("fxsmc_empty_" + std::to_string(::getpid()) + ".toml");
  { std::ofstream(file, std::ios::binary | std::ios::trunc); }
  ASSERT_EQ(fs::file_size(file), 0u);
  expect_rejected(run_cli({kCli, "validate", file.string()}), file.string(),
                  "(file) = (empty) has no settings");
  fs::remove(file);
}

TEST(BadConfigCorpus, AllViolationsOfOneFileAreReportedTogether) {
  const fs::path file =
      fs::temp_directory_path() / ("fxsmc_many_" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream(file)
        << "method = \"ffsmc\"\n[simulation]\nstep = 0\n[gains]\np = [100, 101, 101, 101]\n"
           "beta1 = 2\nalpha = 1\n";
  }
  const Outcome o = run_cli({kCli, "validate", file.string()});
  EXPECT_EQ(o.code, 2) << o.describe();
  for (const char* m :
       {"simulation.step = 0 must be positive", "gains.p[0] = 100 must be odd",
        "gains.beta1 = 2 must satisfy 0 < beta1 < 1", "gains.alpha = 1 is not a known key"}) {
    EXPECT_NE(o.err.find(m), std::string::npos) << m << "\n" << o.err;
  }
  EXPECT_NE(o.err.find("4 problems found"), std::string::npos) << o.err;
  fs::remove(file);
}

/// Broken command lines (--set) behave like broken files.
struct BadSet {
  std::string set;
  std::string expect;
};
class BadOverride : public ::testing::TestWithParam<BadSet> {};

TEST_P(BadOverride, IsRejectedWithItsMessage) {
  const std::string cfg = std::string(FXSMC_SOURCE_DIR) + "/configs/paper/ffsmc.toml";
  const Outcome o = run_cli({kCli, "validate", cfg, "--set", GetParam().set});
  EXPECT_TRUE(o.exited) << o.describe();
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_NE(o.err.find(GetParam().expect), std::string::npos) << o.err;
}

INSTANTIATE_TEST_SUITE_P(
    CommandLine, BadOverride,
    ::testing::Values(BadSet{"gains.p", "--set = \"gains.p\" must have the form key=value"},
                      BadSet{"=3", "must have the form key=value"},
                      BadSet{"gains.a.x=1", "descends into \"a\", which is not a table"},
                      BadSet{"gains..a=1", "has an empty key component"},
                      // A malformed value is an error of --set, not a string in the file.
                      BadSet{"simulation.step=fast",
                             "--set simulation.step = fast is not a valid value: simulation.step "
                             "takes a finite number"},
                      BadSet{"simulation.t_final=1e999",
                             "--set simulation.t_final = 1e999 is not a valid value: "
                             "simulation.t_final takes a finite number"},
                      BadSet{"gains.a=[7,7,30",
                             "--set gains.a = [7,7,30 is not a valid value: gains.a takes an "
                             "array of 4 finite numbers (Error while parsing array"},
                      BadSet{"gains.a[4]=1",
                             "--set gains.a[4] = 1 is out of range: gains.a has 4 elements "
                             "(indices 0 to 3)"},
                      BadSet{"gains.beta1[0]=1",
                             "--set gains.beta1[0] = 1 addresses an element, but gains.beta1 is "
                             "not an array (it takes a finite number)"},
                      BadSet{"gains.a[x]=1",
                             "--set gains.a[x] = 1 has an index that is not a non-negative "
                             "integer"},
                      BadSet{"gain.a=[1,2,3,4]",
                             "gain = {table} is not a known section (did you mean \"gains\"?)"}));

}  // namespace
}  // namespace fxsmc
