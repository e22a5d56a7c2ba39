// Sampled mode in lanes (issue 31 item 2): the deployable controller (BasicSampledController),
// each lane's own sensor (noise stream, quantisation, delay), saturation and every derivative
// source under both switching modes, batched by the SIMD engine, against the scalar engine.
//
// Tolerance (measured: docs/sweeps.md, "Sampled mode in lanes"): the lanes' arithmetic is the
// scalar one except the transcendental functions (the laws' |x|^p and the sources' |e|^(2/3),
// |e|^(1/3) by exp(e log|x|), xsimd's sin/exp/log: within 1 ulp, docs/vector-math.md). In
// continuous mode these last-bit differences give 1e-10 on the integrals; a sampled loop amplifies
// them more: the held u switches sign on the sign of s1 or sigma at the sample (a last-bit
// difference of a value near 0 flips a whole sample's u), the implicit solve's branch (inside or
// outside the set-valued sign's band) flips the same way, and a quantised or noisy measurement
// moves the switching instants. The metrics stay close because such flips are rare and bounded
// by the switching gain; the statuses and the times on the grid are equal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fxsmc/core/simd.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/plant/lane_plants.hpp"
#include "fxsmc/sim/sampled.hpp"
#include "fxsmc/study/batch.hpp"
#include "fxsmc/study/run.hpp"

