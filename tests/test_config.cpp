#include "fxsmc/io/config.hpp"

#include <cctype>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fxsmc/core/error.hpp"

namespace fxsmc {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::string kPaper = std::string(FXSMC_SOURCE_DIR) + "/configs/paper/ffsmc.toml";

TEST(Config, PaperFilesHoldTable1) {
  const RunConfig f = load_config(kPaper);
  EXPECT_EQ(f.controller.method, Method::kFfsmc);
  EXPECT_EQ(f.controller.gains.a, (std::array<double, 4>{7, 7, 30, 10}));
  EXPECT_EQ(f.controller.gains.p, (std::array<int, 4>{101, 101, 101, 101}));
  EXPECT_DOUBLE_EQ(f.sim.step, 1e-3);
  EXPECT_DOUBLE_EQ(f.initial.x1, 2.0);
  EXPECT_DOUBLE_EQ(f.initial.x2, -1.0);
  const RunConfig o = load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/ofsmc.toml");
  EXPECT_EQ(o.controller.gains.a, (std::array<double, 4>{35, 35, 30, 10}));
  EXPECT_EQ(o.controller.gains.iota, (std::array<double, 2>{1, 1}));
  const RunConfig t = load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/ftsmc.toml");
  EXPECT_EQ(t.controller.gains.a, (std::array<double, 4>{14, 14, 30, 10}));
}

TEST(Config, OverridesApply) {
  const RunConfig c =
      load_config(kPaper, {"gains.a=[1,2,3,4]", "simulation.t_final=20", "method=ftsmc"});
  EXPECT_EQ(c.controller.gains.a, (std::array<double, 4>{1, 2, 3, 4}));
  EXPECT_DOUBLE_EQ(c.sim.t_final, 20.0);
  EXPECT_EQ(c.controller.method, Method::kFtsmc);
}

struct Bad {
  std::string set;
  std::string expect;
};
class InvalidParameter : public ::testing::TestWithParam<Bad> {};

TEST_P(InvalidParameter, GivesAClearErrorNamingTheKey) {
  const Bad b = GetParam();
  EXPECT_THAT([&] { (void)load_config(kPaper, {b.set}); },
              ThrowsMessage<ConfigError>(HasSubstr(b.expect)));
}

INSTANTIATE_TEST_SUITE_P(
    Rules, InvalidParameter,
    ::testing::Values(
        Bad{"gains.p=[100,101,101,101]", "gains.p[0] = 100 must be odd"},
        Bad{"gains.q=[103,103,103,102]", "gains.q[3] = 102 must be odd"},
        Bad{"gains.p=[105,101,101,101]", "gains.p[0] = 105 must satisfy 0 < p < q"},
        Bad{"gains.m=[211,105,105,105]", "gains.m[0] = 211 must satisfy 0 < n < m < 2n"},
        Bad{"gains.m=[101,105,105,105]", "gains.m[0] = 101 must satisfy 0 < n < m < 2n"},
        Bad{"gains.beta1=1.0", "gains.beta1 = 1 must satisfy 0 < beta1 < 1"},
        Bad{"gains.beta1=0", "gains.beta1 = 0 must satisfy 0 < beta1 < 1"},
        Bad{"gains.beta2=1.0", "gains.beta2 = 1 must satisfy beta2 > 1"},
        Bad{"gains.a=[7,0,30,10]", "gains.a[1] = 0 must be positive"},
        Bad{"gains.b=[7,7,-1,10]", "gains.b[2] = -1 must be positive"},
        Bad{"gains.c=[1,1,1,1,0]", "gains.c[4] = 0 must be positive"},
        Bad{"gains.iota=[0.1,-0.1]", "gains.iota[1] = -0.1 must be positive"},
        Bad{"gains.r=[0,0.1]", "gains.r[0] = 0 must be positive"},
        Bad{"gains.a=[7,7,30]", "gains.a = [ 7, 7, 30 ] must have exactly 4 elements"},
        Bad{"simulation.step=0", "simulation.step = 0 must be positive"},
        Bad{"simulation.step=-0.001", "simulation.step = -0.001 must be positive"},
        Bad{"simulation.step=0.0007", "must divide t_final - t0"},
        Bad{"simulation.t_final=0", "simulation.t_final = 0 must be greater than"},
        Bad{"simulation.integrator=\"ode45\"", "must be one of \"rk4\" | \"euler\""},
        Bad{"simulation.derivatives=\"magic\"", "must be one of \"backward-difference\""},
        Bad{"plant.eta=0", "plant.eta = 0 must be positive"},
        Bad{"plant.J=0", "plant.J = 0 must be positive"},
        Bad{"method=\"pid\"", "method = \"pid\" must be one of"},
        Bad{"gains.beta1=\"half\"", "gains.beta1 = \"half\" must be a number"},
        Bad{"gains.p=[101.5,101,101,101]", "gains.p[0] = 101.5 must be an integer"},
        Bad{"initial.x1=nan", "initial.x1 = nan must be a finite number"},
        Bad{"gains.alpha=3", "gains.alpha = 3 is not a known key (did you mean \"gains.a\"?)"}),
    [](const ::testing::TestParamInfo<Bad>& i) {
      std::string n = i.param.set.substr(0, i.param.set.find('='));
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n + "_" + std::to_string(i.index);
    });

TEST(Config, AllViolationsAreReportedAtOnce) {
  try {
    (void)load_config(kPaper, {"gains.p=[100,101,101,101]", "gains.beta1=2", "simulation.step=0"});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.violations().size(), 3u);
    EXPECT_THAT(e.what(), HasSubstr(kPaper + ": gains.p[0] = 100 must be odd"));
  }
}

TEST(Config, SyntaxErrorNamesLineAndColumn) {
  EXPECT_THAT([] { (void)parse_config("method = \"ffsmc\"\n[gains\n", "bad.toml"); },
              ThrowsMessage<ConfigError>(HasSubstr("bad.toml: (syntax) = line 2")));
}

TEST(Config, MissingFile) {
  EXPECT_THAT([] { (void)load_config("/nonexistent/x.toml"); },
              ThrowsMessage<ConfigError>(HasSubstr("cannot be opened")));
}

}  // namespace
}  // namespace fxsmc
