// fxsmc export (issue 32): the exported folder, built on the host with the host's compiler,
// replays a recorded measurement sequence to the bit as the library's SampledController does;
// a continuous or oracle configuration is refused with the CLI's message and nothing written;
// fxsmc_ctrl_set_gains refuses a broken rule with its code; the update never allocates.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/study/arm_controller.hpp"
#include "fxsmc/study/export.hpp"
#include "fxsmc/study/run.hpp"
#include "fxsmc/study/system.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using namespace fxsmc;

namespace {

template <class S>
struct IsSampled : std::false_type {};
template <class P, class R>
struct IsSampled<SampledSystem<P, R>> : std::true_type {};

/// A sampled, noisy paper case (2 s at Ts = h = 1 ms, 1e-4 rad Gaussian noise) with `extra`.
std::vector<std::string> sampled(const std::vector<std::string>& extra) {
  std::vector<std::string> s = {"simulation.controller_mode=\"sampled\"",
                                "simulation.step=0.001",
                                "simulation.sample_time=0.001",
                                "simulation.t_final=2.0",
                                "measurement.noise=\"gaussian\"",
                                "measurement.noise_std=1e-4",
                                "measurement.seed=7"};
  s.insert(s.end(), extra.begin(), extra.end());
  return s;
}

/// The paper's configuration of `method` (Table 1's gains for it) with `sets`.
RunConfig config_of(const std::vector<std::string>& sets, const std::string& method = "ffsmc") {
  return load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/" + method + ".toml", sets);
}

/// The measurement sequence of the closed-loop sampled run (x1_meas at each sample).
std::vector<double> recorded_y(const RunConfig& cfg) {
  const RunOutput out = run(cfg);
  const long m = std::max(1L, std::lround(cfg.sim.sample_time / cfg.sim.step));
  std::vector<double> y;
  for (std::size_t k = 0; k < out.sim.log.size(); k += static_cast<std::size_t>(m)) {
    y.push_back(out.sim.log[k].x1_meas);
  }
  return y;
}

/// u of the library's own sampled controller (the one builder's) around `plant` at t_k = k Ts,
/// y_k.
template <class P>
std::vector<double> library_u(const P& plant, const RunConfig& cfg, const std::vector<double>& y) {
  std::vector<double> u;
  with_system(plant, cfg, [&](auto& sys, const auto& /*x0*/) {
    if constexpr (IsSampled<std::decay_t<decltype(sys)>>::value) {
      auto ctrl = sys.controller();
      for (std::size_t k = 0; k < y.size(); ++k) {
        u.push_back(ctrl.update(static_cast<double>(k) * ctrl.sample_time(), y[k]));
      }
    }
  });
  return u;
}
std::vector<double> library_u(const RunConfig& cfg, const std::vector<double>& y) {
  return library_u(Manipulator(cfg.plant, cfg.controller.gains.c[0]), cfg, y);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("fxsmc_test_export_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_folder(const ExportResult& r, const fs::path& dir) {
  for (const ExportFile& f : r.files) {
    const fs::path p = dir / f.path;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << f.content;
  }
}

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }

/// Builds the exported folder with the host's compiler and the folder's own flags (Makefile),
/// and the replay program (tests/firmware/replay.c, C) with the allocation counter.
bool build_replay(const fs::path& dir) {
  const std::string tests = std::string(FXSMC_SOURCE_DIR) + "/tests/firmware";
  const std::string flags =
      "-std=c++20 -O2 -fno-exceptions -fno-rtti -ffp-contract=off -fno-math-errno "
      "-DEIGEN_NO_DEBUG -DEIGEN_DONT_VECTORIZE -DEIGEN_DONT_ALIGN_STATICALLY -I" +
      dir.string() + " -I" + dir.string() + "/include -isystem " FXSMC_EIGEN_DIR;
  const std::string cxx = FXSMC_HOST_CXX;
  // the project's warnings (CMakeLists.txt fxsmc_warnings) as errors on the ABI and the
  // generated configuration (clang-tidy cannot see them: scripts/lint.sh)
  const std::string warnings =
      " -Wall -Wextra -Wpedantic -Wshadow -Wold-style-cast -Wdouble-promotion -Werror";
  return sh(cxx + " " + flags + warnings + " -c " + (dir / "fxsmc_ctrl.cpp").string() + " -o " +
            (dir / "fxsmc_ctrl.o").string()) == 0 &&
         sh(cxx + " -x c -std=c11 -O2 -DFXSMC_COUNT_ALLOC -I" + dir.string() + " -c " + tests +
            "/replay.c -o " + (dir / "replay.o").string()) == 0 &&
         sh(cxx + " " + (dir / "replay.o").string() + " " + (dir / "fxsmc_ctrl.o").string() +
            " -Wl,--wrap=malloc -o " + (dir / "replay").string()) == 0;
}

/// replay.c's files: one double per line as the 16 hex digits of its bits (exact).
std::string bits_of(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return fmt::format("{:016x}", b);
}
std::vector<double> read_u(const fs::path& p) {
  std::vector<double> u;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    const std::uint64_t b = std::strtoull(line.c_str(), nullptr, 16);
    double x = 0.0;
    std::memcpy(&x, &b, sizeof x);
    u.push_back(x);
  }
  return u;
}
void write_y(const fs::path& p, const std::vector<double>& y) {
  std::ofstream f(p);
  for (const double x : y) f << bits_of(x) << "\n";
}