namespace fxsmc {
namespace {

RunConfig paper(const std::string& method, std::vector<std::string> sets = {}) {
  return load_config(FXSMC_SOURCE_DIR "/configs/paper/" + method + ".toml", sets);
}

constexpr DerivativeSource kSources[] = {DerivativeSource::kBackwardDifference,
                                         DerivativeSource::kObserver, DerivativeSource::kLevant,
                                         DerivativeSource::kKnownInput};
constexpr Switching kSwitchings[] = {Switching::kExplicit, Switching::kImplicit};

/// A batch of varied lanes of one source and switching: initial state, gains, plant, a Gaussian
/// or uniform sensor, quantisation, saturation, a method's own t_final.
std::vector<RunConfig> cases(DerivativeSource src, Switching sw) {
  const std::vector<std::string> mode = {
      "simulation.controller_mode=\"sampled\"", "simulation.sample_time=0.001",
      std::string("simulation.derivatives=\"") + std::string(to_string(src)) + "\"",
      std::string("simulation.switching=\"") + std::string(to_string(sw)) + "\""};
  const auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> s = mode;
    if (src == DerivativeSource::kLevant) s.emplace_back("levant.lipschitz=1e4");  // stated
    s.insert(s.end(), more.begin(), more.end());
    return s;
  };
  std::vector<RunConfig> c;
  c.push_back(paper("ffsmc", with({})));
  c.push_back(paper("ffsmc", with({"initial.x1=-1.5", "initial.x2=0.5", "initial.xhat2=0.3"})));
  c.push_back(paper("ffsmc", with({"gains.a[0]=12.0", "plant.J=1.3"})));
  c.push_back(paper("ffsmc", with({"measurement.noise=\"gaussian\"", "measurement.noise_std=1e-4",
                                   "measurement.seed=11"})));
  c.push_back(paper("ffsmc", with({"measurement.noise=\"uniform\"", "measurement.noise_bound=1e-4",
                                   "measurement.counts_per_rev=65536"})));
  c.push_back(paper("ffsmc", with({"actuator.u_max=150.0", "simulation.t_final=6.0"})));
  return c;
}

/// The stated tolerance of a source and switching: the measured worst (docs/sweeps.md, "Sampled
/// mode in lanes"; SSE2 and AVX-512 alike) with a margin of 5-10x.
///   known-input 3.6e-9 explicit (tv_dhat, SSE2 with the own vector exp/log of core/vecmath.hpp;
///   9.6e-11 with xsimd's), 1.9e-10 implicit; observer 3.7e-6 explicit (tv_dhat: the
///   observer reading's d̂ is blind, interp-7, and chatters at the sample), 1.3e-11 implicit;
///   levant 7.0e-9 / 3.0e-8 (IAE_xtilde1); backward-difference 2.3e-9 without quantisation.
/// Backward differences of a quantised x1 (case 4, 65536 counts and uniform noise): 8.6e-3. A
/// last-bit difference of x1 moves round(y / q) to the next count at an edge, and the second
/// difference turns that count (q = 9.6e-5 rad) into a kick of q / Ts^2 = 96 rad/s^2 on x1'':
/// the scalar engine itself moves by 1.5e-2 for one ulp of plant.J (SimdSampledConditioning
/// below), and a convergence time may exist in one run and not in the other.
double tolerance(DerivativeSource src, Switching sw, const RunConfig& c) {
  switch (src) {
    case DerivativeSource::kKnownInput:
      return sw == Switching::kExplicit ? 2e-8 : 1e-9;
    case DerivativeSource::kObserver:
      return sw == Switching::kExplicit ? 1e-5 : 1e-9;
    case DerivativeSource::kLevant:
      return 2e-7;
    case DerivativeSource::kBackwardDifference:
      return c.extras.measurement.counts_per_rev > 0 ? 5e-2 : 2e-8;
    case DerivativeSource::kOracle:
      break;
  }
  return 0.0;
}
/// Quantised backward differences: a convergence time may exist in one run and not the other.
bool chaotic(DerivativeSource src, const RunConfig& c) {
  return src == DerivativeSource::kBackwardDifference && c.extras.measurement.counts_per_rev > 0;
}

struct Worst {
  double rel{0.0};
  std::string metric;
};

/// The largest relative metric difference of the batch against the scalar runs; statuses, the
/// time of a stop and the partial flag must be equal.
Worst compare(const std::vector<RunConfig>& cs, SimdLevel cap, DerivativeSource src, Switching sw) {
  std::vector<const RunConfig*> ptrs;
  for (const RunConfig& c : cs) ptrs.push_back(&c);
  set_simd_cap(cap);
  const std::vector<RunSummary> simd = run_summaries(ptrs, false, EngineKind::kSimd);
  set_simd_cap(std::nullopt);
  const std::vector<RunSummary> scalar = run_summaries(ptrs, false, EngineKind::kScalar);
  Worst w;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    EXPECT_TRUE(batchable(cs[i]));
    EXPECT_EQ(simd[i].status.reason, scalar[i].status.reason) << scalar[i].status.describe();
    EXPECT_EQ(simd[i].status.t, scalar[i].status.t);
    EXPECT_EQ(simd[i].metrics.partial, scalar[i].metrics.partial);
    for (const MetricDef& d : kMetricTable) {
      const std::optional<double> a = d.get(simd[i].metrics), b = d.get(scalar[i].metrics);
      if (!chaotic(src, cs[i])) {
        EXPECT_EQ(a.has_value(), b.has_value()) << d.name;
      }
      if (!a || !b || std::isnan(*b)) continue;
      const double rel = std::abs(*a - *b) / std::max(std::abs(*b), 1e-300);
      EXPECT_LE(rel, tolerance(src, sw, cs[i])) << d.name;
      if (rel > w.rel) w = {rel, std::string(d.name)};
      if (rel > 1e-9 && std::getenv("FXSMC_TEST_VERBOSE") != nullptr)
        std::printf("  case %zu %s rel %.2e\n", i, std::string(d.name).c_str(), rel);
    }
  }
  return w;
}

TEST(SimdSampled, EverySourceAndSwitchingAgreesWithTheScalarEngine) {
  const SimdLevel top = detected_simd_level();
  for (SimdLevel cap : {SimdLevel::kSse2, top}) {
    for (DerivativeSource src : kSources) {
      for (Switching sw : kSwitchings) {
        SCOPED_TRACE(std::string(to_string(src)) + " / " + std::string(to_string(sw)));
        const Worst w = compare(cases(src, sw), cap, src, sw);
        std::printf("sampled lanes %-7s %-19s %-8s worst rel %.2e (%s)\n",
                    std::string(to_string(cap)).c_str(), std::string(to_string(src)).c_str(),
                    std::string(to_string(sw)).c_str(), w.rel, w.metric.c_str());
      }
    }
    if (top == SimdLevel::kSse2) break;
  }
}

