// Expression plants (docs/plants.md): same results as the compiled manipulator, independent
// copies, an independent Python implementation reproduces a user's plant, and every bad
// expression or a vanishing g is a clear error with nothing written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/study/run.hpp"
#include "support/compare.hpp"

namespace fxsmc {
namespace {

using namespace test;  // tests/support: kCli, kSrc, fs, the process and compare helpers

static_assert(Plant<ExpressionPlant>);
static_assert(NominalModel<ExpressionModel>);
// The controller's model cannot evaluate the disturbance.
template <class M>
concept CanEvaluateD = requires(const M& m) {
  m.d(0.0, 0.0, 0.0);
};
static_assert(!CanEvaluateD<ExpressionModel>);
static_assert(CanEvaluateD<ExpressionPlant>);

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("fxsmc_expr_" + name + "_" + std::to_string(::getpid()));
}

std::string messages(const ConfigError& e) {
  std::string s;
  for (const auto& v : e.violations()) s += v.message() + "\n";
  return s;
}

/// A valid expression [plant] with one key replaced (key = "" keeps all).
std::string base_plant(const std::string& key = "", const std::string& value = "") {
  const std::vector<std::pair<std::string, std::string>> kv = {{"f", "-2*x2 - 10*sin(x1)"},
                                                               {"g", "1"},
                                                               {"d", "0"},
                                                               {"delta1", "2*(abs(xhat2) + 1)"},
                                                               {"delta2", "2*(abs(xhat2) + 1)"}};
  std::string s = "[plant]\nmodel = \"expression\"\n";
  for (const auto& [k, v] : kv) s += k + " = \"" + (k == key ? value : v) + "\"\n";
  return s;
}

// The paper's manipulator written as expressions gives the compiled plant's results. The only
// differences are rounding: sqrt(x1^2 + x2^2) vs std::hypot in d and muParser's operation order,
// ~1e-16 per evaluation; through 10^4 steps of a contracting loop they stay below 1e-12 (observed
// 9e-16). A real modelling difference (e.g. a wrong sign or constant) moves them by > 1e-3.
TEST(ExpressionPlant, ManipulatorAsExpressionsMatchesCompiled) {
  const RunConfig ce = load_config(kSrc + "/configs/examples/manipulator_expression.toml");
  const RunConfig cc = load_config(kSrc + "/configs/paper/ffsmc.toml");
  ASSERT_EQ(ce.plant_kind, PlantKind::kExpression);
  const RunOutput re = run(ce);
  const RunOutput rc = run(cc);
  ASSERT_TRUE(re.sim.status.ok());
  ASSERT_EQ(re.sim.log.size(), rc.sim.log.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < re.sim.log.size(); ++k) {
    const Signals& a = re.sim.log[k];
    const Signals& b = rc.sim.log[k];
    for (const auto& [x, y] : {std::pair{a.x1, b.x1},
                               {a.x2, b.x2},
                               {a.xhat1, b.xhat1},
                               {a.xhat2, b.xhat2},
                               {a.u, b.u},
                               {a.dhat, b.dhat},
                               {a.d, b.d},
                               {a.s2, b.s2},
                               {a.Z, b.Z}}) {
      worst = std::max(worst, std::abs(x - y));
    }
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_TRUE(near(re.metrics.ISV_u, rc.metrics.ISV_u, 1e-12, test::Tol::kRel));
  EXPECT_TRUE(near(re.metrics.IAE_e1, rc.metrics.IAE_e1, 1e-12, test::Tol::kRel));
  EXPECT_TRUE(near(re.metrics.IAE_Z, rc.metrics.IAE_Z, 1e-12, test::Tol::kRel));
}

TEST(ExpressionPlant, EvaluatesTheWrittenFormulaWithConstants) {
  const ExprConstants cs{{"k", 3.0}};
  const Expr e("k*x1^2 + sin(t) - x2/2", {"t", "x1", "x2"}, cs);
  EXPECT_DOUBLE_EQ(e(0.5, 2.0, 1.0), 3.0 * 4.0 + std::sin(0.5) - 0.5);
  const Expr r("_pi*t", {"t"}, {});
  EXPECT_DOUBLE_EQ(r(2.0), 2.0 * 3.14159265358979323846);
}

// Copies own their parser and variables: a copy keeps working after the original is gone, and
// interleaved evaluations do not interfere.
TEST(ExpressionPlant, CopiesAreIndependent) {
  auto* orig = new Expr("x1 + 10*x2", {"t", "x1", "x2"}, {});
  const Expr copy = *orig;
  EXPECT_DOUBLE_EQ((*orig)(0.0, 1.0, 2.0), 21.0);
  EXPECT_DOUBLE_EQ(copy(0.0, 3.0, 4.0), 43.0);
  EXPECT_DOUBLE_EQ((*orig)(0.0, 1.0, 2.0), 21.0);
  delete orig;
  EXPECT_DOUBLE_EQ(copy(0.0, 5.0, 6.0), 65.0);
  Expr moved = Expr(copy);
  EXPECT_DOUBLE_EQ(moved(0.0, 1.0, 1.0), 11.0);
}

// Issue 27: copies share no fault record. Three copies of sqrt(x1) evaluated at once on three
// threads, 20 000 times each: one meets x1 < 0 at step 5 000, one at step 12 000 with other
// values, one never. Each reports its own first fault (t, x1 as it was fed), the clean copy and
// the never-evaluated original none. (A record shared by the copies would hold one fault for all.)
TEST(ExpressionPlant, CopiesOnThreadsReportTheirOwnFaults) {
  const Expr orig("sqrt(x1) + t", {"t", "x1"}, {});
  std::array<Expr, 3> copy{orig, orig, orig};
  const std::array<long, 3> bad_at = {5000, 12000, -1};  // -1: never
  std::array<double, 3> sum{};
  std::vector<std::thread> th;
  for (std::size_t c = 0; c < copy.size(); ++c) {
    th.emplace_back([&, c] {
      for (long k = 0; k < 20000; ++k) {
        const double t = 1e-3 * static_cast<double>(k) + static_cast<double>(c);
        const double x1 = k == bad_at[c] ? -0.5 - static_cast<double>(c) : 1.0 + t;
        const double v = copy[c](t, x1);
        if (std::isfinite(v)) sum[c] += v;
      }
    });
  }
  for (auto& t : th) t.join();
  for (std::size_t c = 0; c < 2; ++c) {
    const ExprFault* f = copy[c].fault();
    ASSERT_NE(f, nullptr) << c;
    EXPECT_TRUE(std::isnan(f->value)) << c;
    EXPECT_EQ(f->vars[0], 1e-3 * static_cast<double>(bad_at[c]) + static_cast<double>(c)) << c;
    EXPECT_EQ(f->vars[1], -0.5 - static_cast<double>(c)) << c;
  }
  EXPECT_EQ(copy[2].fault(), nullptr);
  EXPECT_EQ(orig.fault(), nullptr);
  EXPECT_GT(sum[2], sum[0]);  // the evaluations were not optimised away
}

// The same for whole plants: two copies of one ExpressionPlant (d = log(x1)) integrated at once
// on two threads; the one driven to x1 <= 0 names its own t and x1, the other names nothing.
TEST(ExpressionPlant, PlantCopiesOnThreadsNameTheirOwnNonFiniteExpression) {
  ExpressionPlantSpec s;
  s.d = "log(x1)";
  const ExpressionPlant orig = make_expression_plant(s, ExprProbe{0.0, 1.0, 0.0, 0.0});
  std::array<ExpressionPlant, 2> copy{orig, orig};
  std::array<std::string, 2> named;
  std::vector<std::thread> th;
  for (std::size_t c = 0; c < copy.size(); ++c) {
    th.emplace_back([&, c] {
      // copy 0: x1 = 1 - t reaches 0 at t = 1 (log(0) = -inf); copy 1: x1 = 1 + t.
      for (int k = 0; k <= 2000; ++k) {
        const double t = 1e-3 * k;
        (void)copy[c].accel(t, c == 0 ? 1.0 - t : 1.0 + t, 0.0, 0.0);
      }
      named[c] = copy[c].first_non_finite();
    });
  }
  for (auto& t : th) t.join();
  EXPECT_EQ(named[0], "plant.d = \"log(x1)\" returned -inf at t = 1 s, x1 = 0, x2 = 0");
  EXPECT_EQ(named[1], "");
  EXPECT_EQ(orig.first_non_finite(), "");
}

// A run evaluates copies of one plant (the loop's, the controller's model): first_non_finite
// over them names the fault the run met first (ExprFault::order), as one shared record did.
TEST(ExpressionPlant, RunCopiesAreMergedInTheOrderTheyFaulted) {
  ExpressionPlantSpec s;
  s.f = "sqrt(x1)";
  const ExpressionPlant p = make_expression_plant(s, ExprProbe{0.0, 1.0, 0.0, 0.0});
  for (const bool controller_first : {true, false}) {
    const ExpressionPlant loop = p;          // the loop's plant
    const ExpressionModel ctrl = p.model();  // the controller's model
    const auto bad = [&](bool c) {
      return c ? ctrl.f(0.5, -1.0, 3.0) : loop.accel(0.5, -2.0, 4.0, 0.0);
    };
    (void)bad(controller_first);
    (void)bad(!controller_first);
    EXPECT_EQ(loop.first_non_finite({&ctrl}),
              controller_first
                  ? "plant.f = \"sqrt(x1)\" returned nan at t = 0.5 s, x1 = -1, x2 = 3"
                  : "plant.f = \"sqrt(x1)\" returned nan at t = 0.5 s, x1 = -2, x2 = 4");
  }
}

// A sweep builds one plant per thread: four concurrent runs give the single-thread result.
TEST(ExpressionPlant, OnePlantPerThreadGivesTheSameRun) {
  RunConfig cfg =
      load_config(kSrc + "/configs/examples/manipulator_expression.toml", {"simulation.t_final=2"});
  const double expected = run(cfg).metrics.ISV_u;
  std::vector<double> got(4, 0.0);
  std::vector<std::thread> th;
  for (std::size_t i = 0; i < got.size(); ++i)
    th.emplace_back([&, i] { got[i] = run(cfg).metrics.ISV_u; });
  for (auto& t : th) t.join();
  for (double g : got) EXPECT_EQ(g, expected);
}

// Acceptance: a plant nobody in the project wrote, checked against tools/ffsmc_reference.py, an
// independent implementation (Python, its own expression evaluation, written from eq. 12-15 and
// the backward-difference reading). Both are double precision with the same step; agreement to
// 1e-9 relative (observed ~1e-14) leaves room for different operation orders only.
void check_against_python(const std::string& cfg_path, const std::string& tag) {
  const fs::path out = temp(tag);
  ASSERT_EQ(shell(kCli + " simulate " + cfg_path + " --out " + out.string() + " > /dev/null"), 0);
  const fs::path py = temp(tag + "_py.json");
  ASSERT_EQ(shell("/usr/bin/python3 " + kSrc + "/tools/ffsmc_reference.py " + cfg_path + " > " +
                  py.string()),
            0);
  const auto m = nlohmann::json::parse(slurp((out / "metrics.json").string()));
  const auto p = nlohmann::json::parse(slurp(py.string()));
  EXPECT_EQ(m["plant"]["model"], "expression");  // metrics.json records the simulated plant
  EXPECT_TRUE(m["plant"].contains("f") && m["plant"].contains("constants"));
  for (const char* k : {"ISV_u", "IAE_e1", "IAE_e2", "IAE_ehat1", "IAE_ehat2", "IAE_xtilde1",
                        "IAE_xtilde2", "IAE_Z"}) {
    EXPECT_TRUE(near(m[k].get<double>(), p[k].get<double>(), 1e-9, test::Tol::kRel))
        << tag << " " << k;
  }
  fs::remove_all(out);
  fs::remove(py);
}

TEST(ExpressionPlant, UserPendulumMatchesIndependentPython) {
  check_against_python(kSrc + "/configs/examples/user_pendulum.toml", "pendulum");
}

// A second user plant: FTSMC, a state-dependent g and a cubic spring, written here.
TEST(ExpressionPlant, DuffingWithStateDependentGainMatchesIndependentPython) {
  const fs::path cfg = temp("duffing.toml");
  std::ofstream(cfg) << "method = \"ftsmc\"\n[simulation]\nt_final = 4.0\nstep = 0.001\n"
                        "[constants]\nk1 = 3.0\nk3 = 0.7\nc = 0.4\n"
                        "[plant]\nmodel = \"expression\"\nf = \"-k1*x1 - k3*x1^3 - c*x2\"\n"
                        "g = \"2 + cos(x1)\"\nd = \"0.4*sin(2*t)*x1 + 0.1\"\n"
                        "delta1 = \"c*(abs(xhat2) + 1.5)\"\ndelta2 = \"c*(c*(abs(xhat2) + 1.5) + "
                        "1.5)\"\neta = 1.5\n"
                        "[reference]\nmodel = \"expression\"\nx1d = \"0.3*cos(1.5*t) + 0.2\"\n"
                        "x2d = \"-0.45*sin(1.5*t)\"\nx2d_dot = \"-0.675*cos(1.5*t)\"\n"
                        "[initial]\nx1 = 1.2\nx2 = -0.4\nxhat1 = 0.5\n";
  check_against_python(cfg.string(), "duffing");
  fs::remove(cfg);
}

TEST(ExpressionConfig, UnknownVariableNamesKeyExpressionAndPosition) {
  try {
    (void)parse_config(base_plant("f", "-2*x2 - 10*sin(y1)"), "t.toml");
    FAIL() << "accepted an unknown variable";
  } catch (const ConfigError& e) {
    const std::string m = messages(e);
    EXPECT_NE(m.find("plant.f = \"-2*x2 - 10*sin(y1)\""), std::string::npos) << m;
    EXPECT_NE(m.find("\"y1\""), std::string::npos) << m;
    EXPECT_NE(m.find("position 15"), std::string::npos) << m;
    EXPECT_NE(m.find("(t, x1, x2)"), std::string::npos) << m;
  }
}

TEST(ExpressionConfig, DeltaMayNotUseTheTrueX2) {
  EXPECT_THROW((void)parse_config(base_plant("delta1", "abs(x2)"), "t.toml"), ConfigError);
  EXPECT_THROW((void)parse_config(base_plant("g", "x2"), "t.toml"), ConfigError);
}

TEST(ExpressionConfig, SyntaxErrorNamesKeyAndPosition) {
  try {
    (void)parse_config(base_plant("g", "1/(2 + x1"), "t.toml");
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = messages(e);
    EXPECT_NE(m.find("plant.g = \"1/(2 + x1\""), std::string::npos) << m;
    EXPECT_NE(m.find("position"), std::string::npos) << m;
  }
}

TEST(ExpressionConfig, NonFiniteAtTheProbePointIsAnError) {
  try {
    (void)parse_config(base_plant("delta2", "log(x1 - 2)"), "t.toml");  // x1(0) = 2
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = messages(e);
    EXPECT_NE(m.find("plant.delta2 = \"log(x1 - 2)\" evaluates to -inf"), std::string::npos) << m;
    EXPECT_NE(m.find("x1 = 2"), std::string::npos) << m;
  }
}

TEST(ExpressionConfig, MissingKeysConstantsAndForeignKeys) {
  try {
    (void)parse_config(
        "[plant]\nmodel = \"expression\"\nf = \"0\"\nJ = 2\n[constants]\nsin = 1\n2k = 1\nk = "
        "\"a\"\n",
        "t.toml");
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = messages(e);
    EXPECT_NE(m.find("plant.g = (missing) is required"), std::string::npos) << m;
    EXPECT_NE(m.find("plant.J = 2 belongs to plant.model = \"manipulator\""), std::string::npos)
        << m;
    EXPECT_NE(m.find("constants.sin = 1 uses a reserved name"), std::string::npos) << m;
    EXPECT_NE(m.find("constants.2k = 1 has a name that is not an identifier"), std::string::npos)
        << m;
    EXPECT_NE(m.find("constants.k = \"a\" must be a finite number"), std::string::npos) << m;
  }
}

TEST(ExpressionConfig, ReferenceErrors) {
  try {
    (void)parse_config(
        base_plant() + "[reference]\nmodel = \"expression\"\nx1d = \"cos(t\"\nx2d = \"x1\"\n",
        "t.toml");
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = messages(e);
    EXPECT_NE(m.find("reference.x1d = \"cos(t\""), std::string::npos) << m;
    EXPECT_NE(m.find("reference.x2d = \"x1\""), std::string::npos) << m;
    EXPECT_NE(m.find("reference.x2d_dot = (missing)"), std::string::npos) << m;
  }
}

// g = x1 with a reference at 0: x1 -> 0 makes g vanish during the run (eq. 8). The run stops with
// status g-failure (nothing is thrown: the front ends decide); its message names plant.g, t, x1 and
// the value; the value is within g_min of 0 and x1 equals it.
TEST(ExpressionRun, GReachingZeroStopsWithAClearError) {
  const std::string text =
      "[plant]\nmodel = \"expression\"\nf = \"-2*x2\"\ng = \"x1\"\nd = \"0\"\n"
      "delta1 = \"2*(abs(xhat2) + 1)\"\ndelta2 = \"2*(abs(xhat2) + 1)\"\n"
      "g_min = 0.001\n"
      "[reference]\nmodel = \"expression\"\nx1d = \"0\"\nx2d = \"0\"\nx2d_dot = \"0\"\n"
      "[initial]\nx1 = 1.0\nx2 = 0.0\n";
  const RunConfig cfg = parse_config(text, "g.toml");
  const RunOutput r = run(cfg);
  ASSERT_EQ(r.sim.status.reason, SimStatus::Reason::kGVanished) << r.sim.status.describe();
  EXPECT_LE(std::abs(r.sim.status.value), 0.001);
  EXPECT_EQ(r.sim.status.value, r.sim.status.x1);  // g = x1
  EXPECT_TRUE(r.metrics.partial);
  EXPECT_LT(r.metrics.t_final, r.sim.status.t);  // the metrics stop before the failing step
  const Violation v = g_failure_violation(cfg, r.sim.status);
  EXPECT_EQ(v.key, "plant.g");
  EXPECT_EQ(v.value, "\"x1\"");
  EXPECT_NE(v.rule.find("at t = "), std::string::npos) << v.rule;
  EXPECT_NE(v.rule.find("x1 = "), std::string::npos) << v.rule;
  EXPECT_NE(v.rule.find("plant.g_min = 0.001"), std::string::npos) << v.rule;
  // At load already when g vanishes at the initial conditions.
  EXPECT_THROW((void)parse_config(text + "", "g.toml", {"initial.x1=0.0005"}), ConfigError);
}

TEST(ExpressionRun, SignChangeOfGBetweenStepsIsCaught) {
  SimStatus s = check_g(1.0, 0.1, -0.5, 0.4, 1e-6);  // jumped over 0 between two steps
  EXPECT_EQ(s.reason, SimStatus::Reason::kGVanished);
  EXPECT_EQ(check_g(1.0, 0.1, 0.5, 0.4, 1e-6).reason, SimStatus::Reason::kOk);
  EXPECT_EQ(check_g(1.0, 0.1, 1e-7, 0.4, 1e-6).reason, SimStatus::Reason::kGVanished);
}

// Bad input: exit 2, nothing written. A g that vanishes during the run: the run stopped early,
// exit 3 (the one exit-code rule, as for a divergence), its partial output kept and marked.
TEST(ExpressionCli, BadExpressionExitsTwoAndVanishingGExitsThreeWithPartialOutput) {
  const fs::path cfg = temp("bad.toml");
  const fs::path out = temp("bad_out");
  std::ofstream(cfg) << base_plant("d", "0.1*x3");
  EXPECT_EQ(shell(kCli + " simulate " + cfg.string() + " --out " + out.string() + " 2> " +
                  out.string() + ".err"),
            2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(slurp(out.string() + ".err").find("plant.d = \"0.1*x3\""), std::string::npos);
  std::ofstream(cfg)
      << "[plant]\nmodel = \"expression\"\nf = \"-2*x2\"\ng = \"x1\"\nd = \"0\"\n"
         "delta1 = \"2\"\ndelta2 = \"2\"\n[reference]\nmodel = \"expression\"\n"
         "x1d = \"0\"\nx2d = \"0\"\nx2d_dot = \"0\"\n[initial]\nx1 = 1.0\nx2 = 0.0\n";
  EXPECT_EQ(shell(kCli + " simulate " + cfg.string() + " --out " + out.string() + " 2> " +
                  out.string() + ".err"),
            3);
  const std::string err = slurp(out.string() + ".err");
  EXPECT_NE(err.find("plant.g = \"x1\" reached g = "), std::string::npos) << err;
  EXPECT_NE(slurp((out / "metrics.json").string()).find("\"status\": \"g-failure\""),
            std::string::npos);
  fs::remove_all(out);
  fs::remove(cfg);
  fs::remove(out.string() + ".err");
}

}  // namespace
}  // namespace fxsmc
