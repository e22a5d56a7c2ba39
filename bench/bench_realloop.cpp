// Google Benchmark: the cost of one SampledController::update (the whole deployable controller,
// one sample) per derivative source, and of one Levant differentiator update per order.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/io/config.hpp"

namespace {

void BM_SampledUpdate(benchmark::State& st, fxsmc::DerivativeSource src,
                      fxsmc::Switching sw = fxsmc::Switching::kExplicit,
                      const char* method = "ffsmc") {
  std::string path = FXSMC_SOURCE_DIR "/configs/paper/";
  path += method;
  path += ".toml";
  const fxsmc::RunConfig cfg = fxsmc::load_config(path);
  fxsmc::SampledControllerConfig sc;
  sc.controller = cfg.controller;
  sc.controller.derivatives = src;
  sc.sample_time = 1e-3;
  sc.switching = sw;
  const fxsmc::ManipulatorModel model(cfg.plant, cfg.controller.gains.c[0]);
  fxsmc::SampledController<fxsmc::ManipulatorModel, fxsmc::SinusoidReference> ctrl(sc, model,
                                                                                   cfg.reference);
  // run in along the reference so the states are in their operating range
  long k = 0;
  for (; k < 3000; ++k)
    (void)ctrl.update(static_cast<double>(k) * 1e-3, std::cos(static_cast<double>(k) * 1e-3));
  for (auto _ : st) {
    const double t = static_cast<double>(k) * 1e-3;
    benchmark::DoNotOptimize(ctrl.update(t, std::cos(t) + 1e-4 * std::sin(1e3 * t)));
    ++k;
  }
}
BENCHMARK_CAPTURE(BM_SampledUpdate, backward_difference,
                  fxsmc::DerivativeSource::kBackwardDifference);
BENCHMARK_CAPTURE(BM_SampledUpdate, observer, fxsmc::DerivativeSource::kObserver);
BENCHMARK_CAPTURE(BM_SampledUpdate, levant, fxsmc::DerivativeSource::kLevant);
// simulation.switching = "implicit" (issue 16): the Newton steps of core/implicit.hpp included.
BENCHMARK_CAPTURE(BM_SampledUpdate, implicit_backward_difference,
                  fxsmc::DerivativeSource::kBackwardDifference, fxsmc::Switching::kImplicit);
BENCHMARK_CAPTURE(BM_SampledUpdate, implicit_observer, fxsmc::DerivativeSource::kObserver,
                  fxsmc::Switching::kImplicit);
BENCHMARK_CAPTURE(BM_SampledUpdate, implicit_levant, fxsmc::DerivativeSource::kLevant,
                  fxsmc::Switching::kImplicit);
BENCHMARK_CAPTURE(BM_SampledUpdate, known_input, fxsmc::DerivativeSource::kKnownInput);
BENCHMARK_CAPTURE(BM_SampledUpdate, implicit_known_input, fxsmc::DerivativeSource::kKnownInput,
                  fxsmc::Switching::kImplicit);
BENCHMARK_CAPTURE(BM_SampledUpdate, ofsmc_explicit_backward_difference,
                  fxsmc::DerivativeSource::kBackwardDifference, fxsmc::Switching::kExplicit,
                  "ofsmc");
BENCHMARK_CAPTURE(BM_SampledUpdate, ofsmc_implicit_backward_difference,
                  fxsmc::DerivativeSource::kBackwardDifference, fxsmc::Switching::kImplicit,
                  "ofsmc");

void BM_LevantUpdate(benchmark::State& st) {
  fxsmc::LevantParams p;
  p.order = static_cast<int>(st.range(0));
  p.lipschitz = 10.0;
  fxsmc::LevantDifferentiator d(p, 1e-3);
  double t = 0.0;
  for (auto _ : st) {
    d.update(std::sin(t));
    benchmark::DoNotOptimize(d.z(1));
    t += 1e-3;
  }
}
BENCHMARK(BM_LevantUpdate)->DenseRange(2, 5);

}  // namespace

BENCHMARK_MAIN();
