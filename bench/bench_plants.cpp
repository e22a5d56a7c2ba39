// Google Benchmark: the cost of an expression plant (muParser byte code) against the compiled
// manipulator it reproduces, per closed-loop RHS evaluation and per full 10 s run; and the
// two-link arm (two controllers + the coupled dynamics). Numbers: docs/plants.md.
#include <benchmark/benchmark.h>

#include "fxsmc/io/config.hpp"
#include "fxsmc/study/run.hpp"

namespace {

fxsmc::RunConfig cfg_of(const char* rel) {
  return fxsmc::load_config(std::string(FXSMC_SOURCE_DIR) + "/" + rel);
}
const fxsmc::DerivativeEstimate kEst{-0.5, -1.0, 0.0, 0.1};

void BM_RhsCompiled(benchmark::State& st) {
  const fxsmc::RunConfig cfg = cfg_of("configs/paper/ffsmc.toml");
  const fxsmc::ClosedLoop<fxsmc::Manipulator, fxsmc::SinusoidReference> loop(
      fxsmc::Manipulator(cfg.plant, cfg.controller.gains.c[0]), cfg.reference, cfg.controller);
  fxsmc::State x = fxsmc::initial_state(cfg);
  double t = 0.3;
  for (auto _ : st) {
    benchmark::DoNotOptimize(loop.rhs(t, x, kEst));
    t += 1e-9;
  }
}
BENCHMARK(BM_RhsCompiled);

void BM_RhsExpression(benchmark::State& st) {
  const fxsmc::RunConfig cfg = cfg_of("configs/examples/manipulator_expression.toml");
  const fxsmc::ClosedLoop<fxsmc::ExpressionPlant, fxsmc::ExpressionReference> loop(
      fxsmc::make_expression_plant(cfg.expression_plant, fxsmc::expression_probe(cfg)),
      fxsmc::make_expression_reference(cfg.expression_reference, 0.0), cfg.controller);
  fxsmc::State x = fxsmc::initial_state(cfg);
  double t = 0.3;
  for (auto _ : st) {
    benchmark::DoNotOptimize(loop.rhs(t, x, kEst));
    t += 1e-9;
  }
}
BENCHMARK(BM_RhsExpression);

void BM_RhsTwoLink(benchmark::State& st) {
  const fxsmc::RunConfig cfg = cfg_of("configs/examples/two_link.toml");
  using Loop = fxsmc::MultiClosedLoop<fxsmc::TwoLinkArm, fxsmc::SinusoidReference>;
  const Loop loop(fxsmc::TwoLinkArm(cfg.two_link.params, {1e-4, 1e-4}), cfg.two_link.reference,
                  {cfg.controller, cfg.controller});
  Loop::MState x = Loop::MState::Zero();
  x[fxsmc::kX1] = 0.8;
  x[fxsmc::kNx + fxsmc::kX1] = 1.7;
  const Loop::Held held{kEst, kEst};
  double t = 0.3;
  for (auto _ : st) {
    benchmark::DoNotOptimize(loop.rhs(t, x, held));
    t += 1e-9;
  }
}
BENCHMARK(BM_RhsTwoLink);

void BM_Run10s(benchmark::State& st, const char* rel) {
  const fxsmc::RunConfig cfg = cfg_of(rel);
  for (auto _ : st) {
    if (fxsmc::is_multi_joint(cfg)) {
      benchmark::DoNotOptimize(fxsmc::run_multi(cfg).metrics[0].ISV_u);
    } else {
      benchmark::DoNotOptimize(fxsmc::run(cfg).metrics.ISV_u);
    }
  }
}
BENCHMARK_CAPTURE(BM_Run10s, compiled_manipulator, "configs/paper/ffsmc.toml")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run10s, expression_manipulator, "configs/examples/manipulator_expression.toml")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Run10s, two_link, "configs/examples/two_link.toml")
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