TEST(SimdSampledConditioning, OneUlpOfJMovesQuantisedBackwardDifferencesByMoreThan1e3) {
  std::vector<RunConfig> c = cases(DerivativeSource::kBackwardDifference, Switching::kExplicit);
  RunConfig b = c[4];
  b.plant.J = std::nextafter(b.plant.J, 3.0);
  const RunSummary ra = run_summary(c[4], false), rb = run_summary(b, false);
  const double d = std::abs(ra.metrics.IAE_e1 - rb.metrics.IAE_e1) / ra.metrics.IAE_e1;
  std::printf("quantised backward differences, 1 ulp of J: IAE_e1 moves by %.2e\n", d);
  EXPECT_GT(d, 1e-3);
}

TEST(SimdSampled, MismatchKeepsApartTheSampledStructure) {
  const std::vector<std::string> s = {"simulation.controller_mode=\"sampled\""};
  const auto with = [&](std::string more) {
    std::vector<std::string> v = s;
    v.push_back(std::move(more));
    return paper("ffsmc", v);
  };
  const RunConfig base = paper("ffsmc", s);
  EXPECT_TRUE(batchable(base));
  EXPECT_EQ(batch_mismatch(base, with("initial.x1=1.0")), "");
  EXPECT_EQ(batch_mismatch(base, with("measurement.seed=5")), "");  // per lane
  EXPECT_EQ(batch_mismatch(base, with("simulation.switching=\"explicit\"")),
            "simulation.switching");
  EXPECT_EQ(batch_mismatch(base, with("simulation.derivatives=\"observer\"")),
            "simulation.derivatives");
  EXPECT_EQ(batch_mismatch(base, with("simulation.sample_time=0.002")), "simulation.sample_time");
  EXPECT_EQ(batch_mismatch(base, with("simulation.sample_time=0.001")), "");  // M = 1 both
  std::vector<std::string> v = s;
  v.push_back("simulation.derivatives=\"levant\"");
  v.push_back("levant.lipschitz=1e4");
  const RunConfig lev = paper("ffsmc", v);
  v.push_back("levant.order=3");
  EXPECT_EQ(batch_mismatch(lev, paper("ffsmc", v)), "levant.order");
}

// The float controller compiles and runs (the laws, every source, the implicit step in single
// precision: the firmware's type); constructed unchecked after validate().
TEST(SimdSampled, FloatControllerRuns) {
  for (DerivativeSource src : kSources) {
    SampledControllerConfig cfg;
    cfg.controller.derivatives = src;
    cfg.sample_time = 1e-3;
    cfg.switching = Switching::kImplicit;
    Validator v;
    validate(cfg, v);
    ASSERT_TRUE(v.empty());
    const BasicManipulatorModel<float> model(ManipulatorParams{}, cfg.controller.gains.c[0]);
    BasicSampledController<BasicManipulatorModel<float>, SinusoidReference, float> ctrl(
        cfg, model, SinusoidReference{}, Unchecked{});
    SampledController<ManipulatorModel, SinusoidReference> ref_ctrl(
        cfg, ManipulatorModel(ManipulatorParams{}, cfg.controller.gains.c[0]), SinusoidReference{});
    float uf = ctrl.update(0.0, 2.0f);
    double ud = ref_ctrl.update(0.0, 2.0);
    for (int k = 1; k < 50; ++k) {
      const double t = k * 1e-3;
      uf = ctrl.update(t, static_cast<float>(2.0 - 0.001 * k));
      ud = ref_ctrl.update(t, 2.0 - 0.001 * k);
    }
    EXPECT_TRUE(std::isfinite(uf)) << to_string(src);
    // single precision over 50 samples of the start-up transient: within 1e-3 relative of double
    EXPECT_NEAR(uf, ud, 1e-3 * std::abs(ud) + 1e-3) << to_string(src);
  }
}

}  // namespace
}  // namespace fxsmc
