/// @file
/// The batch engine (issue 14): many runs at once, one per SIMD lane, through the one engine
/// (sim/engine.hpp drive() over the lane-templated system of sim/closed_loop.hpp). Runs that
/// share their structure (method, derivative source, plant kind, reference, time grid, ...) fill
/// the lanes of one batch; everything numeric (initial state, gains, plant parameters, sensor,
/// actuator, t_final) may differ per lane. Each lane keeps its own status and metrics: a lane that
/// diverges, fails eq. (8) or reaches its own t_final is masked and the batch goes on.
///
/// The instruction set is chosen at run time: the widest the CPU has (AVX-512F, AVX2 + FMA, or
/// SSE2, which every x86-64 has; two registers per value: 16, 8 or 4 runs a batch), capped by
/// set_simd_cap() or FXSMC_SIMD_CAP. Each level is its own translation unit compiled for that
/// instruction set (src/study/batch_*.cpp); the rest of fxsmc is baseline x86-64
/// (scripts/check_isa.py checks the binary).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fxsmc/control/sampled_controller.hpp"
#include "fxsmc/core/enum_names.hpp"
#include "fxsmc/core/stop.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/metrics/metrics.hpp"
#include "fxsmc/metrics/run_result.hpp"
#include "fxsmc/plant/expression.hpp"
#include "fxsmc/plant/manipulator.hpp"
#include "fxsmc/sim/measurement.hpp"

namespace fxsmc {

/// `--engine`: one run at a time (the scalar engine) or batches of runs (the SIMD engine).
enum class EngineKind { kScalar, kSimd };
FXSMC_ENUM_NAMES(EngineKind, {EngineKind::kScalar, "scalar"}, {EngineKind::kSimd, "simd"});
/// The engine of every sweep, settle and tune API and command unless one is named (--engine).
inline constexpr EngineKind kDefaultEngine = EngineKind::kSimd;

/// The instruction-set levels of the batch engine, narrowest first.
enum class SimdLevel { kScalar, kSse2, kAvx2, kAvx512 };
FXSMC_ENUM_NAMES(SimdLevel, {SimdLevel::kScalar, "scalar"}, {SimdLevel::kSse2, "sse2"},
                 {SimdLevel::kAvx2, "avx2"}, {SimdLevel::kAvx512, "avx512"});

/// The widest level this CPU runs (cpuid), before any cap.
[[nodiscard]] SimdLevel detected_simd_level() noexcept;
/// The level the batch engine uses: min(detected, cap). The cap starts from the environment
/// variable FXSMC_SIMD_CAP (scalar | sse2 | avx2 | avx512; anything else is an error at the first
/// use) and is changed by set_simd_cap (the CLI's --simd-cap, tests).
[[nodiscard]] SimdLevel simd_level();
void set_simd_cap(std::optional<SimdLevel> cap) noexcept;
/// Registers per value of the batch kernel at a level (core/simd.hpp BatchN; K = 2, 4, 8 measured
/// on the paper sweep, docs/vector-math.md): independent chains whose exp/log latencies overlap.
[[nodiscard]] constexpr int simd_registers(SimdLevel l) noexcept {
  switch (l) {
    case SimdLevel::kScalar:
      return 1;
    case SimdLevel::kSse2:  // 4 x 2 lanes: 10 % faster than K = 2, 8 % than K = 8
      return 4;
    case SimdLevel::kAvx2:    // 2 x 4 lanes: K = 4 costs 1.24x, K = 8 2.3x
    case SimdLevel::kAvx512:  // 2 x 8 lanes: K = 4 costs 2.0x, K = 8 4.5x (register spills)
      return 2;
  }
  return 1;
}
/// Runs per batch at a level: the lanes of one batch kernel value, simd_registers(l) registers of
/// 2 (SSE2), 4 (AVX2) or 8 (AVX-512F) doubles; 1 for the scalar engine.
[[nodiscard]] int simd_width(SimdLevel l) noexcept;

/// Why runs a and b cannot share a batch ("" when they can): the first differing structural
/// field, e.g. "controller.method".
[[nodiscard]] std::string batch_mismatch(const RunConfig& a, const RunConfig& b);

/// The summaries of cfgs[i], in order, equal to run_summary(*cfgs[i], keep_spectrum) per run
/// with the scalar engine and within 1e-10 relative with the SIMD engine (tests/test_simd.cpp).
/// Single-joint runs (continuous or sampled mode) of the built-in and expression plants are
/// batched; the others (the two-link arm, URDF robots, C++/Python plants) run one at a time on the
/// scalar engine, also under kSimd. Sampled lanes agree with the scalar engine within the
/// tolerances of tests/test_simd_sampled.cpp (docs/sweeps.md, "Sampled mode in lanes"). A run whose
/// g fails eq. (8) has that status, as with run_summary.
[[nodiscard]] std::vector<RunSummary> run_summaries(const std::vector<const RunConfig*>& cfgs,
                                                    bool keep_spectrum, EngineKind engine,
                                                    const StopSource* stop = nullptr);

/// True when the batch engine runs cfg in lanes (one joint: manipulator or expression plant,
/// continuous or sampled mode).
[[nodiscard]] bool batchable(const RunConfig& cfg) noexcept;

namespace detail {
/// One batch for the per-level kernels (src/study/batch_kernel.hpp): n <= W runs, built by the
/// common code (plants, references, sinks: nothing scalar is compiled for a wider instruction
/// set); lanes n..W-1 repeat run n-1 and are dropped.
struct BatchJob {
  const RunConfig* const* cfgs{nullptr};
  int n{0};
  const Manipulator* manipulators{nullptr};       ///< per run, plant.model = "manipulator"
  const ExpressionPlant* expressions{nullptr};    ///< per run, plant.model = "expression"
  const ExpressionReference* reference{nullptr};  ///< reference.model = "expression" (run 0's)
  const double* x0{nullptr};                      ///< per run, its kNx initial values (eq. 34)
  MetricsSink<1>* metrics{nullptr};               ///< lanes = W
  const StopSource* stop{nullptr};
  SimStatus* status{nullptr};         ///< per run
  std::string* plant_cause{nullptr};  ///< per run: what its lane's copies of the expression plant
                                      ///< recorded
  /// Sampled mode (else nullptr): per run, its controller's configuration (checked) and its
  /// sensor as built (each lane copies its run's: its own noise stream).
  const SampledControllerConfig* sampled{nullptr};
  const Sensor* sensors{nullptr};
};
/// The metric sink's calls, out of line (the kernels call them; they are compiled once).
void sink_add(MetricsSink<1>& m, int lane, const std::array<Signals, 1>& s, bool good);
void sink_end(MetricsSink<1>& m, int lane, const SimStatus& st);
/// A batch of a plant kind without a lane kernel (batchable() keeps them out): logic_error.
[[noreturn]] void no_lane_kernel();
/// job.plant_cause[lane] = plant.first_non_finite over lane's copies (its plant, the lane models
/// of the batch plant and of the controllers), out of line.
void record_plant_cause(const BatchJob& job, int lane, const ExpressionPlant& plant,
                        const ExpressionModel& batch_model, const ExpressionModel& ctrl_model);
void run_batch_sse2(const BatchJob& job);
void run_batch_avx2(const BatchJob& job);
void run_batch_avx512(const BatchJob& job);
}  // namespace detail

}  // namespace fxsmc
