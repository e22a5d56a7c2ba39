// The deployable SampledController (control/sampled_controller.hpp) and the sampled-data
// simulation (simulation.controller_mode = "sampled"): discretisation contract, derivative
// sources at the sample rate, validation, ZOH, and agreement with continuous mode at Ts = h.
#include <gtest/gtest.h>

#include <cmath>

#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/study/run.hpp"
#include "support/compare.hpp"

namespace fxsmc {
namespace {

using test::near;
using Ctrl = SampledController<ManipulatorModel, SinusoidReference>;

RunConfig paper(const std::string& m, std::vector<std::string> sets = {}) {
  return load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/" + m + ".toml",
                     std::move(sets));
}

SampledControllerConfig scfg(DerivativeSource src, double ts) {
  SampledControllerConfig c;
  c.controller.method = Method::kFfsmc;
  c.controller.derivatives = src;
  c.sample_time = ts;
  return c;
}

TEST(SampledController, ForwardEulerOfTheControllerStates) {
  // c_{k+1} = c_k + Ts c'(t_k, y_k, c_k), with c' from ObserverController::evaluate directly.
  const ManipulatorModel model(ManipulatorParams{}, 1e-4);
  const SinusoidReference ref{};
  SampledControllerConfig cfg = scfg(DerivativeSource::kObserver, 2e-3);
  cfg.initial << 0.1, -0.2, 0.3, 0.05, 0.01, 0.02, -0.03;
  Ctrl ctrl(cfg, model, ref);
  const ObserverController<ManipulatorModel> oc(cfg.controller, model);
  CtrlState c = cfg.initial;
  for (int k = 0; k < 5; ++k) {
    const double t = 0.4 + k * 2e-3, y = 1.2 - 0.01 * k;
    const ControlSignals ref_sig = oc.evaluate(Measurement{t, y}, ref(t), c, DerivativeEstimate{});
    const double u = ctrl.update(t, y);
    EXPECT_EQ(u, ref_sig.u);
    for (int i = 0; i < kNCtrl; ++i) {
      EXPECT_EQ(ctrl.state_used()[i], c[i]);
      EXPECT_TRUE(
          near(ctrl.state()[i], c[i] + 2e-3 * ref_sig.rate[i], 1e-15 * (1 + std::abs(c[i]))));
    }
    c = c + 2e-3 * ref_sig.rate;
  }
}

TEST(SampledController, BackwardDifferenceUsesTheSamplePeriod) {
  // x1' = (y_k - y_{k-1}) / Ts from the second sample on (0 at the first), as BackwardDifference.
  const ManipulatorModel model(ManipulatorParams{}, 1e-4);
  Ctrl ctrl(scfg(DerivativeSource::kBackwardDifference, 5e-3), model, SinusoidReference{});
  (void)ctrl.update(0.0, 1.0);
  EXPECT_EQ(ctrl.last().x1_dot_est, 0.0);
  (void)ctrl.update(5e-3, 1.02);
  EXPECT_TRUE(near(ctrl.last().x1_dot_est, 0.02 / 5e-3, 1e-12));
  (void)ctrl.update(10e-3, 1.05);
  EXPECT_TRUE(near(ctrl.last().x1_dot_est, 0.03 / 5e-3, 1e-12));
  EXPECT_TRUE(near(ctrl.last().e1_ddot + SinusoidReference{}(10e-3).x2d_dot,
                   (1.05 - 2 * 1.02 + 1.0) / 25e-6, 1e-6));
}

TEST(SampledController, RejectsBadParametersAtConstruction) {
  const ManipulatorModel model(ManipulatorParams{}, 1e-4);
  const SinusoidReference ref{};
  EXPECT_THROW(Ctrl(scfg(DerivativeSource::kObserver, 0.0), model, ref), ConfigError);
  EXPECT_THROW(Ctrl(scfg(DerivativeSource::kOracle, 1e-3), model, ref), ConfigError);
  SampledControllerConfig c = scfg(DerivativeSource::kLevant, 1e-3);
  c.levant.order = 1;
  EXPECT_THROW(Ctrl(c, model, ref), ConfigError);
  c = scfg(DerivativeSource::kObserver, 1e-3);
  c.controller.gains.p[0] = 100;
  try {
    Ctrl bad(c, model, ref);
    ADD_FAILURE() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gains.p[0]"), std::string::npos) << e.what();
  }
}

TEST(SampledMode, MatchesContinuousModeAtTsEqualH) {
  // Ts = h = 1 ms: the differences are the ZOH of u over one step and forward Euler instead of
  // RK4 for the 7 controller states, both O(h). Stated tolerance: 2 % on ISV_u (5 % for OFSMC,
  // whose u switches directly, Remark 5, so the hold changes it most) and IAE_e1, 5 % on
  // IAE_xtilde1 and IAE_Z (the sign()-driven observer states), per method.
  for (const char* m : {"ffsmc", "ftsmc", "ofsmc"}) {
    const RunOutput c = run(paper(m));
    const RunOutput s = run(paper(
        m,
        {"simulation.controller_mode=\"sampled\"", "simulation.sample_time=0.001",
         "simulation.switching=\"explicit\""}));  // forward Euler (the sampled default: implicit)
    ASSERT_TRUE(c.sim.status.ok());
    ASSERT_TRUE(s.sim.status.ok());
    ASSERT_EQ(c.sim.log.size(), s.sim.log.size());
    const double isv_tol = std::string(m) == "ofsmc" ? 0.05 : 0.02;
    EXPECT_TRUE(near(s.metrics.ISV_u, c.metrics.ISV_u, isv_tol, test::Tol::kRel)) << m;
    EXPECT_TRUE(near(s.metrics.IAE_e1, c.metrics.IAE_e1, 0.02, test::Tol::kRel)) << m;
    EXPECT_TRUE(near(s.metrics.IAE_xtilde1, c.metrics.IAE_xtilde1, 0.05, test::Tol::kRel)) << m;
    EXPECT_TRUE(near(s.metrics.IAE_Z, c.metrics.IAE_Z, 0.05, test::Tol::kRel)) << m;
  }
}

TEST(SampledMode, HoldsUOverTheSamplePeriod) {
  const RunOutput s =
      run(paper("ffsmc", {"simulation.controller_mode=\"sampled\"", "simulation.sample_time=0.005",
                          "simulation.t_final=1.0"}));
  ASSERT_TRUE(s.sim.status.ok());
  const auto& log = s.sim.log;
  int changes_inside = 0, changes_at_samples = 0;
  for (std::size_t k = 1; k < log.size(); ++k) {
    if (log[k].u != log[k - 1].u) (k % 5 == 0 ? changes_at_samples : changes_inside)++;
  }
  EXPECT_EQ(changes_inside, 0);
  EXPECT_GT(changes_at_samples, 150);
  // The plant keeps moving between samples (RK4 at h), the controller's view does not.
  EXPECT_NE(log[1].x1, log[0].x1);
  EXPECT_EQ(log[1].x1_meas, log[0].x1_meas);
}

TEST(SampledMode, ConfigRules) {
  const auto msg = [](std::vector<std::string> sets) -> std::string {
    try {
      (void)paper("ffsmc", std::move(sets));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(
      msg({"simulation.controller_mode=\"sampled\"", "simulation.sample_time=0.0015"})
          .find("simulation.sample_time = 0.0015 must be a whole multiple of simulation.step"),
      std::string::npos);
  EXPECT_NE(msg({"simulation.controller_mode=\"sampled\"", "simulation.derivatives=\"oracle\""})
                .find("simulation.derivatives = \"oracle\" is not allowed"),
            std::string::npos);
  EXPECT_NE(msg({"simulation.sample_time=0.002"}).find("only used with simulation.controller_mode"),
            std::string::npos);
  EXPECT_NE(msg({"simulation.derivatives=\"levant\"", "levant.order=1"})
                .find("levant.order = 1 must be at least 2"),
            std::string::npos);
  EXPECT_NE(msg({"simulation.derivatives=\"levant\"", "levant.lipschitz=-1"})
                .find("levant.lipschitz = -1 must be positive"),
            std::string::npos);
  EXPECT_NE(
      msg({"measurement.noise=\"gaussian\""}).find("measurement.noise_std = 0 must be positive"),
      std::string::npos);
  EXPECT_NE(msg({"measurement.delay_samples=-1"}).find("measurement.delay_samples = -1"),
            std::string::npos);
  EXPECT_NE(msg({"actuator.u_max=-2"}).find("actuator.u_max = -2 must be non-negative"),
            std::string::npos);
  EXPECT_NE(msg({"measurement.noyse=\"none\""}).find("did you mean \"measurement.noise\""),
            std::string::npos);
  EXPECT_EQ(
      msg({"simulation.controller_mode=\"sampled\"", "simulation.sample_time=0.002",
           "simulation.derivatives=\"levant\"", "levant.order=3", "measurement.noise=\"uniform\"",
           "measurement.noise_bound=1e-4", "measurement.counts_per_rev=4096", "actuator.u_max=20"}),
      "");
}

TEST(SampledMode, ExampleConfigLoads) {
  const RunConfig c =
      load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/robustness/ffsmc_levant_sampled.toml");
  EXPECT_EQ(c.sim.mode, ControllerMode::kSampled);
  EXPECT_EQ(c.controller.derivatives, DerivativeSource::kLevant);
  EXPECT_EQ(c.extras.measurement.noise, NoiseKind::kGaussian);
}

TEST(SampledMode, LevantRunsInBothModes) {
  for (const char* mode : {"continuous", "sampled"}) {
    const RunOutput r =
        run(paper("ffsmc", {std::string("simulation.controller_mode=\"") + mode + "\"",
                            "simulation.derivatives=\"levant\"", "simulation.t_final=5"}));
    ASSERT_TRUE(r.sim.status.ok()) << mode << ": " << r.sim.status.describe();
    EXPECT_LT(std::abs(r.sim.log.back().e1), 0.05) << mode;  // tracks cos t
  }
}

}  // namespace
}  // namespace fxsmc
