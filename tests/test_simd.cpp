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

#include <cmath>
#include <string>
#include <vector>

#include "fxsmc/io/config.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/study/batch.hpp"
#include "fxsmc/study/run.hpp"

namespace fxsmc {
namespace {

RunConfig paper(const std::string& method, std::vector<std::string> sets = {}) {
  return load_config(FXSMC_SOURCE_DIR "/configs/paper/" + method + ".toml", sets);
}

std::vector<RunConfig> agreement_cases() {
  std::vector<RunConfig> c;
  for (const char* m : {"ffsmc", "ftsmc", "ofsmc"}) {
    for (const char* d : {"backward-difference", "observer"}) {
      const std::string src = std::string("simulation.derivatives=\"") + d + "\"";
      c.push_back(paper(m, {src}));
      c.push_back(paper(m, {src, "initial.x1=-1.5", "initial.x2=0.5"}));
      c.push_back(paper(m, {src, "gains.a[0]=12.0", "gains.iota[0]=0.3", "plant.J=1.3"}));
    }
  }
  c.push_back(paper("ffsmc", {"simulation.derivatives=\"levant\""}));
  c.push_back(paper("ffsmc", {"simulation.t_final=3.5"}));  // its own t_final in a batch
  c.push_back(paper("ffsmc", {"gains.beta1=0.6", "plant.d_sin_freq=7.0"}));
  c.push_back(paper("ffsmc", {"simulation.max_abs=150.0"}));  // |u(0)| = 188: stops at once
  c.push_back(paper("ffsmc", {"simulation.max_abs=150.0", "initial.x1=0.5"}));
  c.push_back(
      paper("ffsmc", {"simulation.controller_mode=\"sampled\"", "simulation.sample_time=0.002"}));
  // Diverges mid-run (forward Euler at 20 h), alone in its batch with a variant of itself.
  c.push_back(load_config(FXSMC_SOURCE_DIR "/configs/examples/unstable.toml"));
  c.push_back(load_config(FXSMC_SOURCE_DIR "/configs/examples/unstable.toml", {"initial.x1=1.0"}));
  c.push_back(load_config(FXSMC_SOURCE_DIR "/configs/examples/manipulator_expression.toml"));
  c.push_back(load_config(FXSMC_SOURCE_DIR "/configs/examples/manipulator_expression.toml",
                          {"initial.x1=1.0"}));
  return c;
}

double tolerance(std::string_view metric, const RunConfig& c) {
  if (metric == "tv_u" || metric == "tv_dhat" || metric == "IAE_xtilde1") return 5e-9;
  // The observer reading (interp-7: d̂ blind, σ chattering at the step) grows the differences
  // more: measured up to 2.1e-9 (FTSMC) and 1.7e-10 (FFSMC) here.
  if (c.controller.derivatives == DerivativeSource::kObserver) return 5e-9;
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
  EXPECT_EQ(batch_mismatch(paper("ffsmc"), paper("ftsmc")), "controller.method");
  EXPECT_EQ(batch_mismatch(paper("ffsmc"), paper("ffsmc", {"simulation.step=0.0005"})),
            "simulation.step");
}

TEST(SimdLevel, ParsesAndCaps) {
  SimdLevel l{};
  EXPECT_TRUE(parse_simd_level("avx2", l));
  EXPECT_EQ(l, SimdLevel::kAvx2);
  EXPECT_FALSE(parse_simd_level("avx3", l));
  set_simd_cap(SimdLevel::kSse2);
  EXPECT_EQ(simd_level(), SimdLevel::kSse2);
  EXPECT_EQ(simd_width(simd_level()), 4);
  set_simd_cap(std::nullopt);
  EXPECT_EQ(simd_level(), detected_simd_level());
}

}  // namespace
}  // namespace fxsmc