/// method, derivative source, switching.
using Variant = std::tuple<const char*, const char*, const char*>;

class ExportReplay : public ::testing::TestWithParam<Variant> {};

}  // namespace

// Every method x derivative source (the oracle cannot be exported) x switching mode: the
// exported folder's update, compiled by the host's compiler with -ffp-contract=off, returns the
// library's u to the bit over 2000 noisy samples (the same code, the same IEEE operations; no
// tolerance).
TEST_P(ExportReplay, ReplaysTheLibraryToTheBit) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "builds the exported folder with the host compiler: nothing of the library's "
                  "own memory use to check under ASan (the release build runs it)";
#endif
  const auto [method, source, switching] = GetParam();
  const RunConfig cfg = config_of(sampled({fmt::format("simulation.derivatives=\"{}\"", source),
                                           fmt::format("simulation.switching=\"{}\"", switching)}),
                                  method);
  // Some variants stop early (OFSMC with Levant under this noise diverges at 0.91 s): the samples
  // up to the stop are a sequence as good as any for the replay.
  const std::vector<double> y = recorded_y(cfg);
  ASSERT_GT(y.size(), 100U);
  const std::vector<double> u_lib = library_u(cfg, y);
  ASSERT_EQ(u_lib.size(), y.size());

  const fs::path dir = fresh_dir(fmt::format("{}_{}_{}", method, source, switching));
  write_folder(export_controller(cfg, {}), dir);
  write_y(dir / "y.txt", y);
  ASSERT_TRUE(build_replay(dir)) << dir;
  ASSERT_EQ(sh((dir / "replay").string() + " " + (dir / "y.txt").string() + " " +
               (dir / "u.txt").string() + " > " + (dir / "replay.json").string()),
            0);
  const std::vector<double> u = read_u(dir / "u.txt");
  ASSERT_EQ(u.size(), u_lib.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    ASSERT_EQ(std::memcmp(&u[k], &u_lib[k], sizeof(double)), 0)
        << "tick " << k << ": exported " << u[k] << ", library " << u_lib[k];
  }
  // replay.c counts malloc calls inside fxsmc_ctrl_update (--wrap=malloc): none.
  std::ifstream js(dir / "replay.json");
  const std::string j((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(j.find("\"allocations_in_update\": 0"), std::string::npos) << j;
  // replay.c checked the lost-measurement and overrun behaviour of the ABI (check_edges)
  EXPECT_NE(j.find("\"missed_ticks\": 3"), std::string::npos) << j;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(MethodSourceSwitching, ExportReplay,
                         ::testing::Combine(::testing::Values("ffsmc", "ftsmc", "ofsmc"),
                                            ::testing::Values("backward-difference", "observer",
                                                              "levant", "known-input"),
                                            ::testing::Values("explicit", "implicit")),
                         [](const ::testing::TestParamInfo<Variant>& i) {
                           std::string n = fmt::format("{}_{}_{}", std::get<0>(i.param),
                                                       std::get<1>(i.param), std::get<2>(i.param));
                           for (char& c : n) {
                             if (c == '-') c = '_';
                           }
                           return n;
                         });

namespace {

/// Replays y through the exported folder in dir (built for the host) and returns its u; the
/// allocation count of the updates in *allocs.
std::vector<double> replay_on_host(const fs::path& dir, const std::vector<double>& y) {
  write_y(dir / "y.txt", y);
  if (!build_replay(dir)) return {};
  if (sh((dir / "replay").string() + " " + (dir / "y.txt").string() + " " +
         (dir / "u.txt").string() + " > " + (dir / "replay.json").string()) != 0) {
    return {};
  }
  return read_u(dir / "u.txt");
}

/// A measurement sequence about `offset`: the reference's motion plus a deterministic
/// pseudo-noise of 1e-4 rad (any sequence serves a replay; a recorded one for the firmware).
std::vector<double> synthetic_y(double offset, std::size_t n) {
  std::vector<double> y(n);
  std::uint32_t s = 12345U;
  for (std::size_t k = 0; k < n; ++k) {
    s = s * 1664525U + 1013904223U;  // Numerical Recipes' LCG
    const double noise = (static_cast<double>(s >> 8) / 16777216.0 - 0.5) * 2e-4;
    const double t = static_cast<double>(k) * 1e-3;
    y[k] = offset + 0.3 * std::cos(3.141592653589793 * t) + 0.05 * std::sin(7.0 * t) + noise;
  }
  return y;
}

}  // namespace

// An expression plant (configs/examples/dc_motor.toml: f, g, delta1, delta2 and the reference
// as expressions, translated to C++ at export) in sampled mode: the exported controller returns
// the library's u to the bit, the library evaluating the expressions with muParser.
TEST(ExportExpression, TheDcMotorReplaysTheLibraryToTheBit) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "builds the exported folder with the host compiler (the release build runs it)";
#endif
  for (const char* source : {"known-input", "levant"}) {
    const RunConfig cfg =
        load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/examples/dc_motor.toml",
                    {"simulation.controller_mode=\"sampled\"", "simulation.sample_time=0.001",
                     "simulation.step=0.0002", "simulation.t_final=1.5",
                     fmt::format("simulation.derivatives=\"{}\"", source),
                     "measurement.noise=\"gaussian\"", "measurement.noise_std=2e-4",
                     "measurement.seed=3", "levant.lipschitz=2e3", "levant.lipschitz_q=100.0"});
    const std::vector<double> y = recorded_y(cfg);
    ASSERT_GT(y.size(), 1000U) << source;
    const std::vector<double> u_lib =
        library_u(make_expression_plant(cfg.expression_plant, expression_probe(cfg)), cfg, y);
    const fs::path dir = fresh_dir(fmt::format("dc_motor_{}", source));
    write_folder(export_controller(cfg, {}), dir);
    const std::vector<double> u = replay_on_host(dir, y);
    ASSERT_EQ(u.size(), u_lib.size()) << dir;
    for (std::size_t k = 0; k < u.size(); ++k) {
      ASSERT_EQ(std::memcmp(&u[k], &u_lib[k], sizeof(double)), 0)
          << source << " tick " << k << ": exported " << u[k] << ", library " << u_lib[k];
    }
    fs::remove_all(dir);
  }
}

