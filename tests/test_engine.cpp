// The one loop engine (sim/engine.hpp) and the one run composition (study/run.hpp): every
// command sees the same status, t_f, partial flag and metrics; the driver runs batches of lanes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstring>

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/study/run.hpp"
#include "support/process.hpp"

namespace fxsmc {
namespace {

std::string cfg_path(const std::string& rel) { return std::string(FXSMC_SOURCE_DIR) + "/" + rel; }

/// Bit-for-bit equality of two doubles (NaN == NaN).
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_metrics(const Metrics& a, const Metrics& b) {
  EXPECT_TRUE(same(a.t_final, b.t_final)) << a.t_final << " vs " << b.t_final;
  for (auto f : {&Metrics::ISV_u, &Metrics::IAE_e1, &Metrics::IAE_e2, &Metrics::IAE_ehat1,
                 &Metrics::IAE_ehat2, &Metrics::IAE_xtilde1, &Metrics::IAE_xtilde2, &Metrics::IAE_Z,
                 &Metrics::IAE_dtilde}) {
    EXPECT_TRUE(same(a.*f, b.*f)) << a.*f << " vs " << b.*f;
  }
  for (auto f : {&Metrics::conv_xtilde1, &Metrics::conv_xtilde2, &Metrics::conv_e1,
                 &Metrics::conv_e2, &Metrics::conv_Z, &Metrics::conv_dtilde, &Metrics::conv_s1,
                 &Metrics::conv_s2, &Metrics::conv_sigma, &Metrics::conv_xi}) {
    ASSERT_EQ((a.*f).has_value(), (b.*f).has_value());
    if ((a.*f).has_value()) {
      EXPECT_TRUE(same(*(a.*f), *(b.*f)));
    }
  }
  EXPECT_TRUE(same(a.chatter_u.tv_per_s, b.chatter_u.tv_per_s));
  EXPECT_TRUE(same(a.chatter_dhat.tv_per_s, b.chatter_dhat.tv_per_s));
  EXPECT_EQ(a.partial, b.partial);
}

// Drift 1: `simulate` (run) and sweeps/settle (run_summary) applied the partial-run rule
// differently: run_summary fed the bad sample into the metrics (t_f = 0.24 s, partial = false).
TEST(Drift, DivergedRunHasTheSameMetricsInSimulateAndSweep) {
  const RunConfig cfg = load_config(cfg_path("configs/examples/unstable.toml"));
  const RunOutput full = run(cfg);
  const RunSummary sum = run_summary(cfg, true);
  ASSERT_TRUE(full.sim.status.diverged());
  EXPECT_EQ(sum.status.describe(), full.sim.status.describe());
  EXPECT_TRUE(full.metrics.partial);
  EXPECT_TRUE(sum.metrics.partial);
  // The bad sample is logged (t = 0.24 s) but no metric covers it: t_f is the sample before.
  EXPECT_DOUBLE_EQ(full.sim.log.back().t, 0.24);
  EXPECT_DOUBLE_EQ(full.metrics.t_final, 0.22);
  EXPECT_TRUE(std::isfinite(sum.metrics.ISV_u));
  expect_same_metrics(full.metrics, sum.metrics);
  EXPECT_TRUE(same(full.metrics.chatter_u.hf_share, sum.metrics.chatter_u.hf_share));
}

// A partial run has no convergence time at all (docs/interpretation.md#14), the surfaces' and
// the observer's (conv_s1, conv_s2, conv_sigma, conv_xi) included: every kConvergence metric.
TEST(Drift, DivergedRunHasNoConvergenceTime) {
  // Converges within 2 s, then a disturbance step of 1e12 at t = 5 s ends it (|u| > max_abs).
  const RunConfig cfg = load_config(cfg_path("configs/examples/manipulator_expression.toml"),
                                    {"plant.d=\"0.1*sin(10*t) + (t > 5 ? 1e12 : 0)\""});
  const RunSummary sum = run_summary(cfg, false);
  ASSERT_TRUE(sum.metrics.partial);
  int n = 0;
  for (const MetricDef& d : kMetricTable) {
    if (d.kind != MetricKind::kConvergence) continue;
    ++n;
    EXPECT_FALSE(d.get(sum.metrics).has_value()) << d.name;
  }
  EXPECT_EQ(n, 10);
}

TEST(Drift, CompleteRunsAgreeToTheBitInEveryMode) {
  for (const char* c : {"configs/paper/ffsmc.toml", "configs/robustness/ffsmc_levant_sampled.toml",
                        "configs/examples/manipulator_expression.toml"}) {
    SCOPED_TRACE(c);
    const RunConfig cfg = load_config(cfg_path(c), {"simulation.t_final=1"});
    const RunOutput full = run(cfg);
    const RunSummary sum = run_summary(cfg, true);
    ASSERT_TRUE(full.sim.status.ok());
    expect_same_metrics(full.metrics, sum.metrics);
    EXPECT_TRUE(same(full.metrics.chatter_u.hf_share, sum.metrics.chatter_u.hf_share));
    expect_same_metrics(full.metrics, metrics_of(full.sim, cfg.metrics));
  }
}

// Drift 4: the multi-joint loop never polled for a stop, and sweeps refused multi-joint configs.
TEST(Drift, MultiJointRunStopsOnRequest) {
  const RunConfig cfg = load_config(cfg_path("configs/examples/two_link.toml"));
  StopSource stop;
  stop.request(SIGTERM);
  const MultiRunOutput r = run_multi(cfg, &stop);
  EXPECT_TRUE(r.sim.status.interrupted());
  EXPECT_THAT(r.sim.status.describe(), ::testing::HasSubstr("interrupted by SIGTERM at t = 0"));
  EXPECT_TRUE(r.sim.logs[0].empty());
}

TEST(Drift, MultiJointSummaryMatchesTheStoredRunPerJoint) {
  const RunConfig cfg =
      load_config(cfg_path("configs/examples/two_link.toml"), {"simulation.t_final=2"});
  const MultiRunOutput full = run_multi(cfg);
  const RunSummary sum = run_summary(cfg, true);
  ASSERT_EQ(sum.joints.size(), 2U);
  ASSERT_TRUE(sum.status.ok()) << sum.status.describe();
  for (std::size_t i = 0; i < 2; ++i) expect_same_metrics(full.metrics[i], sum.joints[i]);
}

// Drift 4: the eq. (8) check ran only in continuous single-joint mode.
TEST(Drift, VanishingGStopsTheSampledLoopToo) {
  const std::string text = R"toml(
method = "ffsmc"
[simulation]
t_final = 2.0
[plant]
model = "expression"
f = "-2*x2 - 10*sin(x1)"
g = "1 - t"
d = "0"
delta1 = "2*(abs(xhat2) + 1)"
delta2 = "2*(abs(xhat2) + 2.1)"
eta = 1.0
[reference]
model = "expression"
x1d = "cos(t)"
x2d = "-sin(t)"
x2d_dot = "-cos(t)"
)toml";
  const std::vector<std::string> sampled = {"simulation.controller_mode=\"sampled\"",
                                            "simulation.sample_time=0.002",
                                            "known_input.lipschitz=10"};
  for (const auto& sets : {std::vector<std::string>{}, sampled}) {
    SCOPED_TRACE(sets.size());
    const RunConfig cfg = parse_config(text, "g.toml", sets);
    const RunOutput r = run(cfg);  // the outcome says how the run ended; nothing is thrown
    EXPECT_EQ(r.sim.status.reason, SimStatus::Reason::kGVanished);
    EXPECT_EQ(r.sim.status.word(), "g-failure");
    EXPECT_NEAR(r.sim.status.t, 1.0, 1e-3);  // g = 1 - t reaches g_min near t = 1
    EXPECT_TRUE(r.metrics.partial);
    EXPECT_THAT(stop_message(cfg, r.sim.status), ::testing::HasSubstr("plant.g"));
  }
}

// ---- the driver on a batch of two lanes ------------------------------------------------------

/// Two doubles, lane-wise arithmetic (what a SIMD register does, in tests).
struct Lane2 {
  double v[2]{0.0, 0.0};
  constexpr Lane2() = default;
  constexpr Lane2(double a) : v{a, a} {}  // NOLINT(google-explicit-constructor): broadcast
  constexpr Lane2(double a, double b) : v{a, b} {}
  friend Lane2 operator+(Lane2 a, Lane2 b) { return {a.v[0] + b.v[0], a.v[1] + b.v[1]}; }
  friend Lane2 operator-(Lane2 a, Lane2 b) { return {a.v[0] - b.v[0], a.v[1] - b.v[1]}; }
  friend Lane2 operator*(Lane2 a, Lane2 b) { return {a.v[0] * b.v[0], a.v[1] * b.v[1]}; }
};
Lane2 sin(Lane2 a) { return {std::sin(a.v[0]), std::sin(a.v[1])}; }
double sin(double a) { return std::sin(a); }

/// Two lane-wise booleans (the mask the engine's value check builds).
struct Mask2 {
  bool v[2]{true, true};
  constexpr explicit Mask2(bool a) : v{a, a} {}
  constexpr Mask2(bool a, bool b) : v{a, b} {}
  friend Mask2 operator&(Mask2 a, Mask2 b) { return {a.v[0] && b.v[0], a.v[1] && b.v[1]}; }
};
Mask2 operator<=(Lane2 a, Lane2 b) { return {a.v[0] <= b.v[0], a.v[1] <= b.v[1]}; }

}  // namespace

