// Counts the libm calls of the optimised build (issue 6, "the limit"): pow, exp, log, sin, cos,
// sincos and hypot are interposed in this test binary (they forward to libm through
// dlsym(RTLD_NEXT)) and counted around one controller evaluation and one RK4 step.
//
// Expected counts, from eq. (12)-(15) as the controller evaluates them (FFSMC, Table 1):
//  - four surface bases e1, s1, x̃1, Z each need |rho|^(p/q) and |rho|^(m/n); p/q + m/n = 2
//    exactly, so |rho|^(m/n) = rho^2 / |rho|^(p/q): one pow each;
//  - four beta bases xi, sigma, w = |x̂2| + eta, s2 each need |.|^beta1 and |.|^beta2;
//    beta1 = 1/2 is sqrt (an instruction, not counted): one pow each;
//  - f(t, x̂) = theta1 x̂2 + theta2 sin(x1): one sin.
// => 8 pow + 1 sin per evaluation; the literal transcription needs 18 pow + 1 sin.
#include <gtest/gtest.h>

#include <cmath>

#include "../bench/libm_interpose.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/study/run.hpp"

using fxsmc_libm::Counts;
Counts& g_n = fxsmc_libm::g_libm;

namespace fxsmc {
namespace {

RunConfig paper(const char* m) {
  return load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/" + m + ".toml");
}

// A generic point: every base non-zero, |e1| above singularity_eps.
const Measurement kY{0.3, 0.7};
const DerivativeEstimate kEst{-0.6, -1.5, 0.0, 0.25};
CtrlState point() {
  CtrlState c;
  c << 0.5, -0.2, -0.4, 0.3, 0.1, -0.05, 0.02;
  return c;
}

Counts count_evaluate(const RunConfig& cfg) {
  const ManipulatorModel model(cfg.plant, cfg.controller.gains.c[0]);
  const ObserverController<ManipulatorModel> ctrl(cfg.controller, model);
  const RefSample ref = cfg.reference(kY.t);
  const CtrlState c = point();
  g_n = {};
  const ControlSignals o = ctrl.evaluate(kY, ref, c, kEst);
  const Counts n = g_n;
  EXPECT_TRUE(std::isfinite(o.u));
  return n;
}

TEST(TranscendentalCount, InterpositionSeesCalls) {
  volatile double x = 0.3;
  g_n = {};
  const double y = std::pow(x, 1.7) + std::sin(x);
  EXPECT_GT(y, 0.0);
  EXPECT_EQ(g_n.pow, 1);
  EXPECT_EQ(g_n.sin, 1);
}

TEST(TranscendentalCount, FfsmcEvaluationIsEightPowOneSin) {
  const Counts n = count_evaluate(paper("ffsmc"));
  EXPECT_EQ(n.pow, 8);
  EXPECT_EQ(n.sin, 1);
  EXPECT_EQ(n.exp + n.log + n.cos + n.sincos + n.hypot, 0);
}

TEST(TranscendentalCount, GenericExponentsFallBackToOnePowPerTerm) {
  RunConfig cfg = paper("ffsmc");
  cfg.controller.gains.m = {107, 107, 107, 107};  // p/q + m/n = 208/103: not an integer
  cfg.controller.gains.beta1 = 0.6;               // not 1/2: no sqrt
  const Counts n = count_evaluate(cfg);
  // 4 surface bases x (p/q, m/n) + 4 beta bases x (beta1, beta2); the e1 slopes by division
  EXPECT_EQ(n.pow, 4 * 2 + 4 * 2);
  EXPECT_EQ(n.sin, 1);
}

TEST(TranscendentalCount, FtsmcUsesNoFixedTimeTerms) {
  const Counts n = count_evaluate(paper("ftsmc"));
  // A_j only (4 pow) and |.|^beta1 of xi, sigma, w, s2 through pow (no pair): 4 pow
  EXPECT_EQ(n.pow, 8);
  EXPECT_EQ(n.sin, 1);
}

TEST(TranscendentalCount, Rk4StepOfThePaperLoop) {
  const RunConfig cfg = paper("ffsmc");
  const Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  const ClosedLoop<Manipulator, SinusoidReference> loop(plant, cfg.reference, cfg.controller);
  State x = initial_state(cfg);
  x[kX1] = 1.1;
  g_n = {};
  const State y =
      rk4_step([&](double tt, const State& xx) { return loop.rhs(tt, xx, kEst); }, 0.3, x, 1e-3);
  const Counts n = g_n;
  EXPECT_TRUE(y.allFinite());
  EXPECT_EQ(n.pow, 4 * 8);  // the controller's 8 per stage; plant and reference use none
  // Per stage at most: sin(x1) in f(t, x̂) and in the plant's f(t, x), cos/sin of the reference
  // (or one sincos), hypot and sin(10 t) of d (eq. 35): 6. The compiler may share some.
  EXPECT_LE(n.others(), 4 * 6);
  EXPECT_GE(n.hypot, 4);
  std::printf("one RK4 step: pow %ld, sin %ld, cos %ld, sincos %ld, hypot %ld, exp %ld, log %ld\n",
              n.pow, n.sin, n.cos, n.sincos, n.hypot, n.exp, n.log);
}

}  // namespace
}  // namespace fxsmc