// A URDF robot's joint with the per-joint "fixed" model (and plant.delta1 / delta2 expressions,
// translated): the exported joint controller returns, to the bit, the torque the library's arm
// controller gives that joint (tau = v with the fixed model; no actuator limit).
TEST(ExportUrdf, AJointOfTheFixedModelReplaysTheArmControllerToTheBit) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "builds the exported folder with the host compiler (the release build runs it)";
#endif
  const RunConfig cfg =
      load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/robots/planar3.toml",
                  {"plant.nominal=\"fixed\"", "simulation.controller_mode=\"sampled\"",
                   "simulation.sample_time=0.001", "simulation.derivatives=\"known-input\"",
                   "known_input.lipschitz=20.0",
                   "plant.delta1=[\"0.5*(abs(xhat2)+2)\", \"0.5*(abs(xhat2)+2)+0.1*abs(sin(x1))\", "
                   "\"1\"]"});
  const int joint = 1;  // joint2: the one with the translated delta1
  const std::vector<double> y = synthetic_y(-0.5, 1500);
  std::unique_ptr<ArmController> arm = make_arm_controller(cfg);
  std::vector<double> u_lib;
  const double q_others[3] = {0.6, 0.0, 1.1};
  for (std::size_t k = 0; k < y.size(); ++k) {
    double q[3] = {q_others[0], y[k], q_others[2]};
    double tau[3] = {0.0, 0.0, 0.0};
    arm->update(static_cast<double>(k) * arm->sample_time(), q, tau);
    u_lib.push_back(tau[joint]);
  }
  ExportOptions opt;
  opt.joint = "joint2";
  const fs::path dir = fresh_dir("urdf_joint2");
  write_folder(export_controller(cfg, opt), dir);
  const std::vector<double> u = replay_on_host(dir, y);
  ASSERT_EQ(u.size(), u_lib.size()) << dir;
  for (std::size_t k = 0; k < u.size(); ++k) {
    ASSERT_EQ(std::memcmp(&u[k], &u_lib[k], sizeof(double)), 0)
        << "tick " << k << ": exported " << u[k] << ", library " << u_lib[k];
  }
  fs::remove_all(dir);
}