template <>
struct Lanes<Lane2> {
  using Mask = Mask2;
  static constexpr int kWidth = 2;
  [[nodiscard]] static double get(const Lane2& x, int lane) noexcept {
    return x.v[static_cast<std::size_t>(lane)];
  }
  static void store(const Lane2& x, double* out) noexcept {
    out[0] = x.v[0];
    out[1] = x.v[1];
  }
  [[nodiscard]] static bool lane(const Mask2& m, int lane) noexcept {
    return m.v[static_cast<std::size_t>(lane)];
  }
  [[nodiscard]] static Lane2 abs(const Lane2& x) noexcept {
    return {std::abs(x.v[0]), std::abs(x.v[1])};
  }
};

namespace {

/// A pendulum x1'' = -k1 x1 - k2 x1' - sin(x1) + u under u = -kp e1 tracking x1d = 0; one value
/// type for a single run (double) and a batch (Lane2). kp < 0 makes it diverge.
template <class V>
struct Vec2 {
  V a{0.0}, b{0.0};
  friend Vec2 operator+(const Vec2& x, const Vec2& y) { return {x.a + y.a, x.b + y.b}; }
  friend Vec2 operator*(double s, const Vec2& x) { return {V(s) * x.a, V(s) * x.b}; }
};

template <class V>
struct PendulumSystem {
  using Value = V;
  using StateVec = Vec2<V>;
  static constexpr int kJoints = 1;
  using Evaluation = LoopEvaluation<V, 1, StateVec>;
  V kp, kd;
  V held_x1{0.0};  // sampled once per step, as a derivative source is
  void sample(long /*k*/, double /*t*/, const StateVec& x) { held_x1 = x.a; }
  [[nodiscard]] StateVec rate(double /*t*/, const StateVec& x) const {
    const V u = V(0.0) - kp * x.a - kd * held_x1;
    return {x.b, V(0.0) - V(2.0) * x.b - sin(x.a) + u};
  }
  [[nodiscard]] Evaluation evaluate(double t, const StateVec& x) const {
    Evaluation e;
    e.rate = rate(t, x);
    BasicSignals<V>& s = e.signals[0];
    s.t = V(t);
    s.x1 = x.a;
    s.x2 = x.b;
    s.e1 = x.a;
    s.u = V(0.0) - kp * x.a - kd * held_x1;
    s.u_cmd = s.u;
    return e;
  }
  [[nodiscard]] V g(int /*joint*/, double /*t*/, const StateVec& /*x*/) const { return V(1.0); }
  [[nodiscard]] V x1(int /*joint*/, const StateVec& x) const { return x.a; }
  template <class F>
  void for_each_checked(const Evaluation& ev, const StateVec& x, F&& f) const {
    f(0, "x1", x.a);
    f(0, "x2", x.b);
    f(0, "u", ev.signals[0].u);
  }
};

TEST(Engine, TwoLaneBatchMatchesTwoScalarRunsBitForBit) {
  SimSettings set;
  set.t_final = 3.0;
  set.step = 1e-3;
  set.max_abs = 1e3;
  // Lane 0 settles; lane 1 has positive feedback and exceeds max_abs after about a second.
  const double kp[2] = {4.0, -60.0}, kd[2] = {0.5, 0.1}, x0[2] = {1.0, 0.5};
  MetricsSettings ms;
  std::array<SimStatus, 2> scalar_status;
  std::array<std::vector<Signals>, 2> scalar_log;
  std::array<Metrics, 2> scalar_metrics;
  for (int w = 0; w < 2; ++w) {
    PendulumSystem<double> sys{kp[w], kd[w]};
    LogSink<1> log(1, 0);
    MetricsSink<1> met(1, set.step, ms, true);
    scalar_status[static_cast<std::size_t>(w)] =
        drive(sys, Vec2<double>{x0[w], 0.0}, set, nullptr, log, met)[0];
    scalar_log[static_cast<std::size_t>(w)] = log.log(0, 0);
    scalar_metrics[static_cast<std::size_t>(w)] = met.metrics(0, 0);
  }
  ASSERT_TRUE(scalar_status[0].ok());
  ASSERT_TRUE(scalar_status[1].diverged());
  ASSERT_LT(scalar_log[1].size(), scalar_log[0].size() / 2);  // stopped early

  PendulumSystem<Lane2> batch{Lane2(kp[0], kp[1]), Lane2(kd[0], kd[1])};
  LogSink<1> log(2, 0);
  MetricsSink<1> met(2, set.step, ms, true);
  const auto st =
      drive(batch, Vec2<Lane2>{Lane2(x0[0], x0[1]), Lane2(0.0)}, set, nullptr, log, met);
  for (int w = 0; w < 2; ++w) {
    SCOPED_TRACE(w);
    const auto wi = static_cast<std::size_t>(w);
    EXPECT_EQ(st[wi].describe(), scalar_status[wi].describe());
    const std::vector<Signals>& a = log.log(w, 0);
    ASSERT_EQ(a.size(), scalar_log[wi].size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      for (const SignalColumn& c : kSignalColumns) {
        ASSERT_TRUE(same(a[k].*c.member, scalar_log[wi][k].*c.member)) << c.name << " at " << k;
      }
    }
    expect_same_metrics(met.metrics(w, 0), scalar_metrics[wi]);
  }
  EXPECT_TRUE(met.metrics(1, 0).partial);
}

TEST(Engine, StopRequestEndsEveryLane) {
  SimSettings set;
  set.t_final = 20.0;
  PendulumSystem<Lane2> batch{Lane2(4.0, 5.0), Lane2(0.5)};
  StopSource stop;
  stop.request(SIGINT);
  LogSink<1> log(2, 0);
  const auto st = drive(batch, Vec2<Lane2>{Lane2(1.0), Lane2(0.0)}, set, &stop, log);
  EXPECT_TRUE(st[0].interrupted());
  EXPECT_TRUE(st[1].interrupted());
  EXPECT_TRUE(log.log(0, 0).empty());
}

// The canonical grid (issue 13, "0.40700000000000003"): with a whole-number rate 1/h every t_k is
// the double nearest to k h, so it prints as the decimal the user expects; the stage times are
// the grid's own values (stage 4 of step k == t_{k+1}, bit for bit).
TEST(TimeGrid, WholeNumberRateGivesTheNearestDoubleToKH) {
  SimSettings s;
  s.step = 1e-3;
  const TimeGrid g = TimeGrid::of(s);
  EXPECT_EQ(g.rate, 1000.0);
  EXPECT_TRUE(same(g.at(407), 0.407));       // k * 0.001 is 0.40700000000000003
  EXPECT_FALSE(same(407.0 * 0.001, 0.407));  // ... which is why the grid divides
  EXPECT_TRUE(same(g.mid(407), 0.4075));     // (2k + 1) / (2R)
  EXPECT_TRUE(same(g.stages(406).next, g.stages(407).t));
  EXPECT_EQ(fmt::format("{}", g.at(9999)), "9.999");  // shortest round trip, every k
  int off = 0;
  for (long k = 0; k <= 10000; ++k) {
    off += fmt::format("{}", g.at(k)).size() > 6 ? 1 : 0;  // "9.999" at most: no long tails
  }
  EXPECT_EQ(off, 0);
  s.step = 5e-4;
  EXPECT_EQ(TimeGrid::of(s).rate, 2000.0);
  EXPECT_TRUE(same(TimeGrid::of(s).at(815), 0.4075));
}

TEST(TimeGrid, OtherStepsKeepTZeroPlusKH) {
  SimSettings s;
  s.step = 3e-3;  // 1/h = 333.33...: no whole-number rate
  s.t0 = 0.25;
  const TimeGrid g = TimeGrid::of(s);
  EXPECT_EQ(g.rate, 0.0);
  EXPECT_TRUE(same(g.at(7), 0.25 + 7.0 * 3e-3));
  EXPECT_TRUE(same(g.mid(7), 0.25 + 7.5 * 3e-3));
}

TEST(TimeGrid, TheTimeseriesColumnPrintsTheGridTimes) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / ("fxsmc_timegrid_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const test::Outcome o =
      test::run_cli({FXSMC_CLI, "simulate", cfg_path("configs/paper/ffsmc.toml"), "--set",
                     "simulation.t_final=0.5", "--out", out.string()});
  ASSERT_TRUE(o.exited && o.code == 0) << o.describe();
  std::ifstream in(out / "timeseries.csv");
  std::string line;
  for (int i = 0; i <= 408 && std::getline(in, line); ++i) {
  }
  EXPECT_EQ(line.substr(0, line.find(',')), "0.407");  // row k = 407 (after the header)
  fs::remove_all(out);
}

}  // namespace
}  // namespace fxsmc
