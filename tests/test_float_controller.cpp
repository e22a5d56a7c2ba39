// The float controller (issue 32, item 3: `fxsmc export --scalar float`):
//  (a) the float SampledController in the closed loop of the host simulation (sim/sampled.hpp
//      with CV = float, study/float_check.hpp) against the double one, for every method x
//      derivative source x switching on the paper case, and an expression plant (RoundedModel);
//  (b) the operations that need care in single precision, at 0, subnormal and large arguments:
//      |x|^p, the surfaces' singularity floor, the implicit switching solve, the Levant
//      differentiator and the known-input observer. The double laws are unchanged (the
//      regression tests pin them); the float fixes are float-only (control/surfaces.hpp,
//      core/implicit.hpp).
#include "fxsmc/study/float_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "fxsmc/control/known_input.hpp"
#include "fxsmc/control/levant.hpp"
#include "fxsmc/control/surfaces.hpp"
#include "fxsmc/core/implicit.hpp"
#include "fxsmc/core/math.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/schema.hpp"
#include "fxsmc/study/run.hpp"

using namespace fxsmc;

namespace {

using FL = std::numeric_limits<float>;

/// The paper's configuration of `method` in sampled mode (Ts = h = 1 ms, 2 s) with `extra`
/// (tests/test_export.cpp's sampled case; noise off unless `extra` turns it on).
RunConfig sampled_paper(const std::string& method, const std::vector<std::string>& extra) {
  std::vector<std::string> s = {"simulation.controller_mode=\"sampled\"", "simulation.step=0.001",
                                "simulation.sample_time=0.001", "simulation.t_final=2.0"};
  s.insert(s.end(), extra.begin(), extra.end());
  return load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/" + method + ".toml", s);
}

void print(const char* what, const FloatCheck& c) {
  std::printf(
      "%-40s du/umax %.2e (du %.2e, umax %.3g) IAE_e1 %.5e / %.5e max|e1|(t>=1) %.3e / "
      "%.3e max|de1| %.2e%s%s\n",
      what, c.max_du_rel, c.max_du, c.max_u, c.iae_e1_double, c.iae_e1_float, c.max_e1_double,
      c.max_e1_float, c.max_abs_de1, c.double_diverged ? " D-DIV" : "",
      c.float_diverged ? " F-DIV" : "");
}

// ----------------------------------------------------------------- (a) the float loop

/// The float loop performs as the double one: its steady max|e1| (t >= 1 s) within 1.5x the
/// double loop's + 1e-4 rad, its IAE_e1 within 1%. The 1e-4 rad: y rounded to float is a
/// measurement quantum of ulp(x1) ~ 1.2e-7 rad (|x1| ~ 1), which the backward difference turns
/// into 1.2e-4 rad/s on e1' at Ts = 1 ms; measured on the paper case over 10 s: max|e1| 7.0e-5
/// (double) vs 1.4e-4 rad (float), as a double loop with that encoder quantum (PaperCaseSampled).
/// The sampled sign() switching amplifies any rounding, so the trajectories part (max|de1|);
/// IAE_e1 differs by <= 0.4% (measured).
void expect_tracks_as_double(const FloatCheck& c, const std::string& what) {
  EXPECT_LE(c.max_e1_float, 1.5 * c.max_e1_double + 1e-4) << what;
  EXPECT_NEAR(c.iae_e1_float, c.iae_e1_double, 1e-2 * c.iae_e1_double) << what;
}

// Every law in float in its own closed loop tracks as the double loop does
// (expect_tracks_as_double), over 2 s. Where the double loop itself stops early (OFSMC with the
// Levant source at Ts = 1 ms diverges in double), the float loop must stop too.
TEST(FloatController, ClosedLoopEveryLawTracksAsDouble) {
  for (const char* method : {"ffsmc", "ftsmc", "ofsmc"}) {
    for (const char* src : {"backward-difference", "observer", "levant", "known-input"}) {
      for (const char* sw : {"explicit", "implicit"}) {
        const RunConfig cfg =
            sampled_paper(method, {std::string("simulation.derivatives=\"") + src + "\"",
                                   std::string("simulation.switching=\"") + sw + "\""});
        const FloatCheck c = check_float_controller(cfg);
        const std::string what = std::string(method) + " " + src + " " + sw;
        print(what.c_str(), c);
        EXPECT_EQ(c.float_diverged, c.double_diverged) << what << ": " << c.note;
        if (c.double_diverged) continue;
        EXPECT_EQ(c.samples, 2001) << what;
        expect_tracks_as_double(c, what);
        EXPECT_LT(c.max_du_rel, 0.05) << what;  // measured <= 2.3e-2 (Levant)
      }
    }
  }
}

// The paper case as configured (configs/paper/<method>.toml: its derivative source, the sampled
// default implicit switching, t_f = 10 s) in sampled mode at Ts = h = 1 ms: the figures of
// docs/deploy.md.
TEST(FloatController, PaperCaseSampled) {
  for (const char* method : {"ffsmc", "ftsmc", "ofsmc"}) {
    const RunConfig cfg =
        load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/" + method + ".toml",
                    {"simulation.controller_mode=\"sampled\"", "simulation.sample_time=0.001"});
    const FloatCheck c = check_float_controller(cfg);
    print((std::string("paper ") + method + " Ts=1ms").c_str(), c);
    ASSERT_FALSE(c.double_diverged) << c.note;
    EXPECT_FALSE(c.float_diverged) << c.note;
    expect_tracks_as_double(c, method);
    // The double loop is the run of cfg (the one builder, the same engine): the same metric.
    EXPECT_EQ(c.iae_e1_double, run(cfg).metrics.IAE_e1) << method;
    // The double loop with an encoder quantum of float's ulp at |x1| = 1 (2 pi / 2^26 = 9.4e-8
    // rad: measurement.counts_per_rev = 2^26) has a steady error of the float loop's order
    // (printed; measured FFSMC 2.0e-4, FTSMC 1.8e-4, OFSMC 1.7e-5 rad): the float loop's extra
    // steady error is its input's rounding, not the laws.
    RunConfig q = cfg;
    q.extras.measurement.counts_per_rev = 67108864;
    const RunOutput qo = run(q);
    double qmax = 0.0;
    for (const Signals& s : qo.sim.log) {
      if (s.t >= q.metrics.steady_from) qmax = std::max(qmax, std::abs(s.e1));
    }
    std::printf("  double with a 2^26-count encoder: max|e1|(t>=1) %.3e\n", qmax);
  }
}