// The two-link arm's joint 2 (its per-joint model of the hand-written arm, plant/two_link.hpp),
// exported by number: the torque of the library's arm controller, to the bit.
TEST(ExportUrdf, ATwoLinkJointReplaysTheArmControllerToTheBit) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "builds the exported folder with the host compiler (the release build runs it)";
#endif
  const RunConfig cfg =
      load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/examples/two_link.toml",
                  {"simulation.controller_mode=\"sampled\"", "simulation.sample_time=0.001"});
  const std::vector<double> y = synthetic_y(1.7, 1500);
  std::unique_ptr<ArmController> arm = make_arm_controller(cfg);
  ASSERT_EQ(arm->joints(), 2);
  std::vector<double> u_lib;
  for (std::size_t k = 0; k < y.size(); ++k) {
    double q[2] = {0.8, y[k]};
    double tau[2] = {0.0, 0.0};
    arm->update(static_cast<double>(k) * arm->sample_time(), q, tau);
    u_lib.push_back(tau[1]);
  }
  ExportOptions opt;
  opt.joint = "2";
  const fs::path dir = fresh_dir("two_link_joint2");
  write_folder(export_controller(cfg, opt), dir);
  const std::vector<double> u = replay_on_host(dir, y);
  ASSERT_EQ(u.size(), u_lib.size()) << dir;
  for (std::size_t k = 0; k < u.size(); ++k) {
    ASSERT_EQ(std::memcmp(&u[k], &u_lib[k], sizeof(double)), 0)
        << "tick " << k << ": exported " << u[k] << ", library " << u_lib[k];
  }
  fs::remove_all(dir);
}

// A model that needs DART at every sample is refused, with the reason; so is a missing --joint.
TEST(ExportUrdf, RefusesTheDartModelsAndAMissingJoint) {
  const std::string c = std::string(FXSMC_SOURCE_DIR) + "/configs/robots/planar3.toml";
  const std::vector<std::string> sampled_mode = {"simulation.controller_mode=\"sampled\"",
                                                 "simulation.sample_time=0.001"};
  for (const char* nominal : {"diagonal", "computed-torque"}) {
    std::vector<std::string> sets = sampled_mode;
    sets.push_back(fmt::format("plant.nominal=\"{}\"", nominal));
    ExportOptions opt;
    opt.joint = "1";
    try {
      (void)export_controller(load_config(c, sets), opt);
      ADD_FAILURE() << nominal << " was exported";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("DART does not run on a microcontroller"),
                std::string::npos)
          << e.what();
    }
  }
  std::vector<std::string> sets = sampled_mode;
  sets.emplace_back("plant.nominal=\"fixed\"");
  const fs::path dir = fs::temp_directory_path() / "fxsmc_test_export_nojoint";
  fs::remove_all(dir);
  std::vector<std::string> args = {FXSMC_CLI, "export", c, "--out", dir.string()};
  for (const std::string& s : sets) {
    args.emplace_back("--set");
    args.push_back(s);
  }
  const auto r = fxsmc::test::run_cli(args);
  EXPECT_TRUE(r.exited && r.code == 2) << r.describe();
  EXPECT_NE(r.err.find("--joint = (not given) is required for a 3-joint configuration"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir));
}

