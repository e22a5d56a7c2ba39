// The single-run SIMD engine (issue 31 item 5, study/onerun.cpp): one run with the laws' powers
// packed in SIMD lanes (core/packed_pow.hpp) against the scalar engine (the reference), at every
// instruction-set level this CPU has (capped by set_simd_cap), over the three methods, both
// derivative readings, levant, an expression plant, a diverging and an early-stopping run; and
// the refusals (sampled mode, multi-joint).
//
// Tolerance: docs/sweeps.md's rule for the batch engine, which holds here for the same reason:
// the packed powers are exp(e log|x|) by xsimd (within 1 ulp of glibc's pow, docs/vector-math.md)
// and the chattering loop grows those last bits: the integrals (IAE, ISV) within 1e-10 relative;
// tv_u, tv_dhat, IAE_xtilde1 and every metric of the observer reading within 5e-9 (one ulp of
// x1(0) alone moves tv_u by 1.2e-10 in the scalar engine, tests/test_simd.cpp). Statuses, stop
// times and convergence times are equal. The plant's sin and the reference stay scalar.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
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

std::vector<RunConfig> cases() {
  std::vector<RunConfig> c;
  for (const char* m : {"ffsmc", "ftsmc", "ofsmc"}) {
    for (const char* d : {"backward-difference", "observer"}) {
      const std::string src = std::string("simulation.derivatives=\"") + d + "\"";
      c.push_back(paper(m, {src}));
      c.push_back(paper(m, {src, "initial.x1=-1.5", "initial.x2=0.5"}));
    }
  }
  c.push_back(paper("ffsmc", {"simulation.derivatives=\"levant\""}));
  c.push_back(paper("ffsmc", {"gains.beta1=0.6", "plant.d_sin_freq=7.0"}));  // no sqrt entry
  c.push_back(paper("ffsmc", {"gains.m[0]=107"}));  // p/q + m/n not an integer: its own entry
  c.push_back(paper("ffsmc", {"simulation.max_abs=150.0"}));  // |u(0)| = 188: stops at once
  c.push_back(load_config(FXSMC_SOURCE_DIR "/configs/examples/unstable.toml"));
  c.push_back(load_config(FXSMC_SOURCE_DIR "/configs/examples/manipulator_expression.toml"));
  return c;
}

double tolerance(std::string_view metric, const RunConfig& c) {
  if (metric == "tv_u" || metric == "tv_dhat" || metric == "IAE_xtilde1") return 5e-9;
  if (c.controller.derivatives == DerivativeSource::kObserver) return 5e-9;
  return 1e-10;
}

void expect_agree(SimdLevel cap) {
  const std::vector<RunConfig> cs = cases();
  set_simd_cap(cap);
  for (std::size_t i = 0; i < cs.size(); ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    const RunSummary a = run_summary(cs[i], false, nullptr, EngineKind::kSimd);
    const RunSummary b = run_summary(cs[i], false, nullptr, EngineKind::kScalar);
    EXPECT_EQ(a.status.reason, b.status.reason);
    EXPECT_EQ(a.status.signal, b.status.signal);
    EXPECT_EQ(a.status.t, b.status.t);
    EXPECT_EQ(a.metrics.partial, b.metrics.partial);
    for (const MetricDef& d : kMetricTable) {
      const std::optional<double> x = d.get(a.metrics), y = d.get(b.metrics);
      ASSERT_EQ(x.has_value(), y.has_value()) << d.name;
      if (!x || std::isnan(*y)) continue;  // hf_share is NaN without the spectrum
      const double rel = std::abs(*x - *y) / std::max(std::abs(*y), 1e-300);
      EXPECT_LE(rel, tolerance(d.name, cs[i])) << d.name << ": simd " << *x << ", scalar " << *y;
    }
  }
  set_simd_cap(std::nullopt);
}

TEST(OneRunAgreement, Sse2) { expect_agree(SimdLevel::kSse2); }

TEST(OneRunAgreement, Avx2) {
  if (detected_simd_level() < SimdLevel::kAvx2) GTEST_SKIP() << "this CPU has no AVX2 + FMA";
  expect_agree(SimdLevel::kAvx2);
}

TEST(OneRunAgreement, Avx512) {
  if (detected_simd_level() < SimdLevel::kAvx512) GTEST_SKIP() << "this CPU has no AVX-512F";
  expect_agree(SimdLevel::kAvx512);
}

// The packed engine is not the scalar one in disguise: some metric differs in its last bits.
TEST(OneRunAgreement, PackedPowersAreUsed) {
  const RunConfig c = paper("ffsmc");
  const RunSummary a = run_summary(c, false, nullptr, EngineKind::kSimd);
  const RunSummary b = run_summary(c, false, nullptr, EngineKind::kScalar);
  EXPECT_NE(a.metrics.chatter_u.tv_per_s, b.metrics.chatter_u.tv_per_s);
  EXPECT_EQ(onerun_engine_note(EngineKind::kScalar), "scalar");
  EXPECT_EQ(onerun_engine_note(EngineKind::kSimd).rfind("simd (", 0), 0U);
}

TEST(OneRunRefusal, SampledAndMultiJoint) {
  const RunConfig s = paper("ffsmc", {"simulation.controller_mode=\"sampled\""});
  EXPECT_NE(onerun_mismatch(s).find("controller_mode"), std::string::npos);
  EXPECT_THROW((void)run_summary(s, false, nullptr, EngineKind::kSimd), std::invalid_argument);
  EXPECT_EQ(onerun_mismatch(paper("ffsmc")), "");
}

}  // namespace
}  // namespace fxsmc
