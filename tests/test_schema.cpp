// The configuration key table (io/schema.hpp): one table behind the reader, --set (element
// addressing), the metrics.json echo and docs/config.md; method-dependent defaults (Table 1);
// the levant.order rule said once.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/json.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/io/schema.hpp"
#include "fxsmc/study/run.hpp"
#include "fxsmc/study/sweep.hpp"
#include "support/process.hpp"

namespace fxsmc {
namespace {

namespace fs = std::filesystem;

std::string slurp_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> messages(const std::string& text, const std::vector<std::string>& o) {
  try {
    (void)parse_config(text, "t.toml", o);
  } catch (const ConfigError& e) {
    std::vector<std::string> m;
    for (const Violation& v : e.violations()) m.push_back(v.message());
    return m;
  }
  return {};
}

const std::string kFfsmc = "method = \"ffsmc\"\n";

TEST(ConfigReference, DocsConfigMdIsTheGeneratedText) {
  const fs::path out = fs::temp_directory_path() / ("fxsmc_cfgref_" + std::to_string(::getpid()));
  const std::string cmd = std::string(FXSMC_CLI) + " config-reference > " + out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string generated = slurp_file(out);
  fs::remove(out);
  EXPECT_EQ(generated, config_reference_markdown());
  EXPECT_EQ(slurp_file(fs::path(FXSMC_SOURCE_DIR) / "docs/config.md"), generated)
      << "docs/config.md is stale: regenerate it with `build/bin/fxsmc config-reference > "
         "docs/config.md`";
}

TEST(ConfigSchema, EveryKeyHasAnAccessorAndEnumsTheirNames) {
  const RunConfig d = default_config(Method::kFfsmc);
  for (const ConfigKey& k : config_keys()) {
    ASSERT_NE(k.get, nullptr) << k.name;
    ASSERT_NE(k.set, nullptr) << k.name;
    EXPECT_FALSE(k.help.empty()) << k.name;
    if (k.type == KeyType::kEnum) {
      EXPECT_FALSE(k.choices.empty()) << k.name;
    }
    if (k.type == KeyType::kFloatArray || k.type == KeyType::kIntArray) {
      // length 0: one element per joint, only for plant.model = "urdf" (checked against the URDF)
      EXPECT_TRUE(k.length > 0U || k.scope == KeyScope::kUrdf) << k.name;
    }
    if (!k.follows.empty()) {
      EXPECT_NE(find_key(k.follows), nullptr) << k.name;
    }
  }
  // Round trip: setting a key to what it holds changes nothing.
  RunConfig c = d;
  for (const ConfigKey& k : config_keys()) {
    if (applies(k, c)) {
      EXPECT_TRUE(k.set(c, k.get(c)).empty()) << k.name;
    }
  }
  EXPECT_EQ(config_echo(c), config_echo(d));
}

// The browser page builds its sliders from the explore intervals (web/): every interval is
// usable (lo < hi, log only for lo > 0, odd steps on odd ends) and each method's Table 1 value
// of every gain lies inside it, so the paper's presets start on the sliders.
TEST(ConfigSchema, ExploreIntervalsAreUsableAndHoldTable1) {
  int with = 0;
  for (const ConfigKey& k : config_keys()) {
    const Explore& e = k.explore;
    if (e.lo == e.hi) continue;
    ++with;
    SCOPED_TRACE(std::string(k.name));
    EXPECT_LT(e.lo, e.hi);
    EXPECT_TRUE(k.type == KeyType::kFloat || k.type == KeyType::kInt ||
                k.type == KeyType::kFloatArray || k.type == KeyType::kIntArray);
    if (e.log) {
      EXPECT_GT(e.lo, 0.0);
    }
    if (e.step == 2) {
      EXPECT_EQ(static_cast<long>(e.lo) % 2, 1);
      EXPECT_EQ(static_cast<long>(e.hi) % 2, 1);
    }
    if (k.name.substr(0, 6) != "gains.") continue;
    for (const Method m : {Method::kFfsmc, Method::kFtsmc, Method::kOfsmc}) {
      const nlohmann::json v = to_json(k.get(default_config(m)));
      for (const nlohmann::json& x : v.is_array() ? v : nlohmann::json::array({v})) {
        EXPECT_GE(x.get<double>(), e.lo);
        EXPECT_LE(x.get<double>(), e.hi);
      }
    }
  }
  EXPECT_GE(with, 12);  // every [gains] key at least
}

// schema_json() is the table, key for key (the page and `config-reference --json` read it).
TEST(ConfigSchema, SchemaJsonListsEveryKeyWithItsRuleAndInterval) {
  const nlohmann::json j = schema_json();
  ASSERT_EQ(j.size(), config_keys().size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    const ConfigKey& k = config_keys()[i];
    EXPECT_EQ(j[i]["name"], std::string(k.name));
    EXPECT_EQ(j[i]["rule"], key_rule(k));
    EXPECT_EQ(j[i]["choices"].size(), k.choices.size());
    EXPECT_EQ(j[i]["explore"].is_null(), k.explore.lo == k.explore.hi) << k.name;
  }
  const auto beta1 = std::find_if(
      j.begin(), j.end(), [](const nlohmann::json& x) { return x["name"] == "gains.beta1"; });
  ASSERT_NE(beta1, j.end());
  EXPECT_EQ((*beta1)["type"], "float");
  EXPECT_EQ((*beta1)["rule"], "0 < beta1 < 1 (eq. 13)");
}

// The applied TOML (the page's "Download config") is the file with the overrides: read back, it
// is the same configuration, key for key.
// Issue 28: a key's rule and its message come from one declaration (ConfigKey::check). Every
// key with a rule declares a value that breaks it (ConfigKey::breaks); this walks the table,
// breaks each rule once in a shipped configuration of the key's scope, and expects a violation
// naming that key, with the check's own message for the declared checks.
struct Base {
  const char* name;
  std::string path;  // "" : the built-in default (the paper's manipulator)
};

std::vector<Base> rule_bases() {
  const fs::path src(FXSMC_SOURCE_DIR);
  return {
      {"default", ""},
      {"expression plant and reference", (src / "configs/examples/user_pendulum.toml").string()},
      {"two-link", (src / "configs/examples/two_link.toml").string()},
      {"urdf", (src / "configs/robots/planar3.toml").string()}};
}

RunConfig load_base(const Base& b, const std::vector<std::string>& overrides) {
  return b.path.empty() ? parse_config("method = \"ffsmc\"\n", "", overrides)
                        : load_config(b.path, overrides);
}

std::vector<std::string> split_overrides(std::string_view s) {
  std::vector<std::string> out;
  while (!s.empty()) {
    const std::size_t at = s.find("; ");
    out.emplace_back(s.substr(0, at));
    s = at == std::string_view::npos ? std::string_view() : s.substr(at + 2);
  }
  return out;
}

TEST(ConfigRules, EveryRuleIsBrokenOnceWithItsDeclaredMessage) {
  const std::vector<Base> bases = rule_bases();
  int walked = 0;
  for (const ConfigKey& k : config_keys()) {
    if (k.breaks.empty()) {
      // A rule nobody can break through the table would be prose only: every stated rule has
      // its breaking value (aliases are checked under the key they name; [constants] is a table).
      EXPECT_TRUE(key_rule(k).empty() || !k.alias_of.empty() || k.type == KeyType::kConstants)
          << k.name << " states the rule \"" << key_rule(k) << "\" but no value that breaks it";
      continue;
    }
    ++walked;
    bool broke = false;
    std::string seen;
    for (const Base& b : bases) {
      const RunConfig base = load_base(b, {});
      if (!applies(k, base)) continue;
      std::vector<std::string> ov = split_overrides(k.breaks_with);
      ov.push_back(fmt::format("{}={}", k.name, k.breaks));
      try {
        (void)load_base(b, ov);
        seen += fmt::format("\n  {}: accepted", b.name);
      } catch (const ConfigError& e) {
        const std::string expected = check_message(k.check, base);
        for (const Violation& v : e.violations()) {
          const bool names_key = v.key == k.name || v.key.rfind(fmt::format("{}[", k.name), 0) == 0;
          seen += fmt::format("\n  {}: {} = {} {}", b.name, v.key, v.value, v.rule);
          if (names_key && (expected.empty() || v.rule == expected)) broke = true;
        }
      }
      if (broke) break;
    }
    EXPECT_TRUE(broke) << k.name << " = " << k.breaks << " did not break its rule \"" << key_rule(k)
                       << "\" with its message; got:" << seen;
  }
  EXPECT_GE(walked, 90);  // every [gains] and [jointN.gains] key, the plant's, the sim's, ...
}

// One declaration: a declared check words its own rule; prose is for the rest.
TEST(ConfigRules, ACheckedKeyHasNoSecondWordingOfItsRule) {
  for (const ConfigKey& k : config_keys()) {
    const bool simple =
        k.check.kind != KeyCheck::Kind::kNone && k.check.kind != KeyCheck::Kind::kRelation;
    if (simple) {
      EXPECT_TRUE(k.rule.empty()) << k.name << " words its check twice";
    }
    if (k.check.kind == KeyCheck::Kind::kRelation) {
      EXPECT_NE(k.check.relation, nullptr) << k.name;
      EXPECT_FALSE(k.rule.empty()) << k.name << ": a relation's rule needs its summary";
    }
  }
  // The same key of every plant kind holds the same check (plant.eta: Assumption 1).
  for (const ConfigKey& a : config_keys()) {
    for (const ConfigKey& b : config_keys()) {
      if (a.name != b.name || a.check.kind == KeyCheck::Kind::kNone ||
          b.check.kind == KeyCheck::Kind::kNone)
        continue;
      EXPECT_EQ(key_rule(a), key_rule(b)) << a.name;
    }
  }
}

// A rule the table states for a plant kind is enforced there too: the two-link arm's initial
// state was stated as |x| <= simulation.max_abs and never checked before issue 28.
TEST(ConfigRules, TwoLinkInitialStateIsBoundedByMaxAbs) {
  const fs::path f = fs::path(FXSMC_SOURCE_DIR) / "configs/examples/two_link.toml";
  try {
    (void)load_config(f.string(), {"initial.x2=[0, 1e12]"});
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.violations().size(), 1u);
    EXPECT_EQ(e.violations()[0].key, "initial.x2[1]");
    EXPECT_EQ(e.violations()[0].rule.rfind("must not exceed simulation.max_abs = ", 0), 0u);
  }
}

TEST(ConfigSchema, AppliedTomlReadsBackAsTheSameConfiguration) {
  const std::string text = slurp_file(fs::path(FXSMC_SOURCE_DIR) / "configs/paper/ofsmc.toml");
  std::string applied;
  const RunConfig a = parse_config(
      text, "ofsmc.toml",
      {"gains.a[1]=12.5", "gains.beta1=0.6", "simulation.controller_mode=\"sampled\""}, applied);
  const RunConfig b = parse_config(applied, "applied.toml");
  EXPECT_EQ(config_echo(a), config_echo(b));
  EXPECT_EQ(b.controller.gains.a[1], 12.5);
  EXPECT_EQ(b.sim.mode, ControllerMode::kSampled);
  EXPECT_NE(config_echo(a), config_echo(parse_config(text, "ofsmc.toml")));
  // Floats in their shortest form (not toml++'s 17 digits), still floats.
  EXPECT_NE(applied.find("beta2 = 1.1\n"), std::string::npos) << applied;
  EXPECT_NE(applied.find("12.5"), std::string::npos);
  EXPECT_EQ(applied.find("00000000"), std::string::npos) << applied;
  EXPECT_NE(applied.find("J = 1.0\n"), std::string::npos) << applied;
}

TEST(ConfigSchema, ElementAddressingChangesOneElement) {
  const RunConfig c = parse_config(kFfsmc, "t.toml", {"gains.a[0]=8"});
  EXPECT_EQ(c.controller.gains.a, (std::array<double, 4>{8, 7, 30, 10}));
  // The same on an array the file gives, and on an integer array.
  const RunConfig f = parse_config(kFfsmc + "[gains]\na = [1, 2, 3, 4]\n", "t.toml",
                                   {"gains.a[3]=9", "gains.p[1]=99"});
  EXPECT_EQ(f.controller.gains.a, (std::array<double, 4>{1, 2, 3, 9}));
  EXPECT_EQ(f.controller.gains.p, (std::array<int, 4>{101, 99, 101, 101}));
  // Element of the method's default column (Table 1, OFSMC).
  const RunConfig o = parse_config("method = \"ofsmc\"\n", "t.toml", {"gains.a[1]=36"});
  EXPECT_EQ(o.controller.gains.a, (std::array<double, 4>{35, 36, 30, 10}));
}

TEST(ConfigSchema, ElementAddressingErrorsNameKeyAndLength) {
  EXPECT_EQ(messages(kFfsmc, {"gains.a[4]=1"}),
            std::vector<std::string>{"t.toml: --set gains.a[4] = 1 is out of range: gains.a has "
                                     "4 elements (indices 0 to 3)"});
  EXPECT_EQ(messages(kFfsmc, {"gains.beta1[0]=1"}),
            std::vector<std::string>{"t.toml: --set gains.beta1[0] = 1 addresses an element, "
                                     "but gains.beta1 is not an array (it takes a finite "
                                     "number)"});
  EXPECT_EQ(messages(kFfsmc, {"gains.a[0]=[1"}),
            std::vector<std::string>{"t.toml: --set gains.a[0] = [1 is not a valid value: an "
                                     "element of gains.a takes a finite number"});
}

TEST(ConfigSchema, MalformedSetValueIsAnErrorOfSet) {
  const auto m = messages(kFfsmc, {"gains.a=[7,7,30"});
  ASSERT_EQ(m.size(), 1U);
  EXPECT_EQ(m[0].rfind("t.toml: --set gains.a = [7,7,30 is not a valid value: gains.a takes an "
                       "array of 4 finite numbers (",
                       0),
            0U)
      << m[0];
  // Bare words stay strings for string keys: --set method=ftsmc.
  EXPECT_EQ(parse_config(kFfsmc, "t.toml", {"method=ftsmc"}).controller.method, Method::kFtsmc);
}

TEST(ConfigSchema, OutputEveryAndItsAliasDecimation) {
  EXPECT_EQ(parse_config(kFfsmc + "[output]\nevery = 4\n", "t.toml").output.decimation, 4);
  EXPECT_EQ(parse_config(kFfsmc + "[output]\ndecimation = 3\n", "t.toml").output.decimation, 3);
  EXPECT_EQ(messages(kFfsmc + "[output]\nevery = 4\ndecimation = 4\n", {}),
            std::vector<std::string>{"t.toml: output.decimation = 4 and output.every name the "
                                     "same setting: give one of them"});
}

TEST(ConfigSchema, ConfigWithoutGainsRunsItsMethodsTable1Column) {
  for (const Method m : {Method::kFfsmc, Method::kFtsmc, Method::kOfsmc}) {
    const std::string name(to_string(m));
    const RunConfig paper =
        load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/" + name + ".toml");
    const RunConfig bare = parse_config("method = \"" + name + "\"\n", "t.toml");
    EXPECT_EQ(config_echo(bare)["gains"], config_echo(paper)["gains"]) << name;
  }
  const RunConfig o = parse_config("method = \"ofsmc\"\n[simulation]\nt_final = 0.05\n", "t.toml");
  EXPECT_EQ(o.controller.gains.a, (std::array<double, 4>{35, 35, 30, 10}));
  EXPECT_EQ(o.controller.gains.iota, (std::array<double, 2>{1, 1}));
  const RunOutput out = run(o);
  const nlohmann::json j = run_json(o, out);
  EXPECT_EQ(j["run"]["gains"]["a"], nlohmann::json({35.0, 35.0, 30.0, 10.0}));
  EXPECT_EQ(j["run"]["gains"]["r"], nlohmann::json({1.0, 1.0}));
  EXPECT_EQ(j["run"]["method"], "ofsmc");
}

TEST(ConfigSchema, EchoKeepsTheOldKeysAndAddsEveryKey) {
  const RunConfig c = parse_config(kFfsmc + "[simulation]\nt_final = 0.05\n", "t.toml");
  const nlohmann::json r = run_json(c, run(c))["run"];
  for (const char* k : {"method", "derivatives", "integrator", "controller_mode", "step", "t_final",
                        "decimation", "mat", "measurement", "actuator", "config"})
    EXPECT_TRUE(r.contains(k)) << k;
  EXPECT_EQ(r["simulation"]["t_final"], 0.05);
  EXPECT_EQ(r["output"]["every"], 1);
  EXPECT_EQ(r["initial"]["xhat11"], 0.0);
  EXPECT_EQ(r["plant"]["model"], "manipulator");
}

TEST(ConfigSchema, LevantOrderRuleIsOneMessageEverywhere) {
  const std::string text = kFfsmc +
                           "[simulation]\nderivatives = \"levant\"\n"
                           "controller_mode = \"sampled\"\n[levant]\norder = 1\n";
  const std::string rule =
      "levant.order = 1 must be at least 2 for simulation.derivatives = \"levant\" (s2 needs "
      "x1'')";
  EXPECT_EQ(messages(text, {}), std::vector<std::string>{"t.toml: " + rule});
  SampledControllerConfig sc;
  sc.controller.derivatives = DerivativeSource::kLevant;
  sc.levant.order = 1;
  Validator v;
  validate(sc, v);
  ASSERT_EQ(v.violations().size(), 1U);
  EXPECT_EQ(v.violations()[0].message(), rule);
  // The CLI's validate prints the loader's message.
  const fs::path file =
      fs::temp_directory_path() / ("fxsmc_lev_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(file) << text;
  const test::Outcome o = test::run_cli({FXSMC_CLI, "validate", file.string()});
  fs::remove(file);
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find(file.string() + ": " + rule), std::string::npos) << o.err;
}

TEST(ConfigSchema, SweepGridAddressesElements) {
  const std::string base =
      "base = \"" + std::string(FXSMC_SOURCE_DIR) + "/configs/paper/ffsmc.toml\"\n[grid]\n";
  const SweepSpec s = parse_sweep_spec(base + "\"gains.a[0]\" = [7, 8]\n", "s.toml", ".");
  ASSERT_EQ(s.grid.size(), 1U);
  EXPECT_EQ(s.grid[0].keys, std::vector<std::string>{"gains.a[0]"});
  try {
    (void)parse_sweep_spec(base + "\"gains.a[4]\" = [7, 8]\n", "s.toml", ".");
    ADD_FAILURE() << "gains.a[4] accepted";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.violations().size(), 1U);
    EXPECT_EQ(e.violations()[0].message(),
              "s.toml: grid.gains.a[4] = 7 is out of range: gains.a has 4 elements (indices 0 "
              "to 3)");
  }
}

}  // namespace
}  // namespace fxsmc
