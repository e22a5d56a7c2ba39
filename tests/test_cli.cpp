// End-to-end checks of the fxsmc binary: exit codes, output files, nothing written on bad input.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/compare.hpp"

namespace fxsmc {
namespace {

using namespace test;  // tests/support: kCli, kSrc, fs, the process and compare helpers

fs::path temp_dir(const std::string& name) { return test::fresh_temp("cli", name); }

TEST(Cli, SimulateWritesTimeseriesAndMetrics) {
  const fs::path out = temp_dir("sim");
  ASSERT_EQ(shell(kCli + " simulate " + kSrc + "/configs/paper/ffsmc.toml --out " + out.string() +
                  " --set simulation.t_final=2 > /dev/null"),
            0);
  const std::string csv = slurp((out / "timeseries.csv").string());
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,x1,x2,x1d,x2d,xhat1,xhat11,xhat2,d,dhat,dtilde,u,u1,e1,e2,ehat1,ehat2,xtilde1,"
            "xtilde2,s1,s2,"
            "sigma,Z,xi,u_cmd,x1_meas");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2002);  // header + 2001 samples
  const auto m = nlohmann::json::parse(slurp((out / "metrics.json").string()));
  for (const char* k : {"ISV_u", "IAE_e1", "IAE_e2", "IAE_ehat1", "IAE_ehat2", "IAE_xtilde1",
                        "IAE_xtilde2", "IAE_Z", "convergence", "bounds"}) {
    EXPECT_TRUE(m.contains(k)) << k;
  }
  EXPECT_TRUE(m["bounds"].contains("T1"));
  EXPECT_EQ(m["status"], "ok");
  fs::remove_all(out);
}

TEST(Cli, InvalidConfigExitsTwoAndWritesNothing) {
  const fs::path out = temp_dir("bad");
  const fs::path cfg = fs::temp_directory_path() / "fxsmc_bad_cfg.toml";
  { std::ofstream(cfg) << "method = \"ffsmc\"\n[gains]\np = [100, 101, 101, 101]\n"; }
  EXPECT_EQ(shell(kCli + " validate " + cfg.string() + " 2> /dev/null"), 2);
  EXPECT_EQ(shell(kCli + " simulate " + cfg.string() + " --out " + out.string() + " 2> " +
                  out.string() + ".err"),
            2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(slurp(out.string() + ".err").find("gains.p[0] = 100 must be odd"), std::string::npos);
  fs::remove(cfg);
  fs::remove(out.string() + ".err");
}

TEST(Cli, DivergedRunExitsThreeAndKeepsPartialOutput) {
  const fs::path out = temp_dir("div");
  EXPECT_EQ(
      shell(kCli + " simulate " + kSrc + "/configs/paper/ofsmc.toml --out " + out.string() +
            " --set simulation.integrator='\"euler\"' --set simulation.step=0.05 > /dev/null 2>&1"),
      3);
  const auto m = nlohmann::json::parse(slurp((out / "metrics.json").string()));
  EXPECT_EQ(m["status"], "diverged");
  EXPECT_TRUE(m["partial"].get<bool>());
  fs::remove_all(out);
}

TEST(Cli, ReproduceWritesTable2AndPrintsBothTables) {
  const fs::path out = temp_dir("rep");
  ASSERT_EQ(shell("cd " + kSrc + " && " + kCli + " reproduce --out " + out.string() +
                  " --tf 2 --no-figures > " + out.string() + ".log"),
            0);
  const std::string log = slurp(out.string() + ".log");
  EXPECT_NE(log.find("Table 2"), std::string::npos);
  EXPECT_NE(log.find("Convergence times"), std::string::npos);
  EXPECT_NE(log.find("paper"), std::string::npos);
  const auto t = nlohmann::json::parse(slurp((out / "table2.json").string()));
  for (const char* m : {"ffsmc", "ftsmc", "ofsmc"}) {
    EXPECT_TRUE(t[m].contains("ISV_u")) << m;
    EXPECT_TRUE(fs::exists(out / m / "metrics.json")) << m;
  }
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

TEST(Cli, BoundsPrintsTheParts) {
  const fs::path log = temp_dir("bounds");
  ASSERT_EQ(shell(kCli + " bounds " + kSrc + "/configs/paper/ffsmc.toml > " + log.string()), 0);
  const std::string s = slurp(log.string());
  EXPECT_NE(s.find("omega1 = min(r1, c2, c3, iota1) = 0.0001"), std::string::npos);
  EXPECT_NE(s.find("T = T1 + T2"), std::string::npos);
  fs::remove(log);
}

// DART and pagmo are modules loaded on first use (core/module.hpp): the CLI does not link them,
// a run that needs a missing module is a configuration error naming it and where it was looked
// for, and the runs that do not need them are unaffected.
TEST(Cli, HeavyBackEndsAreModulesNotLinkedIn) {
  const fs::path out = temp_dir("ldd");
  ASSERT_EQ(shell("ldd " + kCli + " > " + out.string()), 0);
  const std::string libs = slurp(out.string());
  EXPECT_EQ(libs.find("libdart"), std::string::npos) << libs;
  EXPECT_EQ(libs.find("libpagmo"), std::string::npos) << libs;
  fs::remove(out);
}

TEST(Cli, AMissingModuleIsAClearErrorOfTheRunThatNeedsIt) {
  const fs::path err = temp_dir("nomodule");
  const std::string env =
      "FXSMC_MODULE_DIR=" + (fs::temp_directory_path() / "fxsmc_no_modules").string();
  EXPECT_EQ(shell(env + " " + kCli + " validate " + kSrc + "/configs/robots/two_link.toml 2> " +
                  err.string()),
            2);
  const std::string e = slurp(err.string());
  EXPECT_NE(e.find("plant.model = \"urdf\""), std::string::npos) << e;
  EXPECT_NE(e.find("fxsmc_urdf.so was not found (looked in: "), std::string::npos) << e;
  EXPECT_NE(e.find("fxsmc_no_modules"), std::string::npos) << e;
  EXPECT_EQ(shell(env + " " + kCli + " tune " + kSrc + "/tests/data/tune_small.toml --out " +
                  (err.string() + ".d") + " 2> " + err.string()),
            2);
  const std::string t = slurp(err.string());
  EXPECT_NE(t.find("fxsmc_pagmo.so was not found"), std::string::npos) << t;
  EXPECT_FALSE(fs::exists(err.string() + ".d"));
  // the paper's run needs neither module
  EXPECT_EQ(shell(env + " " + kCli + " validate " + kSrc + "/configs/paper/ffsmc.toml > /dev/null"),
            0);
  fs::remove(err);
}

}  // namespace
}  // namespace fxsmc
