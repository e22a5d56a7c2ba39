// fxsmc's side of `make bench` (bench/compare.py): times one configured simulation in-process
// the way the peers time theirs (start-up excluded), prints the Table 2 metrics for the
// agreement check, and measures sweep throughput as N independent runs over T std::threads.
//
//   fxsmc_timed CONFIG [--set key=value]... [--reps 5] [--engine scalar|simd]
//   fxsmc_timed CONFIG --throughput --threads 2 --runs 200
//
// Prints one JSON object on stdout.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "fxsmc/core/packed_pow.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/study/run.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
/// CPU time of this process (s): robust to other jobs sharing the cores.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The integral indexes (eq. 29-30) of metrics/metric_table.hpp, the ones the peers compute.
nlohmann::json table2(const fxsmc::Metrics& m) {
  nlohmann::json j;
  for (const fxsmc::MetricDef& d : fxsmc::kMetricTable) {
    if (d.kind == fxsmc::MetricKind::kIntegral) j[std::string(d.name)] = d.get(m).value_or(0.0);
  }
  return j;
}

/// `fxsmc::simulate` of cfg's loop with the power policy Pow (core/power_group.hpp): the scalar
/// engine (NativePowers) or the single-run SIMD engine (core/packed_pow.hpp).
template <class Pow>
int timed_with(const fxsmc::RunConfig& cfg, int reps, const std::string& engine) {
  const fxsmc::Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  using Loop = fxsmc::BasicClosedLoop<fxsmc::Manipulator, fxsmc::SinusoidReference, double, Pow>;
  const Loop loop(plant, cfg.reference, cfg.controller);
  const fxsmc::LoopExtras ideal{};  // as fxsmc::simulate: the ideal loop
  std::vector<double> sim_s, sim_cpu_s, metrics_s;
  fxsmc::Metrics m;
  long steps = 0;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    const double c0 = cpu_now();
    fxsmc::BasicContinuousSystem<fxsmc::Manipulator, fxsmc::SinusoidReference, double, Pow> sys(
        loop, cfg.sim.step, ideal);
    const fxsmc::SimResult sim = fxsmc::simulate_system(sys, fxsmc::initial_state(cfg), cfg.sim);
    const auto t1 = Clock::now();
    sim_cpu_s.push_back(cpu_now() - c0);
    m = fxsmc::compute_metrics(sim.log, cfg.sim.step, cfg.metrics);
    const auto t2 = Clock::now();
    sim_s.push_back(seconds(t0, t1));
    metrics_s.push_back(seconds(t1, t2));
    steps = static_cast<long>(sim.log.size()) - 1;
    if (!sim.status.ok()) {
      std::cerr << "fxsmc_timed: " << sim.status.describe() << "\n";
      return 3;
    }
  }
  const nlohmann::json out = {
      {"peer", "fxsmc"}, {"engine", engine},       {"powers", Pow::kName},   {"metrics", table2(m)},
      {"sim_s", sim_s},  {"sim_cpu_s", sim_cpu_s}, {"metrics_s", metrics_s}, {"steps", steps}};
  std::cout << out.dump() << "\n";
  return 0;
}

int timed(const fxsmc::RunConfig& cfg, int reps, const std::string& engine) {
  if (engine == "simd") {
    // The single-run SIMD engine's kernel (src/study/onerun.cpp): at most AVX2, measured faster
    // than AVX-512 (bench_fxsmc's BM_Simulate10sSimd<PackedAvx512> times that one).
    switch (fxsmc::simd_level()) {
      case fxsmc::SimdLevel::kAvx512:
      case fxsmc::SimdLevel::kAvx2:
        return timed_with<fxsmc::PackedPowers<fxsmc::PackedAvx2>>(cfg, reps, engine);
      case fxsmc::SimdLevel::kSse2:
        return timed_with<fxsmc::PackedPowers<fxsmc::PackedSse2>>(cfg, reps, engine);
      case fxsmc::SimdLevel::kScalar:
        break;
    }
  }
  return timed_with<fxsmc::NativePowers>(cfg, reps, engine);
}

int throughput(const fxsmc::RunConfig& cfg, int threads, int runs) {
  const fxsmc::Manipulator plant(cfg.plant, cfg.controller.gains.c[0]);
  const fxsmc::ClosedLoop<fxsmc::Manipulator, fxsmc::SinusoidReference> loop(plant, cfg.reference,
                                                                             cfg.controller);
  std::vector<int> ok(static_cast<std::size_t>(threads), 0);
  const auto t0 = Clock::now();
  const double c0 = cpu_now();
  std::vector<std::thread> pool;
  for (int w = 0; w < threads; ++w) {
    pool.emplace_back([&, w] {
      for (int i = w; i < runs; i += threads) {  // independent runs, initial x1 varied per run
        fxsmc::State x0 = fxsmc::initial_state(cfg);
        x0[fxsmc::kX1] += 1e-3 * i;
        const fxsmc::SimResult sim = fxsmc::simulate(loop, x0, cfg.sim);
        ok[static_cast<std::size_t>(w)] += sim.status.ok() ? 1 : 0;
      }
    });
  }
  for (std::thread& t : pool) t.join();
  const double wall = seconds(t0, Clock::now());
  const double cpu = cpu_now() - c0;  // all threads; runs/cpu is what each core delivers
  int n_ok = 0;
  for (int v : ok) n_ok += v;
  const nlohmann::json out = {{"threads", threads},
                              {"runs", runs},
                              {"runs_ok", n_ok},
                              {"wall_s", wall},
                              {"runs_per_s", runs / wall},
                              {"cpu_s", cpu},
                              {"runs_per_cpu_s", runs / cpu}};
  std::cout << out.dump() << "\n";
  return n_ok == runs ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fxsmc_timed: in-process timing of one configuration (bench/compare.py)"};
  std::string config;
  std::vector<std::string> sets;
  int reps = 5, threads = 1, runs = 100;
  std::string engine = "scalar";
  bool tp = false;
  app.add_option("config", config, "TOML configuration")->required();
  app.add_option("--set", sets, "Override a key (TOML value syntax)");
  app.add_option("--reps", reps, "Repetitions")->check(CLI::PositiveNumber);
  app.add_option("--engine", engine,
                 "scalar (the reference) or simd (the single-run SIMD engine: packed powers)")
      ->check(CLI::IsMember({"scalar", "simd"}));
  app.add_flag("--throughput", tp, "Measure runs/s of N independent runs over T threads");
  app.add_option("--threads", threads, "Threads for --throughput")->check(CLI::PositiveNumber);
  app.add_option("--runs", runs, "Runs for --throughput")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const fxsmc::RunConfig cfg = fxsmc::load_config(config, sets);
    return tp ? throughput(cfg, threads, runs) : timed(cfg, reps, engine);
  } catch (const std::exception& e) {
    std::cerr << "fxsmc_timed: " << e.what() << "\n";
    return 2;
  }
}