// Refusals: the CLI's message naming the key, exit 2, nothing written.
TEST(Export, RefusesContinuousModeAndWritesNothing) {
  const fs::path dir = fs::temp_directory_path() / "fxsmc_test_export_refused";
  fs::remove_all(dir);
  const auto r = fxsmc::test::run_cli({FXSMC_CLI, "export",
                                       std::string(FXSMC_SOURCE_DIR) + "/configs/paper/ffsmc.toml",
                                       "--out", dir.string()});
  EXPECT_TRUE(r.exited && r.code == 2) << r.describe();
  EXPECT_NE(r.err.find("simulation.controller_mode = \"continuous\" cannot be exported"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir));
}

// A gain that breaks a rule: the loader's message (the one of fxsmc simulate), exit 2, nothing
// written.
TEST(Export, RefusesABadGainWithTheCliMessageAndWritesNothing) {
  const fs::path dir = fs::temp_directory_path() / "fxsmc_test_export_badgain";
  fs::remove_all(dir);
  std::vector<std::string> args = {FXSMC_CLI, "export",
                                   std::string(FXSMC_SOURCE_DIR) + "/configs/paper/ffsmc.toml",
                                   "--out", dir.string()};
  for (const std::string& s : sampled({"gains.p=[100, 101, 101, 101]"})) {
    args.emplace_back("--set");
    args.push_back(s);
  }
  const auto r = fxsmc::test::run_cli(args);
  EXPECT_TRUE(r.exited && r.code == 2) << r.describe();
  EXPECT_NE(r.err.find("gains.p[0] = 100 must be odd"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir));
}

// The oracle is refused by the loader in sampled mode already; a programmatic configuration
// that names it is refused by export.
TEST(Export, RefusesTheOracle) {
  RunConfig cfg = config_of(sampled({}));
  cfg.controller.derivatives = DerivativeSource::kOracle;
  try {
    (void)export_controller(cfg, {});
    FAIL() << "the oracle was exported";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.derivatives = \"oracle\" cannot be exported"),
              std::string::npos)
        << e.what();
  }
}

// Backward differences of a noisy sensor: exported, with a warning saying what it does to u.
TEST(Export, WarnsOnBackwardDifferencesOfANoisySensor) {
  const RunConfig noisy = config_of(sampled({"simulation.derivatives=\"backward-difference\""}));
  ASSERT_EQ(export_controller(noisy, {}).warnings.size(), 1U);
  EXPECT_NE(export_controller(noisy, {}).warnings[0].find("backward-difference"),
            std::string::npos);
  const RunConfig quiet = config_of(sampled({"simulation.derivatives=\"known-input\""}));
  EXPECT_TRUE(export_controller(quiet, {}).warnings.empty());
}

// The rules of the gains, declared once (control/params.hpp check_gains), give the host's
// messages and the target's codes: each code names the rule the message names.
TEST(Export, GainRuleCodesNameTheRulesOfTheMessages) {
  EXPECT_EQ(gain_rule_code(Gains{}), 0);
  Gains g;
  g.p[0] = 100;  // even
  const int code = gain_rule_code(g);
  ASSERT_GT(code, 0);
  GainRule rule{};
  const GainField f = gain_rule_at(code, &rule);
  EXPECT_STREQ(f.name, "p");
  EXPECT_EQ(f.index, 0);
  EXPECT_EQ(rule, GainRule::kOdd);
  Validator v;
  validate(g, v);
  ASSERT_FALSE(v.violations().empty());
  EXPECT_EQ(v.violations()[0].key, "gains.p[0]");
  EXPECT_EQ(v.violations()[0].rule, gain_rule_text(rule, 0));
  Gains b;
  b.beta2 = 0.9;
  GainRule r2{};
  EXPECT_STREQ(gain_rule_at(gain_rule_code(b), &r2).name, "beta2");
  EXPECT_EQ(r2, GainRule::kBeta2);
}