// The sampled noisy case (configs/robustness/<method>_5ms_noise.toml as it is: Ts = 5 ms,
// h = 0.1 ms, 1e-4 rad Gaussian noise, known-input source, implicit switching, 10 s): the same
// noise stream in both loops (the sensor stays double), the float loop tracks within the same
// bounds.
TEST(FloatController, NoisyRobustnessCase) {
  for (const char* method : {"ffsmc", "ftsmc", "ofsmc"}) {
    const RunConfig cfg = load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/robustness/" +
                                      method + "_5ms_noise.toml");
    const FloatCheck c = check_float_controller(cfg);
    print((std::string(method) + "_5ms_noise").c_str(), c);
    ASSERT_FALSE(c.double_diverged) << c.note;
    EXPECT_FALSE(c.float_diverged) << c.note;
    expect_tracks_as_double(c, method);
  }
}

// A plant without a float model (an expression plant): its double model rounded to float
// (RoundedModel), the float laws around it.
TEST(FloatController, ExpressionPlantThroughRoundedModel) {
  const RunConfig cfg =
      load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/examples/duffing_stage.toml",
                  {"simulation.controller_mode=\"sampled\"", "simulation.sample_time=0.001",
                   "simulation.step=0.0005", "simulation.t_final=3.0"});
  const FloatCheck c = check_float_controller(cfg);
  print("duffing_stage (expression)", c);
  ASSERT_FALSE(c.double_diverged) << c.note;
  EXPECT_FALSE(c.float_diverged) << c.note;
  expect_tracks_as_double(c, "duffing_stage");
}

// A continuous configuration has no float controller (the float one is the sampled one).
TEST(FloatController, ContinuousModeRefused) {
  const RunConfig cfg = load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/ffsmc.toml");
  EXPECT_THROW((void)check_float_controller(cfg), std::invalid_argument);
}

