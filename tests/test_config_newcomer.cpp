// Issue 13 (items 1, 6, 8, 11): what a new user trips on in configurations and sweep specs —
// a missing [reference] for an own plant, the metrics.json echo, keys of another model, a spec
// given to the wrong command, element addressing in sweeps, a non-finite expression mid-run.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/json.hpp"
#include "fxsmc/io/schema.hpp"
#include "fxsmc/study/run.hpp"
#include "fxsmc/study/sweep.hpp"
#include "support/compare.hpp"
#include "support/process.hpp"

namespace fxsmc {
namespace {

using namespace test;  // tests/support: kCli, kSrc, fs, the process and compare helpers

const std::string kPaper = FXSMC_SOURCE_DIR "/configs/paper/ffsmc.toml";

fs::path temp(const std::string& name) { return test::fresh_temp("newcomer", name); }

/// Every message of parsing `text` (empty when it parses).
std::vector<std::string> messages(const std::string& text,
                                  const std::vector<std::string>& sets = {}) {
  try {
    (void)parse_config(text, "t.toml", sets);
  } catch (const ConfigError& e) {
    std::vector<std::string> m;
    for (const Violation& v : e.violations()) m.push_back(v.message());
    return m;
  }
  return {};
}

std::string joined(const std::vector<std::string>& m) {
  std::string s;
  for (const std::string& x : m) s += x + "\n";
  return s;
}

const std::string kExprPlant =
    "method = \"ffsmc\"\n[simulation]\nt_final = 1.0\n[plant]\nmodel = \"expression\"\n"
    "f = \"-2*x2 - 10*sin(x1)\"\ng = \"1\"\nd = \"0\"\ndelta1 = \"2*(abs(xhat2) + 1)\"\n"
    "delta2 = \"2*(abs(xhat2) + 1)\"\n";
const std::string kExprReference =
    "[reference]\nmodel = \"expression\"\nx1d = \"cos(t)\"\nx2d = \"-sin(t)\"\n"
    "x2d_dot = \"-cos(t)\"\n";

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// ---- item 1: required keys, the echo of every value used ----

TEST(NewcomerConfig, ExpressionPlantWithoutReferenceIsAnErrorNamingTheKeys) {
  const std::vector<std::string> m = messages(kExprPlant);
  ASSERT_EQ(m.size(), 1U) << joined(m);
  EXPECT_NE(m[0].find("t.toml: reference.model = (missing) is required when plant.model = "
                      "\"expression\""),
            std::string::npos)
      << m[0];
  for (const char* k : {"reference.x1d", "reference.x2d", "reference.x2d_dot", "\"paper\""})
    EXPECT_NE(m[0].find(k), std::string::npos) << k << " in " << m[0];
  // Saying which reference runs is enough, the paper's included.
  EXPECT_EQ(parse_config(kExprPlant + "[reference]\nmodel = \"paper\"\n", "t.toml").reference_kind,
            ReferenceKind::kPaper);
  EXPECT_EQ(parse_config(kExprPlant + kExprReference, "t.toml").reference_kind,
            ReferenceKind::kExpression);
  // The manipulator keeps eq. (35) as its default reference.
  EXPECT_TRUE(messages("method = \"ffsmc\"\n").empty());
}

TEST(NewcomerConfig, ReferencePageSaysTheReferenceIsRequiredForAnExpressionPlant) {
  const std::string md = config_reference_markdown();
  const auto row =
      md.find("| `reference.model` | one of `\"paper\"`, `\"expression\"` |  | required");
  EXPECT_NE(row, std::string::npos) << md;
  const ConfigKey* k = find_key("reference.model", parse_config(kExprPlant + kExprReference, "t"));
  ASSERT_NE(k, nullptr);
  EXPECT_FALSE(k->required.empty());
}

TEST(NewcomerConfig, MetricsJsonEchoesEveryKeyUsedAndListsTheDefaults) {
  const fs::path dir = temp("echo");
  fs::create_directories(dir);
  const fs::path cfg = dir / "own.toml";
  write(cfg, kExprPlant + kExprReference);
  const fs::path out = dir / "out";
  const auto o = run_cli({kCli, "simulate", cfg.string(), "--out", out.string(), "--set",
                          "simulation.t_final=0.05", "--set", "gains.a[0]=14"});
  ASSERT_EQ(o.code, 0) << o.describe();
  const nlohmann::json run = nlohmann::json::parse(slurp((out / "metrics.json").string()))["run"];
  const RunConfig c = load_config(cfg.string(), {"simulation.t_final=0.05", "gains.a[0]=14"});
  // Every key of the schema that applies, with the value that ran (one mapping: the schema).
  for (const ConfigKey& k : config_keys()) {
    if (!applies(k, c) || !k.alias_of.empty()) continue;
    std::string pointer = "/" + std::string(k.name);
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    ASSERT_TRUE(run.contains(nlohmann::json::json_pointer(pointer))) << k.name;
    if (k.type != KeyType::kConstants) {
      EXPECT_EQ(run[nlohmann::json::json_pointer(pointer)], to_json(k.get(c))) << k.name;
    }
  }
  EXPECT_EQ(run["reference"]["model"], "expression");
  EXPECT_EQ(run["reference"]["x1d"], "cos(t)");
  EXPECT_EQ(run["gains"]["a"], (nlohmann::json{14.0, 7.0, 30.0, 10.0}));
  // "defaults": the keys the file and --set did not give.
  ASSERT_TRUE(run.contains("defaults")) << run.dump(1);
  const auto has = [&](const char* k) {
    return std::find(run["defaults"].begin(), run["defaults"].end(), k) != run["defaults"].end();
  };
  for (const char* k : {"simulation.step", "simulation.integrator", "initial.x1", "plant.eta",
                        "gains.b", "measurement.noise", "actuator.u_max", "levant.order"})
    EXPECT_TRUE(has(k)) << k;
  for (const char* k :
       {"method", "plant.model", "plant.f", "reference.x1d", "simulation.t_final", "gains.a"})
    EXPECT_FALSE(has(k)) << k;
  fs::remove_all(dir);
}

// ---- item 8: keys of another model, a spec given to the wrong command ----

TEST(NewcomerConfig, KeysOfAnotherPlantModelGiveOneMessageNamingTheModel) {
  const std::vector<std::string> m = messages(
      "method = \"ffsmc\"\n[plant]\nf = \"-x1\"\ng = \"1\"\nd = \"0\"\ndelta1 = \"0\"\n"
      "delta2 = \"0\"\n");
  ASSERT_EQ(m.size(), 1U) << joined(m);
  EXPECT_NE(m[0].find("plant.d, plant.delta1, plant.delta2, plant.f and plant.g = (5 keys) "
                      "belong to plant.model = \"expression\", but this configuration has "
                      "plant.model = \"manipulator\" (the default)"),
            std::string::npos)
      << m[0];
  EXPECT_EQ(m[0].find("did you mean"), std::string::npos) << m[0];
  // Two-link keys and sections on the manipulator, --set included.
  const std::string two = joined(messages(
      "method = \"ffsmc\"\n[plant]\nm = [1.0, 1.0]\n[joint1.gains]\na = [7.0, 7.0, 30.0, 10.0]\n",
      {"plant.gravity=9.81"}));
  EXPECT_NE(two.find("plant.gravity and plant.m = (2 keys) belong to "
                     "plant.model = \"two-link\""),
            std::string::npos)
      << two;
  // [jointN.gains] are every multi-joint plant's (issue 29: a URDF robot's too).
  EXPECT_NE(two.find("joint1.gains.a = (given) belongs to plant.model = \"two-link\" or "
                     "\"urdf\""),
            std::string::npos)
      << two;
  // A key of the paper reference with an expression reference.
  const std::string ref =
      joined(messages(kExprPlant + kExprReference + "amplitude = 2.0\nomega = 3.0\n"));
  EXPECT_NE(ref.find("reference.amplitude and reference.omega = (2 keys) belong to "
                     "reference.model = \"paper\", but this configuration has reference.model = "
                     "\"expression\""),
            std::string::npos)
      << ref;
  // A real typo still gets its suggestion.
  EXPECT_NE(joined(messages("method = \"ffsmc\"\n[plant]\nJJ = 1.0\n")).find("did you mean"),
            std::string::npos);
}

TEST(NewcomerCli, SweepGivenARunConfigurationOrASettleSpecSaysSo) {
  const fs::path out = temp("sweep_cfg");
  auto o = run_cli({kCli, "sweep", kPaper, "--out", out.string()});
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_NE(o.err.find("is a run configuration, not a sweep spec: run it with `fxsmc simulate"),
            std::string::npos)
      << o.err;
  EXPECT_EQ(o.err.find("beta1 = 0.5"), std::string::npos) << "dumps the [gains] table\n" << o.err;
  EXPECT_EQ(o.err.find("problems found"), std::string::npos) << o.err;
  o = run_cli(
      {kCli, "sweep", FXSMC_SOURCE_DIR "/configs/sweeps/settle.toml", "--out", out.string()});
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_NE(o.err.find("is a settle spec, not a sweep spec: run it with `fxsmc settle"),
            std::string::npos)
      << o.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(NewcomerCli, SettleGivenARunConfigurationOrASweepSpecSaysSo) {
  const fs::path out = temp("settle_cfg");
  auto o = run_cli({kCli, "settle", kPaper, "--out", out.string()});
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_NE(o.err.find("is a run configuration, not a settle spec: run it with `fxsmc simulate"),
            std::string::npos)
      << o.err;
  EXPECT_EQ(o.err.find("is not a settle spec key"), std::string::npos) << "lists its keys\n"
                                                                       << o.err;
  o = run_cli(
      {kCli, "settle", FXSMC_SOURCE_DIR "/tests/data/sweep_small.toml", "--out", out.string()});
  EXPECT_EQ(o.code, 2) << o.describe();
  EXPECT_NE(o.err.find("is a sweep spec, not a settle spec: run it with `fxsmc sweep"),
            std::string::npos)
      << o.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(NewcomerCli, SimulateAndValidateGivenASweepOrSettleSpecSaySo) {
  const fs::path out = temp("sim_spec");
  for (const std::string cmd : {"simulate", "validate"}) {
    std::vector<std::string> args = {kCli, cmd, FXSMC_SOURCE_DIR "/tests/data/sweep_small.toml"};
    if (cmd == "simulate") args.insert(args.end(), {"--out", out.string()});
    auto o = run_cli(args);
    EXPECT_EQ(o.code, 2) << o.describe();
    EXPECT_NE(o.err.find("is a sweep spec, not a run configuration: run it with `fxsmc sweep"),
              std::string::npos)
        << o.err;
    EXPECT_EQ(o.err.find("is not a known key"), std::string::npos) << o.err;
    args[2] = FXSMC_SOURCE_DIR "/configs/sweeps/settle.toml";
    o = run_cli(args);
    EXPECT_EQ(o.code, 2) << o.describe();
    EXPECT_NE(o.err.find("is a settle spec, not a run configuration: run it with `fxsmc settle"),
              std::string::npos)
        << o.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

// ---- item 6: element addressing in [grid], [random], set; the sweep's run count ----

TEST(NewcomerSweep, ElementAddressingInGridRandomAndSet) {
  const std::string dir = FXSMC_SOURCE_DIR "/configs/paper";
  const SweepSpec s = parse_sweep_spec(
      "base = \"ffsmc.toml\"\nset = [\"simulation.t_final=0.05\", \"gains.b[1]=9\"]\nseed = 1\n"
      "runs = 2\n[grid]\n\"gains.a[0]\" = [7.0, 14.0]\n[random]\n\"gains.iota[1]\" = [0.2, 0.3]\n",
      "s.toml", dir);
  ASSERT_EQ(s.runs(), 4);
  const std::vector<std::string> cols = sweep_columns(s);
  EXPECT_EQ(cols[1], "gains.a[0]");
  EXPECT_EQ(cols[2], "gains.iota[1]");
  const RunPoint p = run_point(s, 2);  // grid level 1, draw 0
  const RunConfig c = parse_config(s.bases[0].text, s.bases[0].path, p.overrides);
  EXPECT_EQ(c.controller.gains.a, (std::array<double, 4>{14, 7, 30, 10}));
  EXPECT_EQ(c.controller.gains.b, (std::array<double, 4>{7, 9, 30, 10}));
  EXPECT_EQ(c.controller.gains.iota[0], 0.1);
  EXPECT_GE(c.controller.gains.iota[1], 0.2);
  EXPECT_LE(c.controller.gains.iota[1], 0.3);
  EXPECT_NE(sweep_row(s, 0), sweep_row(s, 2));
  // A bad index is a spec error naming the grid key.
  try {
    (void)parse_sweep_spec("base = \"ffsmc.toml\"\n[grid]\n\"gains.a[4]\" = [1.0]\n", "s.toml",
                           dir);
    FAIL();
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.violations().size(), 1U);
    EXPECT_EQ(e.violations()[0].key, "grid.gains.a[4]");
    EXPECT_NE(e.violations()[0].rule.find("is out of range"), std::string::npos);
  }
}

TEST(NewcomerSweep, SeveralBasesAreOneAxisNotASecondCopyOfTheRuns) {
  const SweepSpec s = parse_sweep_spec(
      "base = [\"ffsmc.toml\", \"ofsmc.toml\"]\nset = [\"simulation.t_final=0.05\"]\n"
      "[grid]\n\"simulation.max_abs\" = [1e9, 50.0]\n",
      "s.toml", FXSMC_SOURCE_DIR "/configs/paper");
  EXPECT_EQ(s.runs(), 4);
  EXPECT_EQ(run_point(s, 3).base, 1U);
}

TEST(NewcomerCli, SetAddressesOneElementOnSimulateAndInSweepAndSettleSpecs) {
  const fs::path dir = temp("element");
  fs::create_directories(dir);
  auto o = run_cli({kCli, "simulate", kPaper, "--out", (dir / "sim").string(), "--set",
                    "gains.a[0]=14", "--set", "simulation.t_final=0.05"});
  ASSERT_EQ(o.code, 0) << o.describe();
  const nlohmann::json m = nlohmann::json::parse(slurp((dir / "sim/metrics.json").string()));
  EXPECT_EQ(m["run"]["gains"]["a"], (nlohmann::json{14.0, 7.0, 30.0, 10.0}));
  // The same run in a sweep (set = [...]) gives the same ISV_u (bit for bit on the scalar
  // engine; the simd engine's lanes agree within tests/test_simd.cpp's tolerance).
  write(dir / "s.toml",
        "base = \"" + kPaper + "\"\nset = [\"gains.a[0]=14\", \"simulation.t_final=0.05\"]\n");
  o = run_cli({kCli, "sweep", (dir / "s.toml").string(), "--out", (dir / "sw").string(), "--engine",
               "scalar"});
  ASSERT_EQ(o.code, 0) << o.describe();
  const std::string csv = slurp((dir / "sw/results.csv").string());
  const std::string row = csv.substr(csv.find('\n') + 1);
  EXPECT_NE(row.find(fmt::format("{}", m["ISV_u"].get<double>())), std::string::npos)
      << row << " vs " << m["ISV_u"];
  // settle's set = [...] takes the same form.
  write(dir / "settle.toml", "methods = [\"" + kPaper +
                                 "\"]\nset = [\"gains.a[0]=14\", \"simulation.t_final=0.5\"]\n"
                                 "e1 = { from = 0.1, to = 1.0, num = 2 }\n");
  o = run_cli({kCli, "settle", (dir / "settle.toml").string(), "--out", (dir / "st").string()});
  EXPECT_EQ(o.code, 0) << o.describe();
  fs::remove_all(dir);
}

// ---- item 11: a non-finite value from an expression names the expression ----

TEST(NewcomerRun, NonFiniteExpressionValueNamesTheKeyItsTextAndT) {
  std::string text = kExprPlant + kExprReference;
  text.replace(text.find("d = \"0\""), 7, "d = \"sqrt(x1)\"");
  text.replace(text.find("t_final = 1.0"), 13, "t_final = 5.0");
  const RunConfig cfg = parse_config(text, "t.toml");
  const RunSummary s = run_summary(cfg, false);
  ASSERT_EQ(s.status.reason, SimStatus::Reason::kNonFinite) << s.status.describe();
  const std::string d = s.status.describe();
  EXPECT_NE(d.find("after plant.d = \"sqrt(x1)\" returned nan at t = "), std::string::npos) << d;
  EXPECT_NE(d.find(", x1 = -"), std::string::npos) << d;  // the negative argument
  // The stored run and the sweep row say the same.
  EXPECT_EQ(run(cfg).sim.status.describe(), d);
  // A reference expression: found over the stage times of the bad step.
  std::string ref = kExprPlant + kExprReference;
  ref.replace(ref.find("x1d = \"cos(t)\""), 14, "x1d = \"cos(t) + sqrt(0.5 - t)\"");
  const RunSummary r = run_summary(parse_config(ref, "t.toml"), false);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.describe().find("after reference.x1d = \"cos(t) + sqrt(0.5 - t)\" returned "
                                     "nan at t = "),
            std::string::npos)
      << r.status.describe();
  // A plain divergence names no expression.
  const RunSummary p = run_summary(parse_config(kExprPlant + kExprReference, "t.toml",
                                                {"simulation.max_abs=1.9", "initial.x1=1.5"}),
                                   false);
  EXPECT_EQ(p.status.describe().find("after"), std::string::npos) << p.status.describe();
}

TEST(NewcomerCli, NonFiniteExpressionIsNamedOnStderrAndInMetricsJson) {
  const fs::path dir = temp("nonfinite");
  fs::create_directories(dir);
  std::string text = kExprPlant + kExprReference;
  text.replace(text.find("d = \"0\""), 7, "d = \"log(x1)\"");
  text.replace(text.find("t_final = 1.0"), 13, "t_final = 5.0");
  write(dir / "c.toml", text);
  const auto o =
      run_cli({kCli, "simulate", (dir / "c.toml").string(), "--out", (dir / "o").string()});
  EXPECT_NE(o.err.find("after plant.d = \"log(x1)\" returned"), std::string::npos) << o.err;
  const nlohmann::json m = nlohmann::json::parse(slurp((dir / "o/metrics.json").string()));
  EXPECT_NE(m["diverged"]["message"].get<std::string>().find("plant.d = \"log(x1)\""),
            std::string::npos)
      << m["diverged"];
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fxsmc
