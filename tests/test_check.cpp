// `fxsmc check`: the stated bounds eta, delta1, delta2 (Assumptions 1-2, eq. 9) against the run.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "fxsmc/io/config.hpp"
#include "fxsmc/study/check.hpp"
#include "fxsmc/study/run.hpp"
#include "support/compare.hpp"
#include "support/process.hpp"

namespace fxsmc {
namespace {

using namespace test;  // tests/support: kCli, kSrc, fs, the process and compare helpers

constexpr const char* kPaper = FXSMC_SOURCE_DIR "/configs/paper/ffsmc.toml";
constexpr const char* kPendulum = FXSMC_SOURCE_DIR "/configs/examples/user_pendulum.toml";
constexpr const char* kTwoLink = FXSMC_SOURCE_DIR "/configs/examples/two_link.toml";

fs::path temp_dir(const std::string& name) { return test::fresh_temp("check", name); }

/// Runs `fxsmc check CONFIG --out DIR ARGS...`; returns the outcome, check.json in `j`.
test::Outcome check(const std::string& config, const fs::path& out,
                    const std::vector<std::string>& args, nlohmann::json& j) {
  std::vector<std::string> a{kCli, "check", config, "--out", out.string()};
  a.insert(a.end(), args.begin(), args.end());
  test::Outcome o = run_cli(a);
  const std::string text = slurp((out / "check.json").string());
  j = text.empty() ? nlohmann::json() : nlohmann::json::parse(text);
  return o;
}

const nlohmann::json& entry(const nlohmann::json& j, const std::string& name, int joint = 1) {
  for (const auto& e : j["checks"]) {
    if (e["name"] == name && e["joint"] == joint) return e;
  }
  static const nlohmann::json kNone;
  ADD_FAILURE() << "no check named " << name << " for joint " << joint;
  return kNone;
}

/// The column `name` of a timeseries.csv.
std::vector<double> column(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) head.push_back(line);
  const auto at =
      static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  std::vector<double> v;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (std::size_t i = 0; i <= at && std::getline(ss, cell, ','); ++i) {
    }
    v.push_back(std::stod(cell));
  }
  return v;
}

}  // namespace

// A finding, tested as it is: the paper's own eta = 1 (Table 1) and |d'| <= 1.1 (interp-5) are
// exceeded in the initial transient (|x2| reaches 5.06 rad/s at t = 0.07 s); delta1, delta2 of
// eq. (36) hold.
TEST(Check, PaperCaseExceedsEtaAndTheDdotBoundInTheTransientOnly) {
  const fs::path out = temp_dir("paper");
  nlohmann::json j;
  const test::Outcome o = check(kPaper, out, {}, j);
  EXPECT_EQ(o.code, 4) << o.describe();
  EXPECT_NE(o.err.find("2 of 4 stated bounds violated along the run: eta, d_dot_bound"),
            std::string::npos)
      << o.err;
  EXPECT_NE(j["DIAGNOSTIC"].get<std::string>().find("true state"), std::string::npos);
  const auto& eta = entry(j, "eta");
  EXPECT_TRUE(eta["violated"].get<bool>());
  EXPECT_NEAR(eta["max_ratio"].get<double>(), 5.062, 1e-3);
  EXPECT_NEAR(eta["t_max"].get<double>(), 0.07, 1e-12);
  EXPECT_LT(eta["last_violation_t"].get<double>(), 0.5);
  EXPECT_TRUE(entry(j, "d_dot_bound")["violated"].get<bool>());
  EXPECT_LT(entry(j, "d_dot_bound")["last_violation_t"].get<double>(), 0.5);
  for (const char* k : {"delta1", "delta2"}) {
    EXPECT_FALSE(entry(j, k)["violated"].get<bool>()) << k;
    EXPECT_LE(entry(j, k)["max_ratio"].get<double>(), 1.0) << k;
  }
  fs::remove_all(out);
}

TEST(Check, PaperCaseWithBoundsThatCoverTheTransientHolds) {
  const fs::path out = temp_dir("paper_ok");
  nlohmann::json j;
  const test::Outcome o =
      check(kPaper, out, {"--set", "plant.eta=6", "--set", "plant.d_dot_bound=11"}, j);
  EXPECT_EQ(o.code, 0) << o.describe();
  ASSERT_EQ(j["checks"].size(), 4U);
  for (const auto& e : j["checks"]) {
    EXPECT_LT(e["max_ratio"].get<double>(), 1.0) << e.dump();
    EXPECT_EQ(e["violations"], 0) << e.dump();
    EXPECT_TRUE(e["first_violation"].is_null());
  }
  EXPECT_FALSE(j["violated"].get<bool>());
  fs::remove_all(out);
}