// ---- The exported folder on emulated Cortex-M (qemu-system-arm's MPS2 boards) ----
namespace {

bool have(const char* tool) {
  return sh(std::string("command -v ") + tool + " > /dev/null 2>&1") == 0;
}

struct Target {
  const char* name;     ///< "m4" | "m7"
  const char* machine;  ///< qemu -M
  const char* cpu;      ///< compiler flags of the core and its FPU
};
constexpr Target kM4{"m4", "mps2-an386",
                     "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard"};
constexpr Target kM7{"m7", "mps2-an500", "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard"};

/// The worst stack of fxsmc_ctrl_update by static analysis: the deepest path through the call
/// graph GCC writes with -fcallgraph-info=su (each function's frame from -fstack-usage), over
/// the functions of fxsmc_ctrl.cpp; the library functions it reaches outside that file (libm,
/// the soft-float helpers) have no frame in it and are named in `outside`.
struct StaticStack {
  long bytes{-1};
  bool bounded{true};  ///< false: a dynamic frame or recursion on the path
  std::vector<std::string> outside;
};
StaticStack static_stack(const fs::path& ci, const std::string& root) {
  std::ifstream in(ci);
  std::map<std::string, long> frame;
  std::map<std::string, bool> dynamic;
  std::map<std::string, std::vector<std::string>> calls;
  std::string line;
  const auto field = [](const std::string& l, const std::string& key) {
    const std::size_t a = l.find(key + ": \"");
    if (a == std::string::npos) return std::string();
    const std::size_t b = a + key.size() + 3;
    return l.substr(b, l.find('"', b) - b);
  };
  while (std::getline(in, line)) {
    if (line.rfind("node:", 0) == 0) {
      const std::string t = field(line, "title");
      const std::size_t at = line.rfind("\\n");
      const std::size_t by = line.find(" bytes (", at == std::string::npos ? 0 : at);
      if (at != std::string::npos && by != std::string::npos) {
        frame[t] = std::stol(line.substr(at + 2, by - at - 2));
        dynamic[t] = line.find("bytes (static)", by) == std::string::npos;
      }
    } else if (line.rfind("edge:", 0) == 0) {
      calls[field(line, "sourcename")].push_back(field(line, "targetname"));
    }
  }
  StaticStack r;
  std::set<std::string> outside, on_path;
  std::map<std::string, long> memo;
  const std::function<long(const std::string&)> depth = [&](const std::string& f) -> long {
    if (!frame.contains(f)) {
      outside.insert(f);
      return 0;
    }
    if (memo.contains(f)) return memo[f];
    if (on_path.contains(f)) {
      r.bounded = false;  // recursion
      return 0;
    }
    on_path.insert(f);
    if (dynamic[f]) r.bounded = false;
    long deepest = 0;
    for (const std::string& g : calls[f]) deepest = std::max(deepest, depth(g));
    on_path.erase(f);
    return memo[f] = frame[f] + deepest;
  };
  if (frame.contains(root)) r.bytes = depth(root);
  r.outside.assign(outside.begin(), outside.end());
  return r;
}

struct Figures {
  bool ran{false};
  std::vector<double> u;
  std::string json;              ///< replay's line: updates, instructions_per_update, stack_bytes
  std::string size;              ///< arm-none-eabi-size of fxsmc_ctrl.o
  StaticStack stack;             ///< fxsmc_ctrl_update's worst path by static analysis
  bool example_compiles{false};  ///< examples/firmware/main.c against the folder
};

/// Exports cfg with `scalar`, builds it with arm-none-eabi-g++ for `t` (the folder's flags plus
/// -fstack-usage), runs replay.c under qemu with semihosting and -icount shift=0.
Figures run_on(const Target& t, const RunConfig& cfg, ExportScalar scalar,
               const std::vector<double>& y, const std::string& joint = "") {
  Figures f;
  const fs::path dir = fresh_dir(fmt::format("{}_{}{}", t.name, to_string(scalar), joint));
  ExportOptions opt;
  opt.scalar = scalar;
  opt.joint = joint;
  write_folder(export_controller(cfg, opt), dir);
  write_y(dir / "y.txt", y);
  const std::string fw = std::string(FXSMC_SOURCE_DIR) + "/tests/firmware";
  const std::string d = dir.string();
  const std::string cpu = t.cpu;
  const std::string cxxflags =
      "-std=c++20 -O2 -fno-exceptions -fno-rtti -ffp-contract=off -fno-math-errno "
      "-ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su -DEIGEN_NO_DEBUG "
      "-DEIGEN_DONT_VECTORIZE "
      "-DEIGEN_DONT_ALIGN_STATICALLY -I" +
      d + " -I" + d + "/include -isystem " FXSMC_EIGEN_DIR;
  const bool built =
      sh("cd " + d + " && arm-none-eabi-gcc " + cpu + " -O2 -c " + fw +
         "/startup.c -o startup.o") == 0 &&
      sh("cd " + d + " && arm-none-eabi-g++ " + cpu + " " + cxxflags +
         " -c fxsmc_ctrl.cpp -o fxsmc_ctrl.o") == 0 &&
      sh("cd " + d + " && arm-none-eabi-gcc " + cpu + " -std=c11 -O2 -DFXSMC_MPS2 -I. -c " + fw +
         "/replay.c -o replay.o") == 0 &&
      sh("cd " + d + " && arm-none-eabi-g++ " + cpu + " startup.o replay.o fxsmc_ctrl.o -T " + fw +
         "/mps2.ld --specs=rdimon.specs -Wl,--gc-sections -o replay.elf") == 0;
  if (!built) return f;
  f.stack = static_stack(dir / "fxsmc_ctrl.ci", "fxsmc_ctrl_update");
  // docs/deploy.md's firmware main loop compiles against the folder, warnings as errors
  f.example_compiles = sh("cd " + d + " && arm-none-eabi-gcc " + cpu +
                          " -std=c11 -Wall -Wextra -Werror -O2 -I. -c " + FXSMC_SOURCE_DIR +
                          "/examples/firmware/main.c -o main.o") == 0;
  if (sh("cd " + d + " && arm-none-eabi-size fxsmc_ctrl.o > size.txt") == 0) {
    std::ifstream s(dir / "size.txt");
    f.size.assign(std::istreambuf_iterator<char>(s), std::istreambuf_iterator<char>());
  }
  const int rc = sh("cd " + d + " && timeout 600 qemu-system-arm -M " + t.machine +
                    " -nographic -icount shift=0 -semihosting-config "
                    "enable=on,target=native,arg=replay,arg=y.txt,arg=u.txt -kernel replay.elf > "
                    "replay.json");
  if (rc != 0) return f;
  std::ifstream js(dir / "replay.json");
  f.json.assign(std::istreambuf_iterator<char>(js), std::istreambuf_iterator<char>());
  f.u = read_u(dir / "u.txt");
  f.ran = true;
  return f;
}

/// max |u - ref| / max |ref| over the sequence.
double rel_dev(const std::vector<double>& u, const std::vector<double>& ref) {
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    num = std::max(num, std::abs(u[k] - ref[k]));
    den = std::max(den, std::abs(ref[k]));
  }
  return num / den;
}

}  // namespace

