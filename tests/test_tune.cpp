// fxsmc tune (study/tune.hpp): the optimiser wiring on ZDT1 (plain and mostly infeasible), the
// same files for 1 and 2 threads, resume after an interrupt, the bad-spec corpus, and
// best/knee.toml reproducing its pareto.csv row through `fxsmc simulate`.
#include "fxsmc/study/tune.hpp"

#include "fxsmc/study/sweep.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/compare.hpp"
#include "support/process.hpp"

namespace fxsmc {
namespace {

using namespace test;  // tests/support: kCli, kSrc, fs, the process and compare helpers

fs::path temp_dir(const std::string& name) { return test::fresh_temp("tune", name); }

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

/// ZDT1 (Zitzler, Deb, Thiele 2000) with n variables in [0, 1]: f1 = x1,
/// f2 = g (1 - sqrt(f1 / g)), g = 1 + 9 sum(x2..xn) / (n - 1); the front is g = 1:
/// f2 = 1 - sqrt(f1). With `constrained`: mean(x2..xn) <= 0.05 must hold (g <= 1.45): almost every
/// random candidate breaks it.
class Zdt1 final : public TuneEvaluator {
 public:
  explicit Zdt1(bool constrained) : constrained_(constrained) {}
  std::vector<TuneEval> evaluate(const std::vector<std::vector<double>>& xs) override {
    std::vector<TuneEval> out;
    for (const std::vector<double>& x : xs) {
      double s = 0.0;
      for (std::size_t i = 1; i < x.size(); ++i) s += x[i];
      const double mean = s / static_cast<double>(x.size() - 1);
      const double g = 1.0 + 9.0 * mean;
      TuneEval e;
      e.f = {x[0], g * (1.0 - std::sqrt(x[0] / g))};
      e.feasible = true;
      e.status = "ok";
      if (constrained_) {
        e.c = {mean};
        if (mean > 0.05) {
          e.feasible = false;
          e.violation = (mean - 0.05) / 0.05;
          e.status = "infeasible: mean > 0.05";
        }
      }
      out.push_back(e);
    }
    return out;
  }

