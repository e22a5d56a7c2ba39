// Google Benchmark: one controller+observer evaluation, one closed-loop RHS evaluation, one RK4
// step, a full 10 s paper run, sweep throughput over threads, and the per-call cost of the libm
// functions the step needs (the transcendental floor, docs/performance.md).
#include <benchmark/benchmark.h>

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <type_traits>

#include "fxsmc/core/packed_pow.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/study/run.hpp"

namespace {

fxsmc::RunConfig paper(const char* m) {
  return fxsmc::load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/" + m + ".toml");
}

void BM_Rhs(benchmark::State& st) {
  const fxsmc::RunConfig cfg = paper("ffsmc");
  const fxsmc::Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  const fxsmc::ClosedLoop<fxsmc::Manipulator, fxsmc::SinusoidReference> loop(plant, cfg.reference,
                                                                             cfg.controller);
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

// One controller + observer evaluation (eq. 12-15) at a generic point: what each RK4 stage pays
// besides the plant. Pow: the laws' power policy (NativePowers: the scalar engine's calls;
// PackedPowers<K>: the single-run SIMD engine's groups, core/packed_pow.hpp).
template <class Pow>
void controller_eval(benchmark::State& st) {
  const fxsmc::RunConfig cfg = paper("ffsmc");
  const fxsmc::ManipulatorModel model(cfg.plant, cfg.controller.gains.c[0]);
  const fxsmc::ObserverController<fxsmc::ManipulatorModel> ctrl(cfg.controller, model);
  fxsmc::CtrlState c;
  c << 0.5, -0.2, -0.4, 0.3, 0.1, -0.05, 0.02;
  const fxsmc::DerivativeEstimate est{-0.6, -1.5, 0.0, 0.25};
  double t = 0.3;
  for (auto _ : st) {
    const fxsmc::RefSample ref = cfg.reference(t);
    benchmark::DoNotOptimize(ctrl.evaluate<Pow>(fxsmc::Measurement{t, 0.7}, ref, c, est));
    t += 1e-9;
  }
}

void BM_ControllerEval(benchmark::State& st) { controller_eval<fxsmc::NativePowers>(st); }
BENCHMARK(BM_ControllerEval);

/// False (and the benchmark skipped) when this CPU lacks kernel K's instruction set.
template <class K>
bool cpu_has(benchmark::State& st) {
  const fxsmc::SimdLevel need = std::is_same_v<K, fxsmc::PackedAvx512> ? fxsmc::SimdLevel::kAvx512
                                : std::is_same_v<K, fxsmc::PackedAvx2> ? fxsmc::SimdLevel::kAvx2
                                                                       : fxsmc::SimdLevel::kSse2;
  if (fxsmc::detected_simd_level() >= need) return true;
  st.SkipWithError("this CPU lacks the kernel's instruction set");
  return false;
}

// The same evaluation with the single-run SIMD engine's packed powers: three groups (A: 5
// bases, B: 2, C: 1 for the paper's FFSMC), one vector log + exp each.
template <class K>
void BM_ControllerEvalPacked(benchmark::State& st) {
  if (cpu_has<K>(st)) controller_eval<fxsmc::PackedPowers<K>>(st);
}
BENCHMARK_TEMPLATE(BM_ControllerEvalPacked, fxsmc::PackedSse2);
BENCHMARK_TEMPLATE(BM_ControllerEvalPacked, fxsmc::PackedAvx2);
BENCHMARK_TEMPLATE(BM_ControllerEvalPacked, fxsmc::PackedAvx512);

void BM_Rk4Step(benchmark::State& st) {
  const fxsmc::RunConfig cfg = paper("ffsmc");
  const fxsmc::Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  const fxsmc::ClosedLoop<fxsmc::Manipulator, fxsmc::SinusoidReference> loop(plant, cfg.reference,
                                                                             cfg.controller);
  fxsmc::State x = fxsmc::initial_state(cfg);
  const fxsmc::DerivativeEstimate est{-0.5, -1.0, 0.0, 0.1};
  for (auto _ : st) {
    fxsmc::State y = fxsmc::rk4_step(
        [&](double tt, const fxsmc::State& xx) { return loop.rhs(tt, xx, est); }, 0.3, x, 1e-3);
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

// The simulation alone (no metrics), as a sweep would run it: 10 s of the paper's FFSMC case.
void BM_Simulate10s(benchmark::State& st) {
  const fxsmc::RunConfig cfg = paper("ffsmc");
  const fxsmc::Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  const fxsmc::ClosedLoop<fxsmc::Manipulator, fxsmc::SinusoidReference> loop(plant, cfg.reference,
                                                                             cfg.controller);
  for (auto _ : st) {
    fxsmc::SimResult r = fxsmc::simulate(loop, fxsmc::initial_state(cfg), cfg.sim);
    benchmark::DoNotOptimize(r.log.back().u);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_Simulate10s)->Unit(benchmark::kMillisecond);

// BM_Simulate10s on the single-run SIMD engine (`fxsmc simulate --engine simd`): the same loop,
// system and log with the laws' powers packed (core/packed_pow.hpp).
template <class K>
void BM_Simulate10sSimd(benchmark::State& st) {
  if (!cpu_has<K>(st)) return;
  using Pow = fxsmc::PackedPowers<K>;
  const fxsmc::RunConfig cfg = paper("ffsmc");
  const fxsmc::Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  const fxsmc::BasicClosedLoop<fxsmc::Manipulator, fxsmc::SinusoidReference, double, Pow> loop(
      plant, cfg.reference, cfg.controller);
  const fxsmc::LoopExtras ideal{};
  for (auto _ : st) {
    fxsmc::BasicContinuousSystem<fxsmc::Manipulator, fxsmc::SinusoidReference, double, Pow> sys(
        loop, cfg.sim.step, ideal);
    fxsmc::SimResult r = fxsmc::simulate_system(sys, fxsmc::initial_state(cfg), cfg.sim);
    benchmark::DoNotOptimize(r.log.back().u);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK_TEMPLATE(BM_Simulate10sSimd, fxsmc::PackedSse2)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Simulate10sSimd, fxsmc::PackedAvx2)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Simulate10sSimd, fxsmc::PackedAvx512)->Unit(benchmark::kMillisecond);

// Sweep throughput: independent 10 s simulations on 1 and 2 threads (items_per_second = runs/s,
// summed over threads). Until `fxsmc sweep` lands this is the throughput figure.
void BM_SweepThroughput(benchmark::State& st) {
  const fxsmc::RunConfig cfg = paper("ffsmc");
  const fxsmc::Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  const fxsmc::ClosedLoop<fxsmc::Manipulator, fxsmc::SinusoidReference> loop(plant, cfg.reference,
                                                                             cfg.controller);
  fxsmc::State x0 = fxsmc::initial_state(cfg);
  x0[fxsmc::kX1] += 1e-3 * st.thread_index();
  for (auto _ : st) {
    fxsmc::SimResult r = fxsmc::simulate(loop, x0, cfg.sim);
    benchmark::DoNotOptimize(r.log.back().u);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_SweepThroughput)->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// Per-call cost of the libm functions of one RK4 step, on arguments in the ranges the paper run
// produces. Independent calls (throughput): the floor is the time these calls alone would take.
constexpr std::size_t kN = 1024;
std::array<double, kN> args(double lo, double hi, unsigned seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::array<double, kN> a{};
  for (double& v : a) v = u(gen);
  return a;
}
template <class F>
void libm_loop(benchmark::State& st, const std::array<double, kN>& a, F f) {
  for (auto _ : st) {
    double acc = 0.0;
    for (double v : a) acc += f(v);
    benchmark::DoNotOptimize(acc);
  }
  st.SetItemsProcessed(st.iterations() * static_cast<long>(kN));
}
void BM_Libm_pow(benchmark::State& st) {
  const auto a = args(1e-4, 3.0, 1);
  libm_loop(st, a, [](double v) { return std::pow(v, 101.0 / 103.0); });
}
void BM_Libm_sin(benchmark::State& st) {
  const auto a = args(-3.0, 3.0, 2);
  libm_loop(st, a, [](double v) { return std::sin(v); });
}
void BM_Libm_sin_large(benchmark::State& st) {  // sin(10 t), t in [0, 10]
  const auto a = args(0.0, 100.0, 3);
  libm_loop(st, a, [](double v) { return std::sin(v); });
}
void BM_Libm_cos(benchmark::State& st) {
  const auto a = args(0.0, 10.0, 4);
  libm_loop(st, a, [](double v) { return std::cos(v); });
}
void BM_Libm_sincos(benchmark::State& st) {  // the reference's cos t, sin t (GCC fuses them)
  const auto a = args(0.0, 10.0, 9);
  libm_loop(st, a, [](double v) {
    double s = 0.0, c = 0.0;
    sincos(v, &s, &c);
    return s + c;
  });
}
void BM_Libm_hypot(benchmark::State& st) {
  const auto a = args(-3.0, 3.0, 5);
  libm_loop(st, a, [](double v) { return std::hypot(v, 0.5 * v + 0.3); });
}
void BM_Libm_sqrt(benchmark::State& st) {
  const auto a = args(1e-4, 3.0, 6);
  libm_loop(st, a, [](double v) { return std::sqrt(v); });
}
void BM_Libm_exp(benchmark::State& st) {
  const auto a = args(-5.0, 2.0, 7);
  libm_loop(st, a, [](double v) { return std::exp(v); });
}
void BM_Libm_log(benchmark::State& st) {
  const auto a = args(1e-4, 3.0, 8);
  libm_loop(st, a, [](double v) { return std::log(v); });
}
// SIMD lanes (considered for sweeps, not adopted; docs/performance.md): glibc's libmvec pow on 4
// (AVX2) and 8 (AVX-512) lanes, per element, with its largest deviation from scalar pow in ulp.
extern "C" __m256d _ZGVdN4vv_pow(__m256d, __m256d);  // NOLINT: glibc libmvec ABI name
extern "C" __m512d _ZGVeN8vv_pow(__m512d, __m512d);  // NOLINT
double ulp_diff(double a, double b) {
  return std::abs(a - b) / (std::nextafter(std::abs(b), INFINITY) - std::abs(b));
}
__attribute__((target("avx2,fma"))) void BM_Libmvec_pow4(benchmark::State& st) {
  if (!__builtin_cpu_supports("avx2")) {
    st.SkipWithError("no AVX2");
    return;
  }
  const auto a = args(1e-4, 3.0, 1);
  const __m256d e = _mm256_set1_pd(101.0 / 103.0);
  for (auto _ : st) {
    __m256d acc = _mm256_setzero_pd();
    for (std::size_t i = 0; i < kN; i += 4)
      acc = _mm256_add_pd(acc, _ZGVdN4vv_pow(_mm256_loadu_pd(&a[i]), e));
    benchmark::DoNotOptimize(acc);
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < kN; i += 4) {
    alignas(32) double r[4];
    _mm256_store_pd(r, _ZGVdN4vv_pow(_mm256_loadu_pd(&a[i]), e));
    for (std::size_t l = 0; l < 4; ++l)
      worst = std::max(worst, ulp_diff(r[l], std::pow(a[i + l], 101.0 / 103.0)));
  }
  st.counters["max_ulp_vs_scalar"] = worst;
  st.SetItemsProcessed(st.iterations() * static_cast<long>(kN));
}
__attribute__((target("avx512f"))) void BM_Libmvec_pow8(benchmark::State& st) {
  if (!__builtin_cpu_supports("avx512f")) {
    st.SkipWithError("no AVX-512");
    return;
  }
  const auto a = args(1e-4, 3.0, 1);
  const __m512d e = _mm512_set1_pd(101.0 / 103.0);
  for (auto _ : st) {
    __m512d acc = _mm512_setzero_pd();
    for (std::size_t i = 0; i < kN; i += 8)
      acc = _mm512_add_pd(acc, _ZGVeN8vv_pow(_mm512_loadu_pd(&a[i]), e));
    benchmark::DoNotOptimize(acc);
  }
  st.SetItemsProcessed(st.iterations() * static_cast<long>(kN));
}
BENCHMARK(BM_Libmvec_pow4);
BENCHMARK(BM_Libmvec_pow8);
BENCHMARK(BM_Libm_pow);
BENCHMARK(BM_Libm_sin);
BENCHMARK(BM_Libm_sin_large);
BENCHMARK(BM_Libm_cos);
BENCHMARK(BM_Libm_sincos);
BENCHMARK(BM_Libm_hypot);
BENCHMARK(BM_Libm_sqrt);
BENCHMARK(BM_Libm_exp);
BENCHMARK(BM_Libm_log);

}  // namespace

BENCHMARK_MAIN();