class ExportFirmware : public ::testing::Test {
 protected:
  void SetUp() override {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "cross-builds and emulates the exported folder: the release build runs it";
#endif
    if (!have("arm-none-eabi-g++") || !have("qemu-system-arm")) {
      GTEST_SKIP() << "arm-none-eabi-g++ or qemu-system-arm is not installed (scripts/deps.sh "
                      "installs them)";
    }
  }
};

// The recorded sequence of a sampled, noisy known-input run on each core and each arithmetic:
// u against the library's SampledController on the host (double). The figures (max |du| / max |u|,
// instructions per update, stack, code size) are printed for docs/deploy.md.
TEST_F(ExportFirmware, CortexM4AndM7AgainstTheHostLibrary) {
  const RunConfig cfg =
      config_of(sampled({"simulation.derivatives=\"known-input\"", "known_input.noise=1e-4"}));
  const std::vector<double> y = recorded_y(cfg);
  const std::vector<double> ref = library_u(cfg, y);
  struct Case {
    Target t;
    ExportScalar s;
    double bound;  ///< max |du| / max |u| accepted (see the comments)
  };
  const Case cases[] = {
      // newlib's double libm (fdlibm) and glibc's differ in the last bit of some pow/sin results;
      // the chattering laws carry that through 2000 updates (measured 1.5e-16)
      {kM7, ExportScalar::kDouble, 1e-13},
      // double on the Cortex-M4 is software floating point: the same IEEE results as the M7
      {kM4, ExportScalar::kDouble, 1e-13},
      // single precision: 2^-24 relative per operation, grown by the laws' powers and the
      // chattering switch (measured 5.7e-7; docs/deploy.md)
      {kM4, ExportScalar::kFloat, 1e-5},
      {kM7, ExportScalar::kFloat, 1e-5},
  };
  for (const Case& c : cases) {
    const Figures f = run_on(c.t, cfg, c.s, y);
    ASSERT_TRUE(f.ran) << c.t.name << " " << to_string(c.s);
    ASSERT_EQ(f.u.size(), ref.size());
    const double dev = rel_dev(f.u, ref);
    std::string outside;
    for (const std::string& o : f.stack.outside) outside += (outside.empty() ? "" : " ") + o;
    std::printf(
        "firmware %s %s: max|du|/max|u| = %.3g; %s; static stack of fxsmc_ctrl_update %ld B "
        "(%s; plus the frames of: %s); size: %s\n",
        c.t.name, std::string(to_string(c.s)).c_str(), dev, f.json.c_str(), f.stack.bytes,
        f.stack.bounded ? "bounded" : "NOT bounded", outside.c_str(), f.size.c_str());
    EXPECT_GT(f.stack.bytes, 0) << "no call graph for fxsmc_ctrl_update";
    EXPECT_TRUE(f.stack.bounded) << "a dynamic frame or recursion under fxsmc_ctrl_update";
    EXPECT_LE(dev, c.bound) << c.t.name << " " << to_string(c.s);
    EXPECT_NE(f.json.find("\"set_gains_refused\""), std::string::npos) << f.json;
    EXPECT_NE(f.json.find("\"missed_ticks\": 3"), std::string::npos) << f.json;
    EXPECT_TRUE(f.example_compiles) << "examples/firmware/main.c";
  }
}