 private:
  bool constrained_;
};

// The sanitizer build (preset asan-ubsan, -O0, FXSMC_SANITIZED) runs the ZDT1 tests' code paths
// over 12 generations instead of 120 (40 for the baselines) and checks the outputs' structure;
// the release build checks that the front is the known one and beats the baselines.
#ifdef FXSMC_SANITIZED
constexpr long kZdtGens = 12, kBaselineGens = 4;
constexpr bool kCheckFront = false;
constexpr const char* kSmallTf = "0.6";
#else
constexpr long kZdtGens = 120, kBaselineGens = 40;
constexpr bool kCheckFront = true;
constexpr const char* kSmallTf = "2.0";
#endif

TuneSpec zdt1_spec(bool constrained, std::size_t n, long pop, long gens) {
  TuneSpec s;
  s.source = "zdt1";
  s.algorithm = "nsga2";
  s.seed = 7;
  s.population = pop;
  s.generations = gens;
  for (std::size_t i = 0; i < n; ++i)
    s.params.push_back({"x" + std::to_string(i + 1), 0.0, 1.0, false, ""});
  s.scenarios.emplace_back();
  s.objectives = {{"f1", nullptr, TuneAggregate::kMean}, {"f2", nullptr, TuneAggregate::kMean}};
  if (constrained) s.constraints = {{"g_mean", "g_mean", nullptr, true, 0.05}};
  s.hash = constrained ? "zdt1c" : "zdt1";
  return s;
}

/// The front's (f1, f2) from pareto.csv (columns: n parameters, f1, f2[, constraint]).
std::vector<std::pair<double, double>> front_points(const fs::path& csv, std::size_t n) {
  std::vector<std::pair<double, double>> pts;
  const auto rows = read_csv(csv);
  for (std::size_t r = 1; r < rows.size(); ++r)
    pts.emplace_back(std::stod(rows[r][n]), std::stod(rows[r][n + 1]));
  return pts;
}

// ZDT1's front f2 = 1 - sqrt(f1), found and spread (not one corner): at least 20 points, within
// 0.02 in f2 (the tolerance of the test below), reaching f1 < 0.05 and f1 > 0.9.
void expect_zdt1_front(const std::vector<std::pair<double, double>>& pts) {
  ASSERT_GE(pts.size(), 20U);
  double lo = 1.0, hi = 0.0;
  for (const auto& [f1, f2] : pts) {
    EXPECT_NEAR(f2, 1.0 - std::sqrt(f1), 0.02) << "f1 = " << f1;
    lo = std::min(lo, f1);
    hi = std::max(hi, f1);
  }
  EXPECT_LT(lo, 0.05);
  EXPECT_GT(hi, 0.9);
}

// The known front of ZDT1 through run_tune (the same optimiser, bfe and output code as
// `fxsmc tune`). Tolerance 0.02 in f2: NSGA-II's front after 48 x 120 evaluations lies at
// g - 1 = 9 mean(x2..x6) of a few 1e-3 (f2 - (1 - sqrt f1) ~ (g - 1)(1 - sqrt(f1)/2) for small g -
// 1); a broken wiring (no selection, wrong sense, objectives swapped) misses by 0.1 or more.
TEST(Tune, Zdt1FrontIsFound) {
  const fs::path d = temp_dir("zdt1");
  const TuneSpec spec = zdt1_spec(false, 6, 48, kZdtGens);
  Zdt1 eval(false);
  TuneOptions o;
  o.out = d.string();
  const TuneSummary s = run_tune(spec, eval, o);
  ASSERT_TRUE(s.complete);
  EXPECT_EQ(s.evaluations, 48 * (kZdtGens + 1));
  const auto pts = front_points(d / "pareto.csv", 6);
  ASSERT_FALSE(pts.empty());
  if (kCheckFront) expect_zdt1_front(pts);
  const nlohmann::json meta = nlohmann::json::parse(slurp((d / "tune.json").string()));
  const auto& hv = meta.at("hypervolume").at("per_generation");
  ASSERT_EQ(hv.size(), static_cast<std::size_t>(kZdtGens + 1));
  EXPECT_GT(hv.back().get<double>(), hv.front().get<double>());
  for (std::size_t g = 1; g < hv.size(); ++g)
    EXPECT_GE(hv[g].get<double>(), hv[g - 1].get<double>());
  fs::remove_all(d);
}

// The violation-penalised objectives: with almost every random candidate infeasible, the feasible
// front is still found and spread (not flattened onto the few feasible points of generation 0).
TEST(Tune, ConstrainedFrontFoundWhenMostCandidatesInfeasible) {
  const fs::path d = temp_dir("zdt1c");
  const TuneSpec spec = zdt1_spec(true, 6, 48, kZdtGens);
  Zdt1 eval(true);
  TuneOptions o;
  o.out = d.string();
  const TuneSummary s = run_tune(spec, eval, o);
  ASSERT_TRUE(s.complete);
  const auto hist = read_csv(d / "history.csv");
  long gen0 = 0, gen0_infeasible = 0;
  for (std::size_t r = 1; r < hist.size(); ++r) {
    if (hist[r][0] != "0") continue;
    ++gen0;
    gen0_infeasible += hist[r][2].rfind("infeasible", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(gen0, 48);
  EXPECT_GE(gen0_infeasible, 47);  // P(mean of 5 uniforms <= 0.05) ~ 2e-5
  const auto rows = read_csv(d / "pareto.csv");
  ASSERT_EQ(rows[0].back(), "g_mean");
  const auto pts = front_points(d / "pareto.csv", 6);
  for (std::size_t r = 1; r < rows.size(); ++r) EXPECT_LE(std::stod(rows[r].back()), 0.05);
  if (kCheckFront) expect_zdt1_front(pts);
  fs::remove_all(d);
}

/// The hypervolume of a 2-objective front (minimised) against ref, points beyond ref dropped.
double hypervolume2(std::vector<std::pair<double, double>> pts, double r1, double r2) {
  std::sort(pts.begin(), pts.end());
  double hv = 0.0;
  // the non-dominated staircase left to right; each point adds the strip up to the next one's f1
  std::vector<std::pair<double, double>> f;
  for (const auto& p : pts) {
    if (p.first < r1 && p.second < r2 && (f.empty() || p.second < f.back().second)) f.push_back(p);
  }
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double right = i + 1 < f.size() ? f[i + 1].first : r1;
    hv += (right - f[i].first) * (r2 - f[i].second);
  }
  return hv;
}

// The goal "a larger hypervolume than random and Latin-hypercube search at equal budget", small:
// ZDT1, 48 x 40 (1968 evaluations) per method, 3 seeds, reference point (1.1, 1.1).
TEST(Tune, Nsga2BeatsRandomAndLhsAtEqualBudget) {
  const fs::path d = temp_dir("baselines");
  for (const std::uint64_t seed : {1U, 2U, 3U}) {
    std::map<std::string, double> hv;
    for (const std::string alg : {"nsga2", "random", "lhs"}) {
      TuneSpec spec = zdt1_spec(false, 6, 48, kBaselineGens);
      spec.algorithm = alg;
      spec.seed = seed;
      Zdt1 eval(false);
      TuneOptions o;
      o.out = (d / (alg + std::to_string(seed))).string();
      const TuneSummary s = run_tune(spec, eval, o);
      ASSERT_TRUE(s.complete);
      EXPECT_EQ(s.evaluations, 48 * (kBaselineGens + 1)) << alg;
      hv[alg] = hypervolume2(front_points(fs::path(o.out) / "pareto.csv", 6), 1.1, 1.1);
    }
    if (kCheckFront) {
      EXPECT_GT(hv["nsga2"], hv["random"]) << "seed " << seed;
      EXPECT_GT(hv["nsga2"], hv["lhs"]) << "seed " << seed;
      EXPECT_GT(hv["random"], 0.0);
      EXPECT_GT(hv["lhs"], 0.0);
    }
  }
  fs::remove_all(d);
}

// A small paper-case spec: FFSMC, 2 s runs (0.6 s in the sanitizer build), two scenarios, a
// settling constraint, a tie.
std::string small_spec(const fs::path& dir, const std::string& algorithm = "nsga2", long pop = 8,
                       long gens = 4) {
  fs::create_directories(dir);
  const fs::path p = dir / "spec.toml";
  std::ofstream(p)
      << "base = \"" FXSMC_SOURCE_DIR "/configs/paper/ffsmc.toml\"\nseed = 3\n"
      << "[optimizer]\nalgorithm = \"" << algorithm << "\"\npopulation = " << pop
      << "\ngenerations = " << gens << "\n"
      << "[parameters]\n\"gains.a[0]\" = [1.0, 60.0]\n\"gains.a[1]\" = \"gains.a[0]\"\n"
         "\"gains.iota[0]\" = { low = 0.01, high = 10.0, scale = \"log\" }\n"
      << "[[scenario]]\n\"simulation.t_final\" = " << kSmallTf << "\n"
      << "[[scenario]]\n\"simulation.t_final\" = " << kSmallTf
      << "\n\"initial.x1\" = -1.0\n"
         "\"plant.J\" = 1.2\n"
         "[objectives]\nIAE_e1 = \"mean\"\nISV_u = \"max\"\n"
         "[constraints]\n\"convergence.e1\" = { max = 1.0 }\n";
  return p.string();
}

TEST(Tune, SameFilesForOneAndTwoThreads) {
  const fs::path d = temp_dir("threads");
  const std::string spec = small_spec(d);
  const fs::path a = d / "a", b = d / "b";
  ASSERT_EQ(shell(kCli + " tune " + spec + " --out " + a.string() + " --threads 1 --no-plot" +
                  " > /dev/null"),
            0);
  ASSERT_EQ(shell(kCli + " tune " + spec + " --out " + b.string() + " --threads 2 --no-plot" +
                  " > /dev/null"),
            0);
  for (const char* f : {"pareto.csv", "history.csv", "best/knee.toml", "best/IAE_e1.toml"}) {
    const std::string x = slurp((a / f).string());
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_EQ(x, slurp((b / f).string())) << f;
  }
  EXPECT_EQ(read_csv(a / "history.csv").size(), 1U + 8U * 5U);
  const auto header = read_csv(a / "pareto.csv").front();
  const std::vector<std::string> want = {"gains.a[0]", "gains.a[1]", "gains.iota[0]",
                                         "IAE_e1",     "ISV_u",      "convergence.e1"};
  EXPECT_EQ(header, want);
  // A second run into the same folder is refused (exit 2), --force starts over.
  EXPECT_EQ(shell(kCli + " tune " + spec + " --out " + a.string() + " --no-plot 2> /dev/null" +
                  " > /dev/null"),
            2);
  EXPECT_EQ(shell(kCli + " tune " + spec + " --out " + a.string() + " --force --no-plot" +
                  " > /dev/null"),
            0);
  EXPECT_EQ(slurp((a / "pareto.csv").string()), slurp((b / "pareto.csv").string()));
  fs::remove_all(d);
}

// Interrupted by a stop request after generation 0 and by a generation limit after two more,
// resumed from the checkpoint each time: the same files as one uninterrupted run.
TEST(Tune, ResumeGivesTheSameFront) {
  const fs::path d = temp_dir("resume");
  for (const std::string alg : {"nsga2", "sade"}) {
    const bool multi = alg == "nsga2";
    std::string text = slurp(small_spec(d / alg, alg, 8, 5));
    if (!multi) {
      text = text.substr(0, text.find("[objectives]")) + "[objectives]\nIAE_e1 = \"mean\"\n";
      std::ofstream(d / alg / "spec.toml") << text;
    }
    const TuneSpec spec = load_tune_spec((d / alg / "spec.toml").string());
    SpecEvaluator eval(spec, EngineKind::kSimd, 2);
    TuneOptions full;
    full.out = (d / alg / "full").string();
    ASSERT_TRUE(run_tune(spec, eval, full).complete);

    TuneOptions part = full;
    part.out = (d / alg / "part").string();
    StopSource stop;
    stop.request(2);
    const TuneSummary s1 = run_tune(spec, eval, part, &stop);
    EXPECT_TRUE(s1.interrupted);
    EXPECT_EQ(s1.generations_done, 0);
    EXPECT_TRUE(fs::exists(d / alg / "part" / "checkpoint.json"));
    EXPECT_FALSE(fs::exists(d / alg / "part" / "pareto.csv"));
    part.resume = true;
    part.stop_after = 2;
    const TuneSummary s2 = run_tune(spec, eval, part);
    EXPECT_TRUE(s2.interrupted);
    EXPECT_EQ(s2.generations_done, 2);
    part.stop_after = 0;
    const TuneSummary s3 = run_tune(spec, eval, part);
    ASSERT_TRUE(s3.complete);
    EXPECT_TRUE(s3.resumed);
    for (const char* f : {"pareto.csv", "history.csv", "best/knee.toml"}) {
      EXPECT_EQ(slurp((d / alg / "full" / f).string()), slurp((d / alg / "part" / f).string()))
          << alg << " " << f;
    }
  }
  fs::remove_all(d);
}

/// small_spec() for `alg`, with one objective for the single-objective algorithms.
TuneSpec small_spec_of(const fs::path& dir, const std::string& alg, long pop, long gens) {
  std::string text = slurp(small_spec(dir, alg, pop, gens));
  if (alg == "cmaes" || alg == "sade" || alg == "pso") {
    text = text.substr(0, text.find("[objectives]")) + "[objectives]\nIAE_e1 = \"mean\"\n";
    std::ofstream(dir / "spec.toml") << text;
  }
  return load_tune_spec((dir / "spec.toml").string());
}

// parallel_for's one pool (src/study/pool.cpp): every index once per call, call after call; a
// nested call runs in its caller's thread; the first exception is rethrown after every index ran.
TEST(Tune, ParallelForPoolRunsEveryIndexAndRethrows) {
  for (int rep = 0; rep < 3; ++rep) {
    std::vector<int> hit(1000, 0);
    parallel_for(1000, 2, [&](long i) {
      std::vector<int> inner(3, 0);
      parallel_for(3, 2, [&](long j) { ++inner[static_cast<std::size_t>(j)]; });
      hit[static_cast<std::size_t>(i)] = inner[0] + inner[1] + inner[2];
    });
    EXPECT_EQ(std::count(hit.begin(), hit.end(), 3), 1000);
  }
  std::vector<int> ran(100, 0);
  EXPECT_THROW(parallel_for(100, 2,
                            [&](long i) {
                              ran[static_cast<std::size_t>(i)] = 1;
                              if (i == 17) throw std::runtime_error("17");
                            }),
               std::runtime_error);
  EXPECT_EQ(std::count(ran.begin(), ran.end(), 1), 100);
}

// CMA-ES and SADE evaluate a generation's points in one batch found by a dry run
// (TuneOptions::speculate): the same files, bit for bit, as evaluating one point at a time as
// pagmo asks; every point asked for is either found (a hit) or evaluated then (a miss). (MOEA/D
// asks one at a time: src/study/tune_pagmo_module.cpp.)
TEST(Tune, SpeculationGivesTheSameFilesAsOneAtATime) {
  const fs::path d = temp_dir("speculate");
  for (const std::string alg : {"cmaes", "sade"}) {
    const TuneSpec spec = small_spec_of(d / alg, alg, 8, 4);
    SpecEvaluator eval(spec, EngineKind::kSimd, 2);
    TuneOptions one;
    one.out = (d / alg / "one").string();
    one.speculate = false;
    const TuneSummary s1 = run_tune(spec, eval, one);
    ASSERT_TRUE(s1.complete) << alg;
    EXPECT_EQ(s1.speculated, 0) << alg;
    TuneOptions ahead = one;
    ahead.out = (d / alg / "ahead").string();
    ahead.speculate = true;
    const TuneSummary s2 = run_tune(spec, eval, ahead);
    ASSERT_TRUE(s2.complete) << alg;
    EXPECT_GT(s2.speculated, 0) << alg;
    EXPECT_EQ(s2.hits + s2.misses, s2.evaluations - spec.population) << alg;
    std::cout << alg << ": " << s2.hits << " hits, " << s2.misses << " misses of " << s2.speculated
              << " evaluated ahead\n";
    for (const char* f : {"pareto.csv", "history.csv", "best/knee.toml"}) {
      const std::string x = slurp((d / alg / "one" / f).string());
      EXPECT_FALSE(x.empty()) << alg << " " << f;
      EXPECT_EQ(x, slurp((d / alg / "ahead" / f).string())) << alg << " " << f;
    }
  }
  fs::remove_all(d);
}

// A stop request in mid-batch ends the tune after the chunk of runs under way (16 runs), not
// after the generation: 16 candidates x 2 scenarios are 2 chunks a generation; a stop during
// generation 1's first chunk leaves its second unrun, the checkpoint at generation 0, and a
// resume gives the files of an uninterrupted run (nsga2: pagmo's batch; sade: the dry run's).
TEST(Tune, StopRequestEndsTheTuneWithinOneBatch) {
  const fs::path d = temp_dir("stopbatch");
  for (const std::string alg : {"nsga2", "sade"}) {
    const TuneSpec spec = small_spec_of(d / alg, alg, 16, 3);
    SpecEvaluator eval(spec, EngineKind::kSimd, 1);
    TuneOptions full;
    full.out = (d / alg / "full").string();
    ASSERT_TRUE(run_tune(spec, eval, full).complete);

    StopSource stop;
    long chunks = 0;
    eval.after_chunk = [&] {
      if (++chunks == 3) stop.request(2);  // the first chunk of generation 1
    };
    TuneOptions part = full;
    part.out = (d / alg / "part").string();
    const TuneSummary s1 = run_tune(spec, eval, part, &stop);
    EXPECT_TRUE(s1.interrupted) << alg;
    EXPECT_EQ(s1.generations_done, 0) << alg;
    EXPECT_EQ(s1.evaluations, 16) << alg;
    EXPECT_EQ(chunks, 3) << alg << ": no chunk starts after the stop";
    EXPECT_TRUE(fs::exists(d / alg / "part" / "checkpoint.json"));
    EXPECT_FALSE(fs::exists(d / alg / "part" / "pareto.csv"));
    eval.after_chunk = nullptr;
    part.resume = true;
    ASSERT_TRUE(run_tune(spec, eval, part).complete) << alg;
    for (const char* f : {"pareto.csv", "history.csv", "best/knee.toml"}) {
      EXPECT_EQ(slurp((d / alg / "full" / f).string()), slurp((d / alg / "part" / f).string()))
          << alg << " " << f;
    }
  }
  fs::remove_all(d);
}

// A resume of another spec, or on another engine, is refused; of the same, it is accepted.
TEST(Tune, ResumeOfAnotherSpecIsRefused) {
  const fs::path d = temp_dir("other");
  const std::string a = small_spec(d / "a");
  const std::string b = small_spec(d / "b", "nsga2", 8, 5);
  const fs::path out = d / "o";
  ASSERT_EQ(shell(kCli + " tune " + a + " --out " + out.string() + " --no-plot > /dev/null"), 0);
  const test::Outcome r =
      test::run_cli({kCli, "tune", b, "--out", out.string(), "--resume", "--no-plot"});
  EXPECT_EQ(r.code, 2) << r.describe();
  EXPECT_NE(r.err.find("holds a tune of a different spec"), std::string::npos) << r.err;
  // ... and so is one on another engine (they agree to ~1e-10 only, not to the bit)
  const test::Outcome e = test::run_cli(
      {kCli, "tune", a, "--out", out.string(), "--resume", "--no-plot", "--engine", "scalar"});
  EXPECT_EQ(e.code, 2) << e.describe();
  EXPECT_NE(e.err.find("resume it with the same engine"), std::string::npos) << e.err;
  const test::Outcome same =
      test::run_cli({kCli, "tune", a, "--out", out.string(), "--resume", "--no-plot"});
  EXPECT_EQ(same.code, 0) << same.describe();
  fs::remove_all(d);
}

// Every file of tests/data/bad_tune: exit 2, the expected message(s), nothing written.
TEST(Tune, BadSpecsAreRejected) {
  const fs::path d = temp_dir("bad");
  int n = 0;
  for (const auto& e : fs::directory_iterator(FXSMC_SOURCE_DIR "/tests/data/bad_tune")) {
    if (e.path().extension() != ".toml") continue;
    ++n;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    const std::size_t at = first.find("| expect: ");
    ASSERT_NE(at, std::string::npos) << e.path();
    const std::string expect = first.substr(at + 10);
    const fs::path out = d / e.path().stem();
    const test::Outcome r = test::run_cli({kCli, "tune", e.path().string(), "--out", out.string()});
    EXPECT_TRUE(r.exited && r.code == 2) << e.path() << ": " << r.describe();
    EXPECT_NE(r.err.find(expect), std::string::npos) << e.path() << ": " << r.err;
    EXPECT_NE(r.err.find("fxsmc: error: "), std::string::npos) << e.path();
    EXPECT_FALSE(fs::exists(out)) << e.path();
  }
  EXPECT_GE(n, 20);
  fs::remove_all(d);
}

// best/knee.toml is a complete run configuration: `fxsmc simulate` of it once per scenario (the
// scenario's overrides given with --set) gives the knee's objectives and constraint of
// pareto.csv. The tune ran on the scalar engine, the same run path as simulate: the values agree
// to the last bit but for the mean's summation order (1e-12 relative).
TEST(Tune, KneeTomlReproducesItsParetoRow) {
  const fs::path d = temp_dir("knee");
  const std::string spec = small_spec(d);
  const fs::path out = d / "o";
  ASSERT_EQ(shell(kCli + " tune " + spec + " --out " + out.string() +
                  " --engine scalar --no-plot > /dev/null"),
            0);
  const nlohmann::json meta = nlohmann::json::parse(slurp((out / "tune.json").string()));
  const nlohmann::json& knee = meta.at("best").at("knee");
  // The knee is a row of pareto.csv.
  const auto rows = read_csv(out / "pareto.csv");
  bool found = false;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    found = found || std::stod(rows[r][0]) == knee.at("gains.a[0]").get<double>();
  }
  EXPECT_TRUE(found);
  const std::string tf = std::string("simulation.t_final=") + kSmallTf;  // small_spec's
  const std::vector<std::vector<std::string>> scen = {{tf}, {tf, "initial.x1=-1.0", "plant.J=1.2"}};
  double iae = 0.0, isv = 0.0, conv = 0.0;
  for (std::size_t s = 0; s < scen.size(); ++s) {
    const fs::path sd = d / ("sim" + std::to_string(s));
    std::string cmd =
        kCli + " simulate " + (out / "best" / "knee.toml").string() + " --out " + sd.string();
    for (const std::string& o : scen[s]) cmd += " --set " + o;
    ASSERT_EQ(shell(cmd + " > /dev/null"), 0) << cmd;
    const nlohmann::json m = nlohmann::json::parse(slurp((sd / "metrics.json").string()));
    iae += m.at("IAE_e1").get<double>() / 2.0;
    isv = std::max(isv, m.at("ISV_u").get<double>());
    conv = std::max(conv, m.at("convergence").at("e1").get<double>());
  }
  EXPECT_TRUE(test::near(iae, knee.at("IAE_e1").get<double>(), 1e-12 * iae));
  EXPECT_EQ(isv, knee.at("ISV_u").get<double>());
  EXPECT_EQ(conv, knee.at("convergence.e1").get<double>());
  fs::remove_all(d);
}

// A multi-joint base (issue 17: URDF configurations): "<metric>_<j>" is joint j's metric, the
// plain name the worst joint's; best/knee.toml runs from its own folder (the URDF path made
// absolute) and reproduces the knee's row per joint. A joint the base does not have is refused.
TEST(Tune, UrdfBaseTunesPerJointMetrics) {
  const fs::path d = temp_dir("urdf");
  fs::create_directories(d);
  const std::string head = "base = \"" FXSMC_SOURCE_DIR
                           "/configs/robots/two_link.toml\"\nseed = 3\n"
                           "[optimizer]\nalgorithm = \"nsga2\"\npopulation = 8\ngenerations = 1\n"
                           "[parameters]\n\"gains.a[0]\" = [5.0, 60.0]\n"
                           "\"gains.iota[0]\" = { low = 0.1, high = 10.0, scale = \"log\" }\n"
                           "[[scenario]]\n\"simulation.t_final\" = 0.5\n";
  std::ofstream(d / "spec.toml") << head
                                 << "[objectives]\nIAE_e1_1 = \"mean\"\nIAE_e1 = \"max\"\n"
                                    "[constraints]\nISV_u_2 = { max = 1e9 }\n";
  const fs::path out = d / "o";
  ASSERT_EQ(shell(kCli + " tune " + (d / "spec.toml").string() + " --out " + out.string() +
                  " --no-plot > /dev/null"),
            0);
  const auto rows = read_csv(out / "pareto.csv");
  const std::vector<std::string> want = {"gains.a[0]", "gains.iota[0]", "IAE_e1_1", "IAE_e1",
                                         "ISV_u_2"};
  ASSERT_EQ(rows.front(), want);
  const nlohmann::json knee =
      nlohmann::json::parse(slurp((out / "tune.json").string())).at("best").at("knee");
  const fs::path sd = d / "sim";
  ASSERT_EQ(shell("cd " + (out / "best").string() + " && " + kCli + " simulate knee.toml --out " +
                  sd.string() + " --set simulation.t_final=0.5 > /dev/null"),
            0);
  const nlohmann::json m = nlohmann::json::parse(slurp((sd / "metrics.json").string()));
  const double j1 = m.at("joints").at(0).at("IAE_e1").get<double>();
  const double j2 = m.at("joints").at(1).at("IAE_e1").get<double>();
  EXPECT_EQ(knee.at("IAE_e1_1").get<double>(), j1);  // one scenario: the mean is the value
  EXPECT_EQ(knee.at("IAE_e1").get<double>(), std::max(j1, j2));
  EXPECT_EQ(knee.at("ISV_u_2").get<double>(), m.at("joints").at(1).at("ISV_u").get<double>());
  EXPECT_NE(j1, j2);  // the two joints differ, so the suffix picks one
  std::ofstream(d / "bad.toml") << head << "[objectives]\nIAE_e1_3 = \"mean\"\n";
  const test::Outcome r =
      test::run_cli({kCli, "tune", (d / "bad.toml").string(), "--out", (d / "o2").string()});
  EXPECT_TRUE(r.exited && r.code == 2) << r.describe();
  EXPECT_NE(r.err.find("objectives.IAE_e1_3 = 'mean' names joint 3; the base has joints 1 to 2"),
            std::string::npos)
      << r.err;
  fs::remove_all(d);
}

TEST(Tune, MetricNamesResolveThroughTheMetricTable) {
  EXPECT_EQ(find_json_metric("IAE_e1"), find_metric("IAE_e1"));
  EXPECT_EQ(find_json_metric("convergence.e1"), find_metric("conv_e1"));
  EXPECT_EQ(find_json_metric("chattering.u.tv_per_s"), find_metric("tv_u"));
  EXPECT_EQ(find_json_metric("conv_e1"), nullptr);  // the CSV name is not a metrics.json path
  EXPECT_EQ(find_json_metric("convergence.s1"), nullptr);  // not in metrics.json
}

// Issue 29: tune over a URDF robot's per-joint parameters ([jointN.gains]); the best
// configurations it writes hold the joint tables and `fxsmc simulate` runs them.
TEST(Tune, PerJointParametersOfAUrdfRobot) {
  const fs::path d = temp_dir("per_joint");
  fs::create_directories(d);
  const fs::path spec = d / "spec.toml";
  std::ofstream(spec) << "base = \"" << kSrc << "/configs/robots/planar3.toml\"\n"
                      << "seed = 3\n[optimizer]\nalgorithm = \"pso\"\npopulation = 6\n"
                      << "generations = 2\n[parameters]\n\"joint2.gains.a[0]\" = [1.0, 40.0]\n"
                      << "\"joint3.gains.c[0]\" = { low = 0.1, high = 10.0, scale = \"log\" }\n"
                      << "[[scenario]]\n\"simulation.t_final\" = 0.2\n[objectives]\n"
                      << "IAE_e1 = \"mean\"\n";
  ASSERT_EQ(shell(kCli + " tune " + spec.string() + " --out " + (d / "out").string() +
                  " > /dev/null 2>&1"),
            0);
  const fs::path best = d / "out/best/IAE_e1.toml";
  ASSERT_TRUE(fs::exists(best));
  const std::string text = slurp(best.string());
  EXPECT_NE(text.find("[joint2.gains]"), std::string::npos) << text;
  EXPECT_NE(text.find("[joint3.gains]"), std::string::npos) << text;
  EXPECT_EQ(shell(kCli + " simulate " + best.string() + " --out " + (d / "sim").string() +
                  " --set simulation.t_final=0.2 > /dev/null 2>&1"),
            0);
  EXPECT_TRUE(fs::exists(d / "sim/joint3/metrics.json") || fs::exists(d / "sim/metrics.json"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace fxsmc
