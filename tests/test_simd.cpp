// The batch engine (issue 14): the SIMD engine's metrics against the scalar engine's, at every
// instruction-set level this CPU has (capped by set_simd_cap), over the three methods, both
// derivative readings, levant, an expression plant, a sampled configuration, per-lane gains,
// plants and t_final, and lanes that part ways (one diverges, one stops early).
//
// Tolerance: the scalar engine uses glibc's pow/sin; a lane uses exp(e log|x|) and xsimd's
// exp/log/sin (within 1 ulp, docs/vector-math.md). The last-bit differences grow through the
// chattering loop: the integrals (IAE, ISV) stay within 1e-10 relative; the total variations of
// u and d̂ (sums of |Δu| over 10^4 sign switches) and IAE_x̃1 (an integral of a quantity at the
// 1e-6 level) within 5e-9, and so does every metric of the observer reading (measured 2.1e-9).
// The convergence times and t_end are equal (a time on the grid).
#include <gtest/gtest.h>

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/schema.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/study/batch.hpp"
#include "fxsmc/study/run.hpp"
#include "support/process.hpp"

namespace fxsmc {
namespace {

RunConfig paper(const std::string& method, std::vector<std::string> sets = {}) {
  return load_config(FXSMC_SOURCE_DIR "/configs/paper/" + method + ".toml", sets);
}

// The sanitizer build (preset asan-ubsan, -O0) and the emulated CPUs of scripts/qemu_check.sh
// (environment FXSMC_TEST_QUICK=1) run every case over a quarter of its t_final: their kernels run
// ~20x slower, and the memory and UB checks, or the instruction-set check, see the same code paths
// in a quarter of the time. The total variations of those shorter runs are sums over fewer
// switches, so their relative agreement is looser (measured up to 1.3e-8 natively, 6.0e-8 for
// tv_dhat = 1.1e-4 of an observer-reading case under qemu as a CPU without FMA, whose libm takes
// other code paths): the release build checks the tolerances below at full length, the quick runs
// check them 40x looser.
bool quick() {
#ifdef FXSMC_SANITIZED
  return true;
#else
  const char* q = std::getenv("FXSMC_TEST_QUICK");
  return q != nullptr && std::string_view(q) == "1";
#endif
}
const double kTimeScale = quick() ? 0.25 : 1.0;
const double kLoose = quick() ? 2e-7 : 5e-9;
std::string t_final(double full) {
  return "simulation.t_final=" + std::to_string(full * kTimeScale);
}

std::vector<RunConfig> agreement_cases() {
  const std::string tf = t_final(10.0);
  std::vector<RunConfig> c;
  for (const char* m : {"ffsmc", "ftsmc", "ofsmc"}) {
    for (const char* d : {"backward-difference", "observer"}) {
      const std::string src = std::string("simulation.derivatives=\"") + d + "\"";
      c.push_back(paper(m, {tf, src}));
      c.push_back(paper(m, {tf, src, "initial.x1=-1.5", "initial.x2=0.5"}));
      c.push_back(paper(m, {tf, src, "gains.a[0]=12.0", "gains.iota[0]=0.3", "plant.J=1.3"}));
    }
  }
  c.push_back(paper("ffsmc", {tf, "simulation.derivatives=\"levant\""}));
  c.push_back(paper("ffsmc", {t_final(3.5)}));  // its own t_final in a batch
  c.push_back(paper("ffsmc", {tf, "gains.beta1=0.6", "plant.d_sin_freq=7.0"}));
  c.push_back(paper("ffsmc", {tf, "simulation.max_abs=150.0"}));  // |u(0)| = 188: stops at once
  c.push_back(paper("ffsmc", {tf, "simulation.max_abs=150.0", "initial.x1=0.5"}));
  c.push_back(paper(
      "ffsmc", {tf, "simulation.controller_mode=\"sampled\"", "simulation.sample_time=0.002"}));
  // Diverges mid-run (forward Euler at 20 h), alone in its batch with a variant of itself.
  c.push_back(load_config(FXSMC_SOURCE_DIR "/configs/examples/unstable.toml", {tf}));
  c.push_back(
      load_config(FXSMC_SOURCE_DIR "/configs/examples/unstable.toml", {tf, "initial.x1=1.0"}));
  c.push_back(load_config(FXSMC_SOURCE_DIR "/configs/examples/manipulator_expression.toml", {tf}));
  c.push_back(load_config(FXSMC_SOURCE_DIR "/configs/examples/manipulator_expression.toml",
                          {tf, "initial.x1=1.0"}));
  return c;
}

double tolerance(std::string_view metric, const RunConfig& c) {
  // Sampled mode in lanes: the tolerances tests/test_simd_sampled.cpp measures and states (a
  // last-bit difference flips the held u's sign at a sample; quantised backward differences turn
  // a count into a kick of q / Ts^2; docs/sweeps.md, "Sampled mode in lanes").
  if (c.sim.mode == ControllerMode::kSampled) {
    switch (c.controller.derivatives) {
      case DerivativeSource::kKnownInput:
        return 1e-9;
      case DerivativeSource::kObserver:
        return c.sim.switching == Switching::kExplicit ? 1e-5 : 1e-9;
      case DerivativeSource::kLevant:
        return 2e-7;
      case DerivativeSource::kBackwardDifference:
      case DerivativeSource::kOracle:
        return c.extras.measurement.counts_per_rev > 0 ? 5e-2 : 2e-8;
    }
  }
  if (metric == "tv_u" || metric == "tv_dhat" || metric == "IAE_xtilde1") return kLoose;
  // The observer reading (interp-7: d̂ blind, σ chattering at the step) grows the differences
  // more: measured up to 2.1e-9 (FTSMC) and 1.7e-10 (FFSMC) here.
  if (c.controller.derivatives == DerivativeSource::kObserver) return kLoose;
  return 1e-10;
}

void expect_agree(const std::vector<RunConfig>& cases, SimdLevel cap) {
  std::vector<const RunConfig*> ptrs;
  for (const RunConfig& c : cases) ptrs.push_back(&c);
  set_simd_cap(cap);
  const std::vector<RunSummary> simd = run_summaries(ptrs, false, EngineKind::kSimd);
  set_simd_cap(std::nullopt);
  const std::vector<RunSummary> scalar = run_summaries(ptrs, false, EngineKind::kScalar);
  ASSERT_EQ(simd.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    EXPECT_EQ(simd[i].status.reason, scalar[i].status.reason);
    EXPECT_EQ(simd[i].status.signal, scalar[i].status.signal);
    EXPECT_EQ(simd[i].status.t, scalar[i].status.t);
    EXPECT_EQ(simd[i].metrics.partial, scalar[i].metrics.partial);
    for (const MetricDef& d : kMetricTable) {
      const std::optional<double> a = d.get(simd[i].metrics), b = d.get(scalar[i].metrics);
      ASSERT_EQ(a.has_value(), b.has_value()) << d.name;
      if (!a || std::isnan(*b)) continue;  // hf_share is NaN without the spectrum
      const double rel = std::abs(*a - *b) / std::max(std::abs(*b), 1e-300);
      EXPECT_LE(rel, tolerance(d.name, cases[i])) << d.name << ": simd " << *a << ", scalar " << *b;
    }
  }
}

TEST(SimdAgreement, Sse2) { expect_agree(agreement_cases(), SimdLevel::kSse2); }

TEST(SimdAgreement, Avx2) {
  if (detected_simd_level() < SimdLevel::kAvx2) GTEST_SKIP() << "this CPU has no AVX2 + FMA";
  expect_agree(agreement_cases(), SimdLevel::kAvx2);
}

TEST(SimdAgreement, Avx512) {
  if (detected_simd_level() < SimdLevel::kAvx512) GTEST_SKIP() << "this CPU has no AVX-512F";
  expect_agree(agreement_cases(), SimdLevel::kAvx512);
}

TEST(SimdAgreement, CapScalarIsTheScalarEngine) {
  const std::vector<RunConfig> cases = {paper("ffsmc"), paper("ofsmc")};
  std::vector<const RunConfig*> ptrs{&cases[0], &cases[1]};
  set_simd_cap(SimdLevel::kScalar);
  EXPECT_EQ(simd_level(), SimdLevel::kScalar);
  const std::vector<RunSummary> a = run_summaries(ptrs, false, EngineKind::kSimd);
  set_simd_cap(std::nullopt);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const RunSummary b = run_summary(cases[i], false);
    EXPECT_EQ(a[i].metrics.ISV_u, b.metrics.ISV_u);  // bit for bit: the same code
    EXPECT_EQ(a[i].metrics.IAE_e1, b.metrics.IAE_e1);
  }
}

// A lane's result does not depend on its neighbours: the same run alone (padded batch) and
// among others gives the same bits (results.csv is then the same for any threads / ranks).
TEST(SimdLanes, IndependentOfGrouping) {
  const RunConfig a = paper("ffsmc", {"initial.x1=0.7"});
  const RunConfig b = paper("ffsmc", {"gains.beta1=0.6", "plant.d_sin_freq=7.0"});
  const RunConfig c = paper("ffsmc", {"simulation.t_final=2.0"});
  const std::vector<RunSummary> alone = run_summaries({&a}, false, EngineKind::kSimd);
  const std::vector<RunSummary> mixed = run_summaries({&b, &c, &a, &b}, false, EngineKind::kSimd);
  EXPECT_EQ(alone[0].metrics.ISV_u, mixed[2].metrics.ISV_u);
  EXPECT_EQ(alone[0].metrics.IAE_e1, mixed[2].metrics.IAE_e1);
  EXPECT_EQ(alone[0].metrics.chatter_u.tv_per_s, mixed[2].metrics.chatter_u.tv_per_s);
  EXPECT_EQ(mixed[0].metrics.ISV_u, mixed[3].metrics.ISV_u);
  EXPECT_DOUBLE_EQ(mixed[1].metrics.t_final, 2.0);  // its own t_final
}

TEST(SimdLanes, MismatchNamesTheField) {
  EXPECT_EQ(batch_mismatch(paper("ffsmc"), paper("ffsmc", {"initial.x1=1.0"})), "");
  EXPECT_EQ(batch_mismatch(paper("ffsmc"), paper("ftsmc")), "method");
  // a run the batch engine does not take is named by the key that keeps it out
  EXPECT_EQ(
      batch_mismatch(paper("ffsmc"), paper("ffsmc", {"simulation.controller_mode=\"sampled\""})),
      "simulation.controller_mode");  // sampled runs are batched, with each other

  EXPECT_EQ(batch_mismatch(load_config(FXSMC_SOURCE_DIR "/configs/examples/two_link.toml"),
                           paper("ffsmc")),
            "plant.model");
  EXPECT_EQ(batch_mismatch(paper("ffsmc"), paper("ffsmc", {"simulation.step=0.0005"})),
            "simulation.step");
}

TEST(SimdLevel, ParsesAndCaps) {
  SimdLevel l{};
  EXPECT_TRUE(parse_enum(std::string_view("avx2"), l));
  EXPECT_EQ(l, SimdLevel::kAvx2);
  EXPECT_FALSE(parse_enum(std::string_view("avx3"), l));
  set_simd_cap(SimdLevel::kSse2);
  EXPECT_EQ(simd_level(), SimdLevel::kSse2);
  EXPECT_EQ(simd_width(simd_level()),
            2 * simd_registers(SimdLevel::kSse2));  // 2 doubles a register
  set_simd_cap(std::nullopt);
  EXPECT_EQ(simd_level(), detected_simd_level());
}

// Why 5e-9 and not 1e-10 for the metrics tolerance() loosens: one ulp of x1(0) alone moves them
// by more than 1e-10 in the scalar engine itself (measured 1.2e-10 tv_u, 2.0e-10 tv_dhat and
// 2.7e-10 IAE_Z of the observer reading), so no code that is not bit-identical to the scalar
// engine can promise 1e-10 there. (Not in the qemu filter: glibc picks other pow/sin there.)
double max_rel_change(const RunConfig& a, const RunConfig& b, std::vector<std::string_view> only) {
  const RunSummary ra = run_summary(a, false), rb = run_summary(b, false);
  double worst = 0.0;
  for (const MetricDef& d : kMetricTable) {
    if (!only.empty() && std::find(only.begin(), only.end(), d.name) == only.end()) continue;
    const std::optional<double> x = d.get(ra.metrics), y = d.get(rb.metrics);
    if (!x || !y || std::isnan(*x) || *x == 0.0) continue;
    worst = std::max(worst, std::abs(*x - *y) / std::abs(*x));
  }
  return worst;
}

TEST(SimdConditioning, OneUlpOfX1MovesTheLooserMetricsByMoreThan1e10) {
  const std::string ulp = "initial.x1=2.0000000000000004";  // nextafter(2, 3)
  EXPECT_GT(max_rel_change(paper("ffsmc"), paper("ffsmc", {ulp}), {"tv_u", "tv_dhat"}), 1e-10);
  const std::string obs = "simulation.derivatives=\"observer\"";
  EXPECT_GT(max_rel_change(paper("ffsmc", {obs}), paper("ffsmc", {obs, ulp}), {}), 1e-10);
}

// Every configuration key either splits a batch (batch_mismatch names a field) or is honoured per
// lane: a run whose key differs from lane 0's gives, in one batch with it, the scalar engine's
// result within tolerance(). Walks the schema, so a key added later is covered without editing
// this test. Each key is tried at two perturbed values and must agree at one of them: a key that
// a lane took from lane 0 would fail both, while at rare values a law's branch (e.g. FTSMC's
// singularity switch) flips on a last-bit difference and moves tv_u by 1e-5 (initial.x2 = -1.05
// on FTSMC + levant: 1.4e-7 on ISV_u, where -1.049 and -1.051 agree to 1e-10).
KeyValue perturbed(const ConfigKey& k, const KeyValue& v, int which) {
  const double f = which == 0 ? 1.05 : 0.97;
  const auto num = [f](double x) { return x == 0.0 ? 0.01 * f : x * f; };
  switch (k.type) {
    case KeyType::kFloat:
      return num(std::get<double>(v));
    case KeyType::kInt:
      return std::get<int>(v) + 1 + which;
    case KeyType::kBool:
      return !std::get<bool>(v);
    case KeyType::kEnum: {
      const std::string& cur = std::get<std::string>(v);
      const std::size_t n = k.choices.size();
      for (std::size_t i = 0; i < n; ++i) {
        if (k.choices[i] == cur) return std::string(k.choices[(i + 1 + which) % n]);
      }
      return std::string(k.choices.front());
    }
    case KeyType::kFloatArray: {
      std::vector<double> a = std::get<std::vector<double>>(v);
      for (double& x : a) x = num(x);
      return a;
    }
    case KeyType::kIntArray: {
      std::vector<int> a = std::get<std::vector<int>>(v);
      for (int& x : a) x += 1 + which;
      return a;
    }
    case KeyType::kExpression: {
      const std::string& e = std::get<std::string>(v);
      return e.empty() ? e : "(" + e + ") * " + (which == 0 ? "1.01" : "0.99");
    }
    case KeyType::kConstants:
    case KeyType::kString:  // plant.urdf: a file name, not a number to perturb
    case KeyType::kStringArray:
      break;
  }
  return v;
}

/// max over the metrics of |lane - alone| / (|alone| tolerance): <= 1 is agreement.
double worst_ratio(const RunSummary& lane, const RunSummary& alone, const RunConfig& c) {
  double worst = lane.status.reason == alone.status.reason ? 0.0 : 1e300;
  for (const MetricDef& d : kMetricTable) {
    const std::optional<double> a = d.get(lane.metrics), b = d.get(alone.metrics);
    if (a.has_value() != b.has_value()) return 1e300;
    if (!a || std::isnan(*b)) continue;
    const double rel = std::abs(*a - *b) / std::max(std::abs(*b), 1e-300);
    worst = std::max(worst, rel / tolerance(d.name, c));
  }
  return worst;
}

TEST(SimdLanes, EveryKeySplitsTheBatchOrIsHonouredPerLane) {
  // 1 s runs; 50 ms in the sanitizer build (400 runs of -O0 kernels: the memory checks need
  // every key's code path, not the length).
  const std::string t_f = t_final(kTimeScale < 1.0 ? 0.2 : 1.0);
  const std::vector<RunConfig> bases = {
      paper("ffsmc", {t_f}), paper("ftsmc", {t_f, "simulation.derivatives=\"levant\""}),
      paper("ofsmc", {t_f, "simulation.derivatives=\"observer\""}),
      paper("ffsmc", {t_f, "measurement.noise=\"gaussian\"", "measurement.noise_std=1e-4",
                      "measurement.counts_per_rev=4096", "measurement.delay_samples=1"}),
      paper("ffsmc", {t_f, "actuator.u_max=60.0", "actuator.anti_windup=true"}),
      load_config(FXSMC_SOURCE_DIR "/configs/examples/manipulator_expression.toml", {t_f}),
      // sampled mode in lanes: known-input + implicit (its defaults) with a sensor and a
      // saturation, levant + explicit, backward-difference on the expression plant
      paper("ffsmc",
            {t_f, "simulation.controller_mode=\"sampled\"", "measurement.noise=\"gaussian\"",
             "measurement.noise_std=1e-4", "actuator.u_max=150.0"}),
      paper("ftsmc",
            {t_f, "simulation.controller_mode=\"sampled\"", "simulation.derivatives=\"levant\"",
             "levant.lipschitz=1e4", "simulation.switching=\"explicit\""}),
      load_config(FXSMC_SOURCE_DIR "/configs/examples/manipulator_expression.toml",
                  {t_f, "simulation.controller_mode=\"sampled\"",
                   "simulation.derivatives=\"backward-difference\""})};
  int shared = 0, split = 0;
  for (std::size_t bi = 0; bi < bases.size(); ++bi) {
    const RunConfig& base = bases[bi];
    for (const ConfigKey& k : config_keys()) {
      if (!applies(k, base) || !k.alias_of.empty() || k.get == nullptr || k.set == nullptr ||
          k.type == KeyType::kConstants)
        continue;
      const KeyValue v = k.get(base);
      double best = 1e300;
      bool ran = false, splits = false;
      for (int which = 0; which < 2; ++which) {
        RunConfig other = base;
        const KeyValue w = perturbed(k, v, which);
        if (w == v || !k.set(other, w).empty()) continue;
        try {
          validate(other);
        } catch (const ConfigError&) {
          continue;  // the perturbed value breaks a rule: nothing to run
        }
        if (!batch_mismatch(base, other).empty()) {
          splits = true;
          continue;
        }
        ran = true;
        const std::vector<RunSummary> lanes =
            run_summaries({&base, &other}, false, EngineKind::kSimd);
        best = std::min(best, worst_ratio(lanes[1], run_summary(other, false), other));
      }
      if (ran) {
        ++shared;
        EXPECT_LE(best, 1.0) << k.name << " on base " << bi
                             << ": the lane differs from the run alone (|diff| / tolerance)";
      } else if (splits) {
        ++split;
      }
    }
  }
  // Most keys are per lane (gains, plant, initial state, sensor, ...): the test ran them.
  EXPECT_GE(shared, 60) << "keys run in one batch: " << shared << ", split: " << split;
  EXPECT_GE(split, 5);
}
// A bad FXSMC_SIMD_CAP is a usage error of sweep and settle: exit 2, the variable named, nothing
// written (the output folder is not created).
TEST(SimdLevel, BadCapFromTheEnvironmentStopsBeforeAnyOutput) {
  namespace fs = std::filesystem;
  const fs::path tmp = fs::temp_directory_path() / ("fxsmc_simd_cap_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  ::setenv("FXSMC_SIMD_CAP", "avx3", 1);
  const test::Outcome sweep =
      test::run_cli({FXSMC_CLI, "sweep", FXSMC_SOURCE_DIR "/configs/sweeps/paper_ic.toml", "--out",
                     (tmp / "sweep").string()});
  const test::Outcome settle =
      test::run_cli({FXSMC_CLI, "settle", FXSMC_SOURCE_DIR "/configs/sweeps/settle.toml", "--out",
                     (tmp / "settle").string()});
  ::unsetenv("FXSMC_SIMD_CAP");
  for (const test::Outcome* o : {&sweep, &settle}) {
    EXPECT_TRUE(o->exited && o->code == 2) << o->describe();
    EXPECT_NE(o->err.find("FXSMC_SIMD_CAP = \"avx3\" must be one of scalar, sse2, avx2, avx512"),
              std::string::npos)
        << o->err;
  }
  EXPECT_FALSE(fs::exists(tmp / "sweep"));
  EXPECT_FALSE(fs::exists(tmp / "settle"));
  fs::remove_all(tmp);
}

}  // namespace
}  // namespace fxsmc