TEST(Check, TooSmallEtaIsReportedAsViolatedWithItsKey) {
  const fs::path out = temp_dir("eta");
  nlohmann::json j;
  const test::Outcome o = check(kPendulum, out, {"--set", "plant.eta=0.5"}, j);
  EXPECT_EQ(o.code, 4) << o.describe();
  EXPECT_NE(o.err.find("violated along the run: eta"), std::string::npos) << o.err;
  const auto& e = entry(j, "eta");
  EXPECT_EQ(e["key"], "plant.eta");
  EXPECT_TRUE(e["violated"].get<bool>());
  EXPECT_GT(e["violations"].get<long>(), 0);
  EXPECT_GT(e["max_ratio"].get<double>(), 1.0);
  ASSERT_TRUE(e["first_violation"].is_object());
  EXPECT_GT(e["first_violation"]["actual"].get<double>(), 0.5);
  EXPECT_EQ(e["first_violation"]["bound"].get<double>(), 0.5);
  EXPECT_TRUE(j["violated"].get<bool>());
  fs::remove_all(out);
}

TEST(Check, TooSmallDelta1IsReportedAsViolatedWithItsKey) {
  const fs::path out = temp_dir("delta1");
  nlohmann::json j;
  const test::Outcome o =
      check(kPendulum, out, {"--set", "plant.eta=7", "--set", "plant.delta1=\"0.001\""}, j);
  EXPECT_EQ(o.code, 4) << o.describe();
  EXPECT_NE(o.err.find("delta1"), std::string::npos) << o.err;
  const auto& e = entry(j, "delta1");
  EXPECT_EQ(e["key"], "plant.delta1");
  EXPECT_TRUE(e["violated"].get<bool>());
  EXPECT_FALSE(entry(j, "eta")["violated"].get<bool>());
  fs::remove_all(out);
}

// max |x2| / eta and max |f(x^) - f(x)| / delta1 recomputed from simulate's timeseries.csv.
TEST(Check, RatiosMatchAnIndependentComputationFromTheTimeseries) {
  const fs::path sim = temp_dir("sim");
  const fs::path out = temp_dir("ratio");
  // plant.eta = 7: the example's eta = 2 is exceeded in the transient (|x2| reaches 6.24).
  const test::Outcome s =
      run_cli({kCli, "simulate", kPendulum, "--out", sim.string(), "--set", "plant.eta=7"});
  ASSERT_EQ(s.code, 0) << s.describe();
  const std::string csv = slurp((sim / "timeseries.csv").string());
  const std::vector<double> t = column(csv, "t"), x2 = column(csv, "x2"),
                            xh2 = column(csv, "xhat2");
  ASSERT_EQ(t.size(), 6001U);
  double eta_max = 0.0, eta_t = 0.0, d1_max = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (std::abs(x2[k]) / 7.0 > eta_max) {
      eta_max = std::abs(x2[k]) / 7.0;
      eta_t = t[k];
    }
    // f = -(B/J) x2 - (MGL/J) sin x1, delta1 = (B/J)(|x^2| + 2): B/J cancels.
    d1_max = std::max(d1_max, std::abs(xh2[k] - x2[k]) / (std::abs(xh2[k]) + 2.0));
  }
  nlohmann::json j;
  const test::Outcome o = check(kPendulum, out, {"--set", "plant.eta=7"}, j);
  EXPECT_EQ(o.code, 0) << o.describe();
  EXPECT_NEAR(entry(j, "eta")["max_ratio"].get<double>(), eta_max, 1e-12);
  EXPECT_DOUBLE_EQ(entry(j, "eta")["t_max"].get<double>(), eta_t);
  EXPECT_NEAR(entry(j, "delta1")["max_ratio"].get<double>(), d1_max, 1e-12);
  EXPECT_EQ(entry(j, "eta")["samples"].get<long>(), 6001);
  EXPECT_EQ(entry(j, "delta2")["samples"].get<long>(), 6000);  // a backward difference
  fs::remove_all(sim);
  fs::remove_all(out);
}

// delta2 bounds the derivative of f(t,x^) - f(t,x); for f = theta1 x2 + theta2 sin x1 that is
// theta1 (x^2' - x2'), here by a backward difference of the library's own log.
TEST(Check, Delta2ComparesTheDerivativeOfTheModelGap) {
  RunConfig cfg = load_config(kPaper, {"simulation.t_final=1"});
  const CheckReport r = check_assumptions(cfg);
  const RunOutput run = fxsmc::run(cfg);
  const auto& log = run.sim.log;
  double worst = 0.0;
  for (std::size_t k = 1; k < log.size(); ++k) {
    const double gap =
        -2.0 * ((log[k].xhat2 - log[k].x2) - (log[k - 1].xhat2 - log[k - 1].x2)) / cfg.sim.step;
    const double d2 = 2.0 * (std::abs(1e-4 * log[k].xhat2) + 2.0 * (std::abs(log[k].xhat2) + 1.0) +
                             1.1);  // eq. (36)
    worst = std::max(worst, std::abs(gap) / d2);
  }
  ASSERT_EQ(r.checks.size(), 4U);
  EXPECT_EQ(r.checks[2].name, "delta2");
  EXPECT_NEAR(r.checks[2].max_ratio, worst, 1e-9 * worst);
}