// The other models on the Cortex-M4F in single precision: an expression plant (translated f, g,
// delta1, delta2 and reference) and a URDF joint's fixed model with a translated delta1, each
// against the library's double controller on the host.
TEST_F(ExportFirmware, ExpressionPlantAndUrdfJointOnTheCortexM4Float) {
  const RunConfig motor = load_config(
      std::string(FXSMC_SOURCE_DIR) + "/configs/examples/dc_motor.toml",
      {"simulation.controller_mode=\"sampled\"", "simulation.sample_time=0.001",
       "simulation.step=0.0002", "simulation.t_final=1.0", "simulation.derivatives=\"known-input\"",
       "measurement.noise=\"gaussian\"", "measurement.noise_std=2e-4"});
  const std::vector<double> y = recorded_y(motor);
  const std::vector<double> ref =
      library_u(make_expression_plant(motor.expression_plant, expression_probe(motor)), motor, y);
  const Figures f = run_on(kM4, motor, ExportScalar::kFloat, y);
  ASSERT_TRUE(f.ran);
  ASSERT_EQ(f.u.size(), ref.size());
  const double dev = rel_dev(f.u, ref);
  std::printf("firmware m4 float, dc_motor.toml (expressions): max|du|/max|u| = %.3g; %s\n", dev,
              f.json.c_str());
  // single precision through the translated model and the laws (measured 2.1e-5; the URDF
  // joint below 1.9e-6)
  EXPECT_LE(dev, 1e-4);

  const RunConfig arm = load_config(
      std::string(FXSMC_SOURCE_DIR) + "/configs/robots/planar3.toml",
      {"plant.nominal=\"fixed\"", "simulation.controller_mode=\"sampled\"",
       "simulation.sample_time=0.001", "simulation.derivatives=\"known-input\"",
       "known_input.lipschitz=20.0", "plant.delta1=[\"1\", \"0.5*(abs(xhat2)+2)\", \"1\"]"});
  const std::vector<double> q = synthetic_y(-0.5, 1500);
  std::unique_ptr<ArmController> c = make_arm_controller(arm);
  std::vector<double> tau_lib;
  for (std::size_t k = 0; k < q.size(); ++k) {
    double qk[3] = {0.6, q[k], 1.1};
    double tau[3] = {0.0, 0.0, 0.0};
    c->update(static_cast<double>(k) * c->sample_time(), qk, tau);
    tau_lib.push_back(tau[1]);
  }
  const Figures g = run_on(kM4, arm, ExportScalar::kFloat, q, "joint2");
  ASSERT_TRUE(g.ran);
  ASSERT_EQ(g.u.size(), tau_lib.size());
  const double dev2 = rel_dev(g.u, tau_lib);
  std::printf("firmware m4 float, planar3.urdf joint2 (fixed): max|du|/max|u| = %.3g; %s\n", dev2,
              g.json.c_str());
  EXPECT_LE(dev2, 1e-4);
}