// --------------------------------------------------- (b) the edge operations in float

constexpr float kSub = FL::denorm_min();  // 1.4e-45, the smallest subnormal

// |x|^p at 0, subnormal, 1e-30 and large: 0 at 0, finite and positive elsewhere, nondecreasing in
// |x| (continuous: no jump to 0 or NaN below the normal range); the pair as the single powers.
TEST(FloatEdges, AbsPowNearZero) {
  for (const float p : {0.5f, 1.1f, 101.0f / 103.0f, 2.0f / 3.0f, 1.0f / 3.0f, 0.02f}) {
    EXPECT_EQ(abs_pow(0.0f, p), 0.0f);
    EXPECT_EQ(abs_pow(-0.0f, p), 0.0f);
    float prev = 0.0f;
    for (float x = kSub; x < 1e30f; x *= 3.0f) {
      for (const float sx : {x, -x}) {
        const float v = abs_pow(sx, p);
        ASSERT_TRUE(std::isfinite(v)) << sx << " " << p;
        EXPECT_GE(v, prev) << sx << " " << p;  // nondecreasing in |x|
        const BasicPowPair<float> pp = abs_pow_pair(sx, p, 1.1f);
        EXPECT_TRUE(std::isfinite(pp.lo) && std::isfinite(pp.hi)) << sx;
        // sqrt vs pow(x, 1/2): within 1 ulp (core/math.hpp); else the same call
        EXPECT_NEAR(pp.lo, v, 1.2e-7f * v) << sx << " " << p;
      }
      prev = abs_pow(x, p);
    }
    // p <= 1: |x|^p >= |x| > 0, no flush to 0; p > 1 rounds a subnormal's power to 0 (correctly)
    if (p <= 1.0f) {
      EXPECT_GT(abs_pow(kSub, p), 0.0f) << p;
    }
  }
  EXPECT_EQ(sign(kSub), 1.0f);
  EXPECT_EQ(sign(-kSub), -1.0f);
  EXPECT_EQ(sign(-0.0f), 0.0f);
  EXPECT_EQ(sign(FL::quiet_NaN()), 0.0f);
}

// The surfaces' terms A_j + B_j and slope of eq. (12)-(13) in float against double at the same
// (float) rho, from 0 through subnormals to 1e10: finite, and within 1e-5 relative (single
// precision through pow, the k = 2 shortcut and the eps clamp; subnormal results, which carry
// fewer bits, within 1e-37 absolute).
TEST(FloatEdges, SurfacesFromZeroToLarge) {
  for (const Method m : {Method::kFfsmc, Method::kFtsmc}) {
    const Gains g = table1_gains(m);
    const bool ft = m == Method::kFfsmc;
    const BasicSurfaces<float> sf(g, ft);
    const Surfaces sd(g, ft);
    std::vector<float> rhos = {0.0f,     kSub,  1e-40f, 1e-30f, 1e-10f, 9.99e-10f, 1e-9f,
                               1.01e-9f, 1e-6f, 1e-3f,  0.5f,   1.0f,   1e3f,      1e10f};
    for (const float r : rhos) {
      for (const float rho : {r, -r}) {
        for (int j = 0; j < 4; ++j) {
          const auto tf = sf.terms(j, rho);
          const auto td = sd.terms(j, static_cast<double>(rho));
          ASSERT_TRUE(std::isfinite(tf.ab) && std::isfinite(tf.slope)) << rho << " j " << j;
          EXPECT_NEAR(tf.ab, td.ab, 1e-5 * std::abs(td.ab) + 1e-37) << rho << " j " << j;
          EXPECT_NEAR(tf.slope, td.slope, 1e-5 * std::abs(td.slope) + 1e-37) << rho << " j " << j;
        }
      }
    }
  }
}

