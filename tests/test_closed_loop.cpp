#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fxsmc/io/config.hpp"
#include "fxsmc/study/run.hpp"
#include "support/compare.hpp"

namespace fxsmc {
namespace {

RunConfig paper(const std::string& m, std::vector<std::string> sets = {}) {
  return load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/" + m + ".toml",
                     std::move(sets));
}

double max_abs_after(const std::vector<Signals>& log, double t0, double Signals::*f) {
  double m = 0;
  for (const auto& s : log)
    if (s.t >= t0) m = std::max(m, std::abs(s.*f));
  return m;
}

TEST(Plant, DampedDoubleIntegratorClosedForm) {
  // theta2 = 0 (MGL = 0), d = 0, u = U constant: x2' = -(B/J) x2 + U/J has a closed form.
  ManipulatorParams p;
  p.MGL = 0;
  p.d_norm_gain = 0;
  p.d_sin_amp = 0;
  p.J = 2.0;
  p.B = 3.0;
  const Manipulator plant(p, 1e-4);
  const double U = 1.5, k = p.B / p.J;
  using V2 = Eigen::Matrix<double, 2, 1>;
  const auto f = [&](double t, const V2& x) { return V2(x[1], plant.accel(t, x[0], x[1], U)); };
  V2 x(0.3, -0.7);
  const double h = 1e-3;
  for (int i = 0; i < 2000; ++i) x = rk4_step(f, i * h, x, h);
  const double t = 2.0, vinf = U / p.B;
  const double x2 = vinf + (-0.7 - vinf) * std::exp(-k * t);
  const double x1 = 0.3 + vinf * t + (-0.7 - vinf) * (1 - std::exp(-k * t)) / k;
  // RK4 global error ~ C h^4 with C ~ k^5 t: below 1e-11 here.
  EXPECT_NEAR(x[1], x2, 1e-11);
  EXPECT_NEAR(x[0], x1, 1e-11);
}

class EveryMethod : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryMethod, TracksTheReference) {
  const RunOutput r = run(paper(GetParam()));
  ASSERT_TRUE(r.sim.status.ok()) << r.sim.status.describe();
  // |e1| <= 5e-3 rad for t >= 2 s: the observers' steady-state bias leaves a few mrad.
  EXPECT_LT(max_abs_after(r.sim.log, 2.0, &Signals::e1), 5e-3);
  // x̂1 -> x1 in the steady state to 1e-3 rad.
  EXPECT_LT(max_abs_after(r.sim.log, 2.0, &Signals::xtilde1), 1e-3);
}

TEST_P(EveryMethod, ResultsSettleAsTheStepShrinks) {
  const RunOutput a = run(paper(GetParam(), {"simulation.t_final=3"}));
  const RunOutput b = run(paper(GetParam(), {"simulation.t_final=3", "simulation.step=0.0005"}));
  // IAE_e1 and IAE_xtilde1 change by under 5 % when h halves (sign() makes RK4 low order here).
  EXPECT_TRUE(test::near(a.metrics.IAE_e1, b.metrics.IAE_e1, 0.05, test::Tol::kRel));
  EXPECT_TRUE(test::near(a.metrics.IAE_xtilde1, b.metrics.IAE_xtilde1, 0.05, test::Tol::kRel));
}

INSTANTIATE_TEST_SUITE_P(Paper, EveryMethod, ::testing::Values("ffsmc", "ftsmc", "ofsmc"));

TEST(ClosedLoop, OfsmcChattersAndFfsmcDoesNot) {
  const RunOutput f = run(paper("ffsmc"));
  const RunOutput t = run(paper("ftsmc"));
  const RunOutput o = run(paper("ofsmc"));
  EXPECT_GE(o.metrics.ISV_u, 20 * f.metrics.ISV_u);  // issue 2 acceptance
  EXPECT_GT(o.metrics.chatter_u.tv_per_s, 50 * f.metrics.chatter_u.tv_per_s);
  EXPECT_GT(o.metrics.chatter_u.tv_per_s, 50 * t.metrics.chatter_u.tv_per_s);
  EXPECT_LT(f.metrics.chatter_u.hf_share, 0.01);
  EXPECT_GT(o.metrics.chatter_u.hf_share, 0.3);
}

TEST(ClosedLoop, StateObserverErrorDoesNotVanishUnderPersistentDisturbance) {
  // Derived from eq. (14) and (33): x̃2' = theta1 x̃2 - c1 x̂2 - d. With theta1 = -2 the error
  // settles near -d/2 (low-passed), not at 0 as Theorem 3 claims.
  const RunOutput r = run(paper("ffsmc"));
  double sum_x = 0, sum_d = 0;
  int n = 0;
  for (const auto& s : r.sim.log) {
    if (s.t < 5) continue;
    sum_x += s.xtilde2;
    sum_d += s.d;
    ++n;
  }
  const double mean_x = sum_x / n, mean_d = sum_d / n;
  EXPECT_GT(std::abs(mean_x), 0.02);
  EXPECT_NEAR(mean_x, -mean_d / 2, 0.1 * std::abs(mean_d / 2));
}

TEST(ClosedLoop, ObserverReadingGivesTheDisturbanceObserverNoInformation) {
  // With x1' := x̂2 and e1'' := x̂2' - x2d', q' = -c1 x̂2: d̂ tends to ~0 while d ~ 0.1.
  const RunOutput r = run(paper("ffsmc", {"simulation.derivatives=\"observer\""}));
  EXPECT_LT(max_abs_after(r.sim.log, 1.0, &Signals::dhat), 1e-3);
  EXPECT_GT(max_abs_after(r.sim.log, 1.0, &Signals::d), 0.05);
}

TEST(ClosedLoop, BackwardDifferenceIsCloseToTheOracle) {
  // The held backward differences lag by one step; the metrics stay within 2 % of the
  // diagnostic oracle's (true derivatives).
  const RunOutput bd = run(paper("ffsmc"));
  const RunOutput orc = run(paper("ffsmc", {"simulation.derivatives=\"oracle\""}));
  EXPECT_TRUE(test::near(bd.metrics.IAE_e1, orc.metrics.IAE_e1, 0.02, test::Tol::kRel));
  EXPECT_TRUE(test::near(bd.metrics.ISV_u, orc.metrics.ISV_u, 0.02, test::Tol::kRel));
}

TEST(ClosedLoop, DivergenceStopsWithStatusAndKeepsTheLog) {
  // A bound on |values| that the start-up transient exceeds: stops at once, keeps the samples.
  const RunOutput r = run(paper("ffsmc", {"simulation.max_abs=50"}));
  EXPECT_FALSE(r.sim.status.ok());
  EXPECT_EQ(r.sim.status.signal, "u");
  EXPECT_EQ(r.sim.log.size(), 1u);
  EXPECT_NE(r.sim.status.describe().find("diverged at t = 0"), std::string::npos);
}

TEST(ClosedLoop, ExplicitEulerWithLargeStepDivergesToNonFinite) {
  const RunOutput r = run(paper("ofsmc", {"simulation.integrator=\"euler\"", "simulation.step=0.05",
                                          "simulation.max_abs=1e300"}));
  ASSERT_FALSE(r.sim.status.ok());
  EXPECT_GT(r.sim.log.size(), 1u);
  EXPECT_LT(r.sim.status.t, 10.0);
}

}  // namespace
}  // namespace fxsmc
