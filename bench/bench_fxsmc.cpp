// Google Benchmark: one closed-loop RHS evaluation, one RK4 step, and a full 10 s paper run.
#include <benchmark/benchmark.h>

#include <cmath>

#include "fxsmc/io/config.hpp"
#include "fxsmc/sim/run.hpp"

namespace {

fxsmc::RunConfig paper(const char* m) {
  return fxsmc::load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/" + m + ".toml");
}

void BM_Rhs(benchmark::State& st) {
  const fxsmc::RunConfig cfg = paper("ffsmc");
  const fxsmc::Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  const fxsmc::ClosedLoop<fxsmc::Manipulator, fxsmc::SinusoidReference> loop(plant, cfg.reference, cfg.controller);
  fxsmc::State x = fxsmc::initial_state(cfg);
  x[fxsmc::kX1] = 1.1;
  const fxsmc::DerivativeEstimate est{-0.5, -1.0, 0.0, 0.1};
  double t = 0.3;
  for (auto _ : st) {
    benchmark::DoNotOptimize(loop.rhs(t, x, est));
    t += 1e-9;
  }
}
BENCHMARK(BM_Rhs);

void BM_Rk4Step(benchmark::State& st) {
  const fxsmc::RunConfig cfg = paper("ffsmc");
  const fxsmc::Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  const fxsmc::ClosedLoop<fxsmc::Manipulator, fxsmc::SinusoidReference> loop(plant, cfg.reference, cfg.controller);
  fxsmc::State x = fxsmc::initial_state(cfg);
  const fxsmc::DerivativeEstimate est{-0.5, -1.0, 0.0, 0.1};
  for (auto _ : st) {
    fxsmc::State y = fxsmc::rk4_step([&](double tt, const fxsmc::State& xx) { return loop.rhs(tt, xx, est); },
                                     0.3, x, 1e-3);
    benchmark::DoNotOptimize(y);
  }
}
BENCHMARK(BM_Rk4Step);

void BM_PaperRun(benchmark::State& st, const char* m) {
  const fxsmc::RunConfig cfg = paper(m);
  for (auto _ : st) {
    fxsmc::RunOutput r = fxsmc::run(cfg);
    benchmark::DoNotOptimize(r.metrics.ISV_u);
  }
}
BENCHMARK_CAPTURE(BM_PaperRun, ffsmc_10s, "ffsmc")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaperRun, ofsmc_10s, "ofsmc")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