// singularity_eps below float's normal range (the rule allows any 0 < eps < 1e-2): with
// p/q = 1/3 the double floor's eps^(p/q - 1) = (1e-300)^(-2/3) = 1e200 is inf in float, and
// eps itself rounds to 0. The float surfaces raise eps to FLT_MIN: the slope at rho = 0 and at
// subnormal rho is finite, and equals the double surfaces' with eps = FLT_MIN.
TEST(FloatEdges, SingularityFloorBelowFloatRange) {
  Gains g = table1_gains(Method::kFtsmc);
  g.p[0] = 1;
  g.q[0] = 3;
  g.singularity_eps = 1e-300;
  const BasicSurfaces<float> sf(g, false);
  Gains gmin = g;
  gmin.singularity_eps = static_cast<double>(FL::min());
  const Surfaces sd(gmin, false);
  for (const float rho : {0.0f, kSub, -1e-40f, 1e-38f, 1e-20f}) {
    const auto tf = sf.terms(0, rho);
    ASSERT_TRUE(std::isfinite(tf.slope)) << rho;  // inf without the floor
    EXPECT_NEAR(tf.slope, sd.terms(0, static_cast<double>(rho)).slope,
                1e-5 * std::abs(sd.terms(0, static_cast<double>(rho)).slope))
        << rho;
  }
  // Table 1's eps = 1e-9 is a normal float: unchanged.
  const BasicSurfaces<float> s1(table1_gains(Method::kFtsmc), false);
  const Surfaces d1(table1_gains(Method::kFtsmc), false);
  EXPECT_FLOAT_EQ(s1.terms(0, 0.0f).slope, static_cast<float>(d1.terms(0, 0.0).slope));
}

/// |x + ts K(|x|) sign(x) - y|, in double, of a float step.
double implicit_residual(float y, float ts, const BasicSwitchGain<float>& k,
                         const BasicImplicitSwitch<float>& r) {
  const auto x = static_cast<double>(r.next);
  const double ax = std::abs(x);
  const double kk = double(k.k0) + double(k.k1) * std::pow(ax, double(k.e1)) +
                    double(k.k2) * std::pow(ax, double(k.e2));
  return std::abs(x + double(ts) * kk * (x > 0 ? 1.0 : -1.0) - double(y));
}

// The implicit switching solve in float over |y| from the smallest subnormal to 1e6, gains with
// and without k0, e1 in {0.3, 0.5, 0.7}: it never runs into the iteration cap (before the fix,
// k0 = 0 with e1 != 1/2 and small |y| bisected from lo = 0 to the cap in 4% of these cases and
// ended on a subnormal x with w = K(x) >> y / ts), every result is finite, |x| <= |y| with x of
// y's sign or 0, and where x is a normal float (>= 1e-30) the step is consistent to 1e-5 |y|
// (float rounding of K and of the sum, a few ulp of y).
TEST(FloatEdges, ImplicitSolveFromSubnormalToLarge) {
  int worst = 0;
  for (const float k0 : {0.0f, 0.5f, 10.0f}) {
    for (const float k1 : {0.1f, 1.0f, 30.0f}) {
      for (const float e1 : {0.3f, 0.5f, 0.7f}) {
        for (const float k2 : {0.1f, 1.0f}) {
          for (const float ts : {1e-4f, 1e-3f, 5e-3f}) {
            const BasicSwitchGain<float> k{k0, k1, e1, k2, 1.1f, true};
            for (double yd = 1e-45; yd < 1e6; yd *= 1.3) {
              for (const float y : {static_cast<float>(yd), -static_cast<float>(yd)}) {
                const BasicImplicitSwitch<float> r = implicit_switch(y, ts, k);
                worst = std::max(worst, r.iterations);
                ASSERT_LT(r.iterations, kImplicitMaxIterations) << y << " " << k0 << " " << e1;
                ASSERT_TRUE(std::isfinite(r.w) && std::isfinite(r.next)) << y;
                EXPECT_LE(std::abs(r.next), std::abs(y)) << y;
                EXPECT_TRUE(r.next == 0.0f || (r.next > 0.0f) == (y > 0.0f)) << y;
                if (std::abs(r.next) >= 1e-30f) {
                  EXPECT_LE(implicit_residual(y, ts, k, r), 1e-5 * std::abs(double(y)))
                      << y << " k " << k0 << " " << k1 << " " << e1 << " " << k2 << " ts " << ts;
                }
              }
            }
          }
        }
      }
    }
  }
  std::printf("implicit float: at most %d iterations\n", worst);
}

