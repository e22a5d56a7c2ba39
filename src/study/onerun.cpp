// The single-run SIMD engine (issue 31 item 5): one run whose laws take the powers of each group
// of independent bases in SIMD lanes (core/packed_pow.hpp), through the same system builder,
// engine loop and sinks as the scalar engine (study/run.hpp run_plant_with). The vector kernel
// is chosen once per run from the widest instruction set the CPU has (the batch engine's
// simd_level(), capped by FXSMC_SIMD_CAP / set_simd_cap); a build without x86 SIMD (WebAssembly,
// other CPUs) runs the scalar engine and says so (onerun_engine_note).
#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "fxsmc/core/packed_pow.hpp"
#include "fxsmc/study/run.hpp"

namespace fxsmc {

namespace {

#if (defined(__x86_64__) || defined(_M_X64)) && !defined(FXSMC_WASM)
constexpr bool kHasKernels = true;
#else
constexpr bool kHasKernels = false;
#endif

/// The level the packed powers use: simd_level() (SSE2 at least on x86-64) but at most AVX2,
/// whose two registers of 4 ran a 10 s paper run faster than one AVX-512 register of 8 (11.3 vs
/// 12.4 ms CPU, docs/performance.md; PackedAvx512 stays for bench/bench_fxsmc.cpp to measure it
/// again with another vector exp/log); kScalar without kernels.
SimdLevel onerun_level() {
#if (defined(__x86_64__) || defined(_M_X64)) && !defined(FXSMC_WASM)
  return std::min(simd_level(), SimdLevel::kAvx2);
#else
  return SimdLevel::kScalar;
#endif
}

template <class P>
RunOutcome simd_run(const P& plant, const RunConfig& cfg, const RunRequest& req,
                    const StopSource* stop) {
#if (defined(__x86_64__) || defined(_M_X64)) && !defined(FXSMC_WASM)
  switch (onerun_level()) {
    case SimdLevel::kAvx512:  // the AVX2 kernel: measured faster (docs/performance.md)
    case SimdLevel::kAvx2:
      return run_plant_with<PackedPowers<PackedAvx2>>(plant, cfg, req, stop);
    case SimdLevel::kSse2:
      return run_plant_with<PackedPowers<PackedSse2>>(plant, cfg, req, stop);
    case SimdLevel::kScalar:  // FXSMC_SIMD_CAP = scalar
      break;
  }
#endif
  return run_plant_with<NativePowers>(plant, cfg, req, stop);
}

}  // namespace

RunOutcome run_plant_simd(const Manipulator& plant, const RunConfig& cfg, const RunRequest& req,
                          const StopSource* stop) {
  return simd_run(plant, cfg, req, stop);
}

RunOutcome run_plant_simd(const ExpressionPlant& plant, const RunConfig& cfg, const RunRequest& req,
                          const StopSource* stop) {
  return simd_run(plant, cfg, req, stop);
}

std::string onerun_mismatch(const RunConfig& cfg) {
  if (is_multi_joint(cfg)) {
    return fmt::format(
        "the single-run SIMD engine covers one joint; plant.model = \"{}\" has {} joints",
        to_string(cfg.plant_kind), joint_count(cfg));
  }
  if (cfg.sim.mode != ControllerMode::kContinuous) {
    return fmt::format(
        "the single-run SIMD engine covers simulation.controller_mode = \"continuous\"; this "
        "configuration has \"{}\"",
        to_string(cfg.sim.mode));
  }
  return "";
}

std::string onerun_engine_note(EngineKind engine) {
  if (engine == EngineKind::kScalar) return "scalar";
  const SimdLevel l = onerun_level();
  if (l == SimdLevel::kScalar) {
    return kHasKernels ? "scalar (simd capped at scalar: FXSMC_SIMD_CAP)"
                       : "scalar (simd: no SIMD instructions in this build)";
  }
  return fmt::format("simd ({})", to_string(l));
}

}  // namespace fxsmc