TEST(Check, SampledModeDifferencesOverTheControllerPeriod) {
  const fs::path out = temp_dir("sampled");
  nlohmann::json j;
  const test::Outcome o = check(kPaper, out,
                                {"--set", "simulation.controller_mode=\"sampled\"", "--set",
                                 "simulation.sample_time=0.002", "--set", "simulation.t_final=2"},
                                j);
  ASSERT_TRUE(j.is_object()) << o.describe();
  EXPECT_EQ(j["controller_mode"], "sampled");
  EXPECT_EQ(j["difference_lag_steps"], 2);
  EXPECT_EQ(o.code, j["violated"].get<bool>() ? 4 : 0) << o.describe();
  EXPECT_EQ(entry(j, "delta2")["samples"].get<long>(), 1999);
  fs::remove_all(out);
}

TEST(Check, TwoLinkIsCheckedPerJoint) {
  const fs::path out = temp_dir("two_link");
  nlohmann::json j;
  const test::Outcome o = check(kTwoLink, out, {"--set", "simulation.t_final=1"}, j);
  ASSERT_TRUE(j.is_object()) << o.describe();
  EXPECT_EQ(j["checks"].size(), 8U);
  EXPECT_EQ(entry(j, "eta", 2)["key"], "plant.eta[1]");
  EXPECT_EQ(entry(j, "d_dot_bound", 1)["key"], "plant.d_dot_bound[0]");
  EXPECT_EQ(o.code, j["violated"].get<bool>() ? 4 : 0) << o.describe();
  fs::remove_all(out);
}

// URDF robots are checked per joint with their controllers' models (UrdfJointModel): the
// two-link URDF with the fixed model is the hand-written arm's run (1e-11, docs/robots.md), so
// every ratio equals the hand-written arm's check to 1e-6 relative (the runs' difference, ~1e-11,
// enters the differenced delta2 and d' checks amplified by 1/h); the keys are the URDF's, and a
// delta1 given as an expression is named as such.
TEST(Check, UrdfRobotIsCheckedPerJointLikeTheHandWrittenArm) {
  const fs::path out = temp_dir("urdf"), ref = temp_dir("urdf_ref");
  nlohmann::json j, k;
  const test::Outcome o = check(FXSMC_SOURCE_DIR "/configs/robots/two_link.toml", out,
                                {"--set", "simulation.t_final=1"}, j);
  ASSERT_TRUE(j.is_object()) << o.describe();
  (void)check(kTwoLink, ref, {"--set", "simulation.t_final=1"}, k);
  ASSERT_TRUE(k.is_object());
  ASSERT_EQ(j["checks"].size(), k["checks"].size());
  for (std::size_t i = 0; i < j["checks"].size(); ++i) {
    const double a = j["checks"][i]["max_ratio"].get<double>();
    const double b = k["checks"][i]["max_ratio"].get<double>();
    EXPECT_NEAR(a, b, 1e-6 * std::abs(b))
        << j["checks"][i]["name"] << " joint " << j["checks"][i]["joint"];
    EXPECT_EQ(j["checks"][i]["violations"], k["checks"][i]["violations"]);
  }
  EXPECT_EQ(entry(j, "eta", 2)["key"], "plant.eta[1]");
  EXPECT_EQ(j["plant"], "urdf");
  nlohmann::json g;
  (void)check(FXSMC_SOURCE_DIR "/configs/robots/two_link.toml", temp_dir("urdf_given"),
              {"--set", "simulation.t_final=1", "--set", "plant.delta1=[\"100\", \"100\"]"}, g);
  ASSERT_TRUE(g.is_object());
  EXPECT_EQ(entry(g, "delta1", 2)["key"], "plant.delta1[1]");
  EXPECT_FALSE(entry(g, "delta1", 1)["violated"].get<bool>());
  EXPECT_DOUBLE_EQ(entry(g, "delta1", 1)["bound_at_max"].get<double>(), 100.0);
  fs::remove_all(out);
  fs::remove_all(ref);
}

// A diverged run is checked on its samples before the bad one; the divergence is reported too.
TEST(Check, DivergedRunIsCheckedUpToTheBadSample) {
  const fs::path out = temp_dir("diverged");
  nlohmann::json j;
  const test::Outcome o = check(FXSMC_SOURCE_DIR "/configs/examples/unstable.toml", out, {}, j);
  EXPECT_EQ(o.code, 4) << o.describe();
  EXPECT_NE(o.err.find("diverged at t = 0.24 s"), std::string::npos) << o.err;
  EXPECT_NE(j["status"].get<std::string>().find("diverged"), std::string::npos);
  EXPECT_EQ(entry(j, "eta")["samples"].get<long>(), 12);  // t = 0 .. 0.22 s, h = 0.02 s
  EXPECT_EQ(entry(j, "delta2")["samples"].get<long>(), 11);
  fs::remove_all(out);
}

TEST(Check, BadConfigurationExitsTwoAndWritesNothing) {
  const fs::path out = temp_dir("bad");
  nlohmann::json j;
  const test::Outcome o = check(kPendulum, out, {"--set", "plant.eta=-1"}, j);
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_NE(o.err.find("fxsmc: error:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("plant.eta"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace fxsmc
