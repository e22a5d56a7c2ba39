/// @file
/// The batch kernel, compiled once per instruction set (batch_sse2.cpp, batch_avx2.cpp,
/// batch_avx512.cpp define FXSMC_BATCH_ARCH and the kernel's name, then include this file). It
/// builds the lane-templated continuous or sampled system of the job's runs and drives it through
/// the one engine. Everything it needs from the scalar side (plants, references, sinks) is built
/// and called out of line by the common code (batch.cpp), and the kernel is flattened, so that no
/// scalar function is emitted here with wider instructions (scripts/check_isa.py).
#include <array>
#include <cstddef>
#include <type_traits>

#include "fxsmc/core/simd.hpp"
#include "fxsmc/plant/lane_plants.hpp"
#include "fxsmc/sim/closed_loop.hpp"
#include "fxsmc/sim/engine.hpp"
#include "fxsmc/sim/sampled.hpp"
#include "fxsmc/study/batch.hpp"

namespace fxsmc::detail {
namespace {

// K registers per value, K = simd_registers(level) (study/batch.hpp: measured per level,
// docs/vector-math.md): their exp/log chains overlap.
using Batch = xsimd::batch<double, FXSMC_BATCH_ARCH>;
constexpr SimdLevel kLevel = Batch::size == 2   ? SimdLevel::kSse2
                             : Batch::size == 4 ? SimdLevel::kAvx2
                                                : SimdLevel::kAvx512;
using V = BatchN<Batch, simd_registers(kLevel)>;
using L = Lanes<V>;
constexpr int kW = L::kWidth;

/// Forwards the engine's sink calls to the common code.
struct ForwardSink {
  MetricsSink<1>* m;
  void add(int lane, const std::array<Signals, 1>& s, bool good) { sink_add(*m, lane, s, good); }
  void end(int lane, const SimStatus& st) { sink_end(*m, lane, st); }
};

/// The system with each lane's own number of steps (its t_final). Its per-step calls are
/// flattened: everything they reach is inlined here, so no scalar function is emitted from this
/// file with wider instructions, and the hot path has no calls.
template <class S>
struct LaneSteps : S {
  using S::S;
  using typename S::Evaluation;
  using typename S::StateVec;
  std::array<long, static_cast<std::size_t>(kW)> steps{};
  [[nodiscard]] std::array<long, static_cast<std::size_t>(kW)> lane_steps() const noexcept {
    return steps;
  }
  __attribute__((flatten)) void sample(long k, double t, const StateVec& x) { S::sample(k, t, x); }
  [[nodiscard]] __attribute__((flatten)) Evaluation evaluate(double t,
                                                             const StateVec& x) const noexcept {
    return S::evaluate(t, x);
  }
  [[nodiscard]] __attribute__((flatten)) StateVec rate(double t, const StateVec& x) const noexcept {
    return S::rate(t, x);
  }
};

/// Drives the system of the job's lanes from x0 and records each run's status (and, for the
/// expression plant, what its copies recorded). One body for both modes.
template <class Sys, class X>
void drive_lanes(const BatchJob& job, Sys& sys, const X& x0) {
  const auto lane = [&](int w) -> int { return w < job.n ? w : job.n - 1; };
  const RunConfig& c0 = *job.cfgs[0];
  for (int w = 0; w < kW; ++w)
    sys.steps[static_cast<std::size_t>(w)] = step_count(job.cfgs[lane(w)]->sim);
  ForwardSink sink{job.metrics};
  const auto st = drive(sys, x0, c0.sim, job.stop, sink);
  for (int w = 0; w < job.n; ++w) job.status[w] = st[static_cast<std::size_t>(w)];
}

/// Lane w's copies of the expression plant: its plant, its model in the batch plant and in the
/// controllers (each copy keeps its own fault record).
template <class P, class Sys>
void record_causes(const BatchJob& job, const P& plant, const Sys& sys) {
  if constexpr (std::is_same_v<P, LanePlants<ExpressionPlant, V>>) {
    for (int w = 0; w < job.n; ++w) {
      if (job.status[w].reason != SimStatus::Reason::kNonFinite) continue;
      record_plant_cause(job, w, plant.lane(w), plant.model().lane(w),
                         sys.controller_model().lane(w));
    }
  }
}

/// The sampled-data system (sim/sampled.hpp) with the controller's model at hand.
template <class P, class Ref>
struct SampledLanes : LaneSteps<BasicSampledSystem<P, Ref, V>> {
  using LaneSteps<BasicSampledSystem<P, Ref, V>>::LaneSteps;
  [[nodiscard]] const auto& controller_model() const noexcept { return this->controller().model(); }
};
/// The continuous system (sim/closed_loop.hpp) with the controller's model at hand.
template <class P, class Ref>
struct ContinuousLanes : LaneSteps<BasicContinuousSystem<P, Ref, V>> {
  using LaneSteps<BasicContinuousSystem<P, Ref, V>>::LaneSteps;
  [[nodiscard]] const auto& controller_model() const noexcept {
    return this->loop().controller().model();
  }
};

template <class P, class Ref>
void drive_job(const BatchJob& job, const P& plant, const Ref& ref) {
  const auto lane = [&](int w) -> int { return w < job.n ? w : job.n - 1; };
  const auto cfg = [&](int w) -> const RunConfig& { return *job.cfgs[lane(w)]; };
  const RunConfig& c0 = cfg(0);
  const auto x0_of = [&](int i) {
    return L::make([&](int w) { return job.x0[lane(w) * kNx + i]; });
  };
  if (c0.sim.mode == ControllerMode::kSampled) {
    SampledLanes<P, Ref> sys(
        plant, ref, [&](int w) -> const SampledControllerConfig& { return job.sampled[lane(w)]; },
        [&](int w) -> const Sensor& { return job.sensors[lane(w)]; },
        [&](int w) { return cfg(w).extras.actuator.u_max; }, samples_per_period(c0.sim));
    LaneVec<V, 2> x0;
    x0[0] = x0_of(kX1);
    x0[1] = x0_of(kX2);
    drive_lanes(job, sys, x0);
    record_causes(job, sys.plant(), sys);
    return;
  }
  using Loop = BasicClosedLoop<P, Ref, V>;
  ContinuousLanes<P, Ref> sys(
      Loop(plant, ref, [&](int w) -> const ControllerConfig& { return cfg(w).controller; }),
      c0.sim.step, [&](int w) -> const LoopExtras& { return cfg(w).extras; });
  BasicState<V> x0;
  for (int i = 0; i < kNx; ++i) x0[i] = x0_of(i);
  drive_lanes(job, sys, x0);
  record_causes(job, sys.loop().plant(), sys);
}

template <class Ref>
void with_plant(const BatchJob& job, const Ref& ref) {
  const auto lane = [&](int w) -> int { return w < job.n ? w : job.n - 1; };
  // The lane plants; batch.cpp batchable() admits these kinds only (no default: a new kind must
  // be placed in both).
  switch (job.cfgs[0]->plant_kind) {
    case PlantKind::kExpression: {
      const LanePlants<ExpressionPlant, V> plant(
          [&](int w) -> const ExpressionPlant& { return job.expressions[lane(w)]; });
      drive_job(job, plant, ref);
      return;
    }
    case PlantKind::kManipulator: {
      const BasicManipulator<V> plant(
          [&](int w) -> const Manipulator& { return job.manipulators[lane(w)]; });
      drive_job(job, plant, ref);
      return;
    }
    case PlantKind::kTwoLink:
    case PlantKind::kUrdf:
      break;
  }
  no_lane_kernel();
}

}  // namespace

void FXSMC_BATCH_KERNEL(const BatchJob& job) {
  if (job.reference != nullptr) {
    with_plant(job, *job.reference);
  } else {
    with_plant(job, job.cfgs[0]->reference);
  }
}

}  // namespace fxsmc::detail
