// The x1 sensor (noise, quantisation, delay) and the actuator saturation (sim/measurement.hpp),
// and their effect in the closed loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "fxsmc/io/config.hpp"
#include "fxsmc/sim/measurement.hpp"
#include "fxsmc/study/run.hpp"
#include "support/compare.hpp"

namespace fxsmc {
namespace {

using test::near;

RunConfig paper(const std::string& m, std::vector<std::string> sets = {}) {
  return load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/" + m + ".toml",
                     std::move(sets));
}

TEST(Sensor, OffIsTheIdentity) {
  Sensor s(MeasurementParams{});
  for (double x : {0.0, 1.25, -3.7, 1e-12}) EXPECT_EQ(s.sample(x), x);
}

TEST(Sensor, GaussianHasItsMeanAndStdAndIsSeeded) {
  MeasurementParams p;
  p.noise = NoiseKind::kGaussian;
  p.noise_std = 1e-3;
  p.seed = 42;
  Sensor a(p), b(p);
  const int n = 200000;
  double m = 0, v = 0;
  std::vector<double> xs;
  for (int i = 0; i < n; ++i) {
    const double y = a.sample(0.5) - 0.5;
    EXPECT_EQ(b.sample(0.5) - 0.5, y);  // same seed, same sequence
    xs.push_back(y);
    m += y;
  }
  m /= n;
  for (double y : xs) v += (y - m) * (y - m);
  const double sd = std::sqrt(v / (n - 1));
  EXPECT_LT(std::abs(m), 5.0 * 1e-3 / std::sqrt(n));  // 5 standard errors
  EXPECT_TRUE(near(sd, 1e-3, 0.01, test::Tol::kRel));
  // share within one sigma: 68.27 %
  const double in1 = static_cast<double>(std::count_if(
                         xs.begin(), xs.end(), [](double y) { return std::abs(y) <= 1e-3; })) /
                     n;
  EXPECT_TRUE(near(in1, 0.6827, 0.005));
  p.seed = 43;
  Sensor c(p);
  Sensor d(MeasurementParams{p.noise, p.noise_std, 0.0, 42, 0, 0});
  EXPECT_NE(c.sample(0.0), d.sample(0.0));
}

TEST(Sensor, UniformIsBoundedWithVarianceBSquaredOverThree) {
  MeasurementParams p;
  p.noise = NoiseKind::kUniform;
  p.noise_bound = 2e-4;
  Sensor s(p);
  const int n = 200000;
  double v = 0, mx = 0;
  for (int i = 0; i < n; ++i) {
    const double e = s.sample(0.0);
    v += e * e;
    mx = std::max(mx, std::abs(e));
  }
  EXPECT_LE(mx, 2e-4);
  EXPECT_GT(mx, 0.999 * 2e-4);
  EXPECT_TRUE(near(v / n, 2e-4 * 2e-4 / 3.0, 0.01, test::Tol::kRel));
}

TEST(Sensor, EncoderQuantisation) {
  MeasurementParams p;
  p.counts_per_rev = 4096;
  Sensor s(p);
  const double q = 2.0 * std::numbers::pi / 4096.0;
  for (double x = -3.0; x < 3.0; x += 0.0123) {
    const double y = s.sample(x);
    EXPECT_LE(std::abs(y - x), 0.5 * q + 1e-15);
    EXPECT_TRUE(near(y / q, std::round(y / q), 1e-9));
  }
}

TEST(Sensor, DelayOfOneAndThreeSamples) {
  for (int d : {1, 3}) {
    MeasurementParams p;
    p.delay_samples = d;
    Sensor s(p);
    for (int k = 0; k < 40; ++k) {
      const double y = s.sample(static_cast<double>(k) + 0.5);
      EXPECT_EQ(y, static_cast<double>(std::max(0, k - d)) + 0.5) << "d = " << d << ", k = " << k;
    }
  }
}

TEST(Actuator, Saturation) {
  EXPECT_EQ(ActuatorParams{}.apply(1e6), 1e6);
  EXPECT_EQ(ActuatorParams{5.0}.apply(7.0), 5.0);
  EXPECT_EQ(ActuatorParams{5.0}.apply(-7.0), -5.0);
  EXPECT_EQ(ActuatorParams{5.0}.apply(-3.0), -3.0);
}

TEST(ClosedLoop, SaturationLimitsTheAppliedUInBothModes) {
  for (const char* mode : {"continuous", "sampled"}) {
    const RunOutput r =
        run(paper("ffsmc", {std::string("simulation.controller_mode=\"") + mode + "\"",
                            "actuator.u_max=8", "simulation.t_final=3"}));
    double umax = 0, ucmd = 0;
    for (const Signals& s : r.sim.log) {
      umax = std::max(umax, std::abs(s.u));
      ucmd = std::max(ucmd, std::abs(s.u_cmd));
    }
    EXPECT_LE(umax, 8.0) << mode;
    EXPECT_GT(ucmd, 8.0) << mode;  // the paper's start needs |u| > 8 (x1(0) = 2 vs x1d = 1)
  }
}

TEST(ClosedLoop, AntiWindupKeepsSaturatedRunsBounded) {
  // The paper's laws wind up under saturation (docs/robustness.md, finding 6); with
  // actuator.anti_windup = true the observers see sat(u) and every method completes.
  for (const char* m : {"ffsmc", "ftsmc", "ofsmc"}) {
    for (const char* mode : {"continuous", "sampled"}) {
      const std::vector<std::string> base = {
          std::string("simulation.controller_mode=\"") + mode + "\"", "actuator.u_max=20"};
      const RunOutput bare = run(paper(m, base));
      EXPECT_FALSE(bare.sim.status.ok()) << m << " " << mode << ": expected to wind up";
      std::vector<std::string> aw = base;
      aw.emplace_back("actuator.anti_windup=true");
      const RunOutput r = run(paper(m, aw));
      ASSERT_TRUE(r.sim.status.ok()) << m << " " << mode << ": " << r.sim.status.describe();
      double umax = 0;
      for (const Signals& s : r.sim.log) umax = std::max(umax, std::abs(s.u));
      EXPECT_LE(umax, 20.0) << m << " " << mode;
      // Tracking after the start: |e1| small over the last 5 s (unsaturated FFSMC: ~1e-3 rad).
      double e1 = 0;
      for (const Signals& s : r.sim.log)
        if (s.t >= 5.0) e1 = std::max(e1, std::abs(s.e1));
      EXPECT_LT(e1, 0.05) << m << " " << mode;
    }
  }
}

TEST(ClosedLoop, AntiWindupIsInertWithoutSaturation) {
  // A limit that is never reached changes nothing: bit-identical metrics.
  const RunOutput a = run(paper("ffsmc", {"actuator.u_max=1e6"}));
  const RunOutput b = run(paper("ffsmc", {"actuator.u_max=1e6", "actuator.anti_windup=true"}));
  ASSERT_TRUE(a.sim.status.ok());
  EXPECT_EQ(a.metrics.ISV_u, b.metrics.ISV_u);
  EXPECT_EQ(a.metrics.IAE_e1, b.metrics.IAE_e1);
}

TEST(Actuator, AntiWindupNeedsALimit) {
  try {
    (void)paper("ffsmc", {"actuator.anti_windup=true"});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(
        std::string(e.what()).find("actuator.anti_windup = true needs a positive actuator.u_max"),
        std::string::npos)
        << e.what();
  }
}

TEST(ClosedLoop, NoiseReachesTheControllerOnlyThroughX1Meas) {
  // Continuous mode: with noise the controller's x1 is the held measurement; the plant's x1 is not.
  const RunOutput r =
      run(paper("ffsmc", {"measurement.noise=\"gaussian\"", "measurement.noise_std=1e-4",
                          "measurement.seed=3", "simulation.t_final=1"}));
  ASSERT_TRUE(r.sim.status.ok());
  double sq = 0;
  for (const Signals& s : r.sim.log) sq += (s.x1_meas - s.x1) * (s.x1_meas - s.x1);
  EXPECT_TRUE(
      near(std::sqrt(sq / static_cast<double>(r.sim.log.size())), 1e-4, 0.1, test::Tol::kRel));
  // and the same seed gives the same run
  const RunOutput r2 =
      run(paper("ffsmc", {"measurement.noise=\"gaussian\"", "measurement.noise_std=1e-4",
                          "measurement.seed=3", "simulation.t_final=1"}));
  EXPECT_EQ(r.metrics.ISV_u, r2.metrics.ISV_u);
}

TEST(Robustness, LevantKeepsIsvUnderNoiseWhileBackwardDifferenceDegrades) {
  // Issue 8 acceptance: Gaussian noise of 1e-4 rad on x1, FFSMC, t_f = 10 s. levant: ISV_u within
  // a factor 1.5 of its noise-free value; backward-difference: more than 20 times its own.
  const auto isv = [](const char* src, bool noisy) {
    std::vector<std::string> sets = {std::string("simulation.derivatives=\"") + src + "\""};
    if (noisy) {
      sets.insert(sets.end(), {"measurement.noise=\"gaussian\"", "measurement.noise_std=1e-4",
                               "measurement.seed=1"});
    }
    const RunOutput r = run(paper("ffsmc", sets));
    EXPECT_TRUE(r.sim.status.ok()) << src << " " << r.sim.status.describe();
    return r.metrics.ISV_u;
  };
  const double lev0 = isv("levant", false), lev1 = isv("levant", true);
  const double bd0 = isv("backward-difference", false), bd1 = isv("backward-difference", true);
  EXPECT_LT(lev1 / lev0, 1.5) << lev0 << " -> " << lev1;
  EXPECT_GT(bd1 / bd0, 20.0) << bd0 << " -> " << bd1;
}

}  // namespace
}  // namespace fxsmc