// The two cases of the fix, against their closed forms: the root (c / a1)^(1/e1) decades below
// |y| (k0 = 0, k2 = 0, e1 = 0.3: r + a1 r^0.3 = |y| with r << |y|), and a root below the normal
// range (x_{k+1} rounds to 0, w = y / ts).
TEST(FloatEdges, ImplicitRootFarBelowY) {
  const float ts = 5e-3f;
  const BasicSwitchGain<float> k{0.0f, 30.0f, 0.3f, 0.0f, 1.1f, false};
  const float y = 1.83e-12f;
  const BasicImplicitSwitch<float> r = implicit_switch(y, ts, k);
  const double a1 = double(ts) * 30.0;
  const double root = std::pow(double(y) / a1, 1.0 / 0.3);  // 4.2e-37: r + a1 r^0.3 = y, r << y
  EXPECT_NEAR(double(r.next), root, 1e-4 * root);           // was 1e-30 (capped bisection)
  EXPECT_LT(r.iterations, 20);
  const BasicImplicitSwitch<float> z = implicit_switch(1e-27f, ts, k);  // root ~ 1e-80
  EXPECT_EQ(z.next, 0.0f);
  EXPECT_FLOAT_EQ(z.w, 1e-27f / ts);  // was K(subnormal) = 6e-13, 3e10 times y / ts
}

// The Levant differentiator (order 2, homogeneous, L = 1e4, tau = 1 ms) in float: a constant 0
// or subnormal input keeps every z finite (|e|^(2/3) of a subnormal e), and on f = cos t its
// z1 follows -sin t as the double one does, within 5e-3 rad/s after 1 s (float rounding of
// z0 ~ 1: ulp 1.2e-7 / tau, amplified by the sign() switching; the double's own error 2e-4).
TEST(FloatEdges, LevantInFloat) {
  const LevantCoefficients kc = levant_coefficients(LevantParams{}, 1e-3);
  for (const float c : {0.0f, kSub, -1e-40f, 1e-30f}) {
    BasicLevantDifferentiator<float> lf(kc);
    for (int i = 0; i < 2000; ++i) lf.update(c);
    for (int i = 0; i <= 2; ++i) EXPECT_TRUE(std::isfinite(lf.z(i))) << c;
    EXPECT_NEAR(lf.z(1), 0.0f, 1e-6f) << c;
  }
  BasicLevantDifferentiator<float> lf(kc);
  BasicLevantDifferentiator<double> ld(kc);
  double worst = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const double t = i * 1e-3;
    lf.update(static_cast<float>(std::cos(t)));
    ld.update(std::cos(t));
    if (t >= 1.0) worst = std::max(worst, std::abs(double(lf.z(1)) - ld.z(1)));
  }
  std::printf("levant float z1 - double z1 (t >= 1 s): %.3e\n", worst);
  EXPECT_LT(worst, 5e-3);
}

// The known-input observer (tau = 1 ms) in float: constant 0 / subnormal inputs stay finite,
// and on y = cos t with the known acceleration -cos t its x̂2 follows the double one within
// 1e-3 rad/s after 1 s.
TEST(FloatEdges, KnownInputInFloat) {
  const KnownInputParams p{};
  for (const float c : {0.0f, kSub, -1e-40f}) {
    BasicKnownInputObserver<float> o(p, 1e-3, 0.0f);
    for (int i = 0; i < 2000; ++i) o.update(c, 0.0f);
    EXPECT_TRUE(std::isfinite(o.x1()) && std::isfinite(o.x2()) && std::isfinite(o.w())) << c;
  }
  BasicKnownInputObserver<float> of(p, 1e-3, 0.0f);
  BasicKnownInputObserver<double> od(p, 1e-3, 0.0);
  double worst = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const double t = i * 1e-3;
    of.update(static_cast<float>(std::cos(t)), static_cast<float>(-std::cos(t)));
    od.update(std::cos(t), -std::cos(t));
    if (t >= 1.0) worst = std::max(worst, std::abs(double(of.x2()) - od.x2()));
  }
  std::printf("known-input float x2 - double x2 (t >= 1 s): %.3e\n", worst);
  EXPECT_LT(worst, 1e-3);
}

}  // namespace
