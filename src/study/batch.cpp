#include "fxsmc/study/batch.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <atomic>
#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <type_traits>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/schema.hpp"
#include "fxsmc/sim/sampled.hpp"
#include "fxsmc/study/run.hpp"

namespace fxsmc {

namespace {

// The cap: -1 = not read yet, else the SimdLevel (or kNoCap).
constexpr int kNoCap = 99;
std::atomic<int> g_cap{-1};

int cap_from_env() {
  const char* e = std::getenv("FXSMC_SIMD_CAP");
  if (e == nullptr || *e == '\0') return kNoCap;
  SimdLevel l{};
  if (!parse_enum(std::string_view(e), l)) {
    throw ConfigError({Violation{
        "FXSMC_SIMD_CAP", fmt::format("\"{}\"", e),
        fmt::format("must be one of {}", fmt::join(enum_choices<SimdLevel>(), ", ")), ""}});
  }
  return static_cast<int>(l);
}

}  // namespace

SimdLevel detected_simd_level() noexcept {
#if defined(__x86_64__) || defined(_M_X64)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") != 0) return SimdLevel::kAvx512;
  if (__builtin_cpu_supports("avx2") != 0 && __builtin_cpu_supports("fma") != 0)
    return SimdLevel::kAvx2;
  return SimdLevel::kSse2;  // part of x86-64
#else
  return SimdLevel::kScalar;
#endif
}

SimdLevel simd_level() {
  int cap = g_cap.load(std::memory_order_relaxed);
  if (cap < 0) {
    cap = cap_from_env();
    g_cap.store(cap, std::memory_order_relaxed);
  }
  const SimdLevel d = detected_simd_level();
  return cap == kNoCap ? d : std::min(d, static_cast<SimdLevel>(cap));
}

void set_simd_cap(std::optional<SimdLevel> cap) noexcept {
  g_cap.store(cap ? static_cast<int>(*cap) : kNoCap, std::memory_order_relaxed);
}

int simd_width(SimdLevel l) noexcept {
  switch (l) {
    case SimdLevel::kScalar:
      return 1;
    case SimdLevel::kSse2:
      return 2 * simd_registers(l);
    case SimdLevel::kAvx2:
      return 4 * simd_registers(l);
    case SimdLevel::kAvx512:
      return 8 * simd_registers(l);
  }
  return 1;
}

bool batchable(const RunConfig& cfg) noexcept {
  // The plants the lane kernels are compiled for (batch_kernel.hpp with_plant). No default: a
  // new plant kind does not compile until it is placed here.
  switch (cfg.plant_kind) {
    case PlantKind::kManipulator:
    case PlantKind::kExpression:
      return true;
    case PlantKind::kTwoLink:
    case PlantKind::kUrdf:
      return false;
  }
  return false;
}

std::string batch_mismatch(const RunConfig& a, const RunConfig& b) {
  // The structure a batch shares is what the schema marks structural (io/schema.hpp); every
  // other key (initial state, gains, the plant's parameters and expressions, sensor levels,
  // differentiator, u_max, t_final) is per lane.
  // A run the batch engine does not take: the key that keeps it out.
  for (const RunConfig* c : {&a, &b}) {
    if (!batchable(*c)) return "plant.model";
  }
  for (const ConfigKey& k : config_keys()) {
    if (!k.structural && k.structural_value == nullptr) continue;
    const bool in_a = applies(k, a), in_b = applies(k, b);
    if (!in_a && !in_b) continue;
    if (in_a != in_b) return std::string(k.name);
    const auto shared = [&k](const RunConfig& c) {
      return k.structural_value != nullptr ? k.structural_value(c) : k.get(c);
    };
    if (!(shared(a) == shared(b))) return std::string(k.name);
  }
  // Sampled mode: the lanes share the sample grid (M = Ts / h steps per sample) and, for the
  // levant source, the differentiators' order and discretisation (their lanes hold L only).
  if (a.sim.mode == ControllerMode::kSampled) {
    if (samples_per_period(a.sim) != samples_per_period(b.sim)) return "simulation.sample_time";
    if (a.controller.derivatives == DerivativeSource::kLevant) {
      if (a.extras.levant.order != b.extras.levant.order) return "levant.order";
      if (a.extras.levant.discretisation != b.extras.levant.discretisation)
        return "levant.discretisation";
    }
  }
  return "";
}

namespace detail {
void sink_add(MetricsSink<1>& m, int lane, const std::array<Signals, 1>& s, bool good) {
  m.add(lane, s, good);
}
void sink_end(MetricsSink<1>& m, int lane, const SimStatus& st) { m.end(lane, st); }
void no_lane_kernel() {
  throw std::logic_error("batch engine: a plant kind without a lane kernel");
}
void record_plant_cause(const BatchJob& job, int lane, const ExpressionPlant& plant,
                        const ExpressionModel& batch_model, const ExpressionModel& ctrl_model) {
  job.plant_cause[lane] = plant.first_non_finite({&batch_model, &ctrl_model});
}
}  // namespace detail

namespace {

/// One batch of n <= W runs at `level`: plants, references and sinks built here, the lanes
/// driven by the level's kernel.
void run_one_batch(const std::vector<const RunConfig*>& group, SimdLevel level, bool keep_spectrum,
                   const StopSource* stop, std::vector<RunSummary>& out,
                   const std::vector<std::size_t>& where) {
  const int n = static_cast<int>(group.size());
  const int w = simd_width(level);
  const RunConfig& c0 = *group.front();
  std::vector<Manipulator> manip;
  std::vector<ExpressionPlant> expr;
  std::vector<double> x0;
  const bool sampled = c0.sim.mode == ControllerMode::kSampled;
  std::vector<SampledControllerConfig> scfg;
  std::vector<Sensor> sensors;
  for (const RunConfig* c : group) {
    // Each lane's plant from the one builder (study/system.hpp); batchable() admits only the
    // kinds the lane kernels have.
    visit_plant(
        *c,
        [&](auto&& plant) {
          using P = std::decay_t<decltype(plant)>;
          if constexpr (std::is_same_v<P, ExpressionPlant>) {
            expr.push_back(std::forward<decltype(plant)>(plant));
          } else if constexpr (std::is_same_v<P, Manipulator>) {
            manip.push_back(std::forward<decltype(plant)>(plant));
          } else {
            detail::no_lane_kernel();
          }
        },
        [] { detail::no_lane_kernel(); });
    const State s = initial_state(*c);
    x0.insert(x0.end(), s.data(), s.data() + kNx);
    if (sampled) {
      scfg.push_back(sampled_controller_config(c->controller, ctrl_part(s), c->sim, c->extras));
      check(scfg.back());  // as the scalar run's controller does (ConfigError)
      sensors.emplace_back(c->extras.measurement);
    }
  }
  std::optional<ExpressionReference> ref;
  if (c0.reference_kind == ReferenceKind::kExpression)
    ref = make_expression_reference(c0.expression_reference, c0.sim.t0);
  long longest = 0;
  for (const RunConfig* c : group) longest = std::max(longest, step_count(c->sim));
  const auto reserve = keep_spectrum ? static_cast<std::size_t>(longest + 1) : 0;
  MetricsSink<1> met(w, c0.sim.step, c0.metrics, keep_spectrum, reserve);
  std::vector<SimStatus> status(static_cast<std::size_t>(n));
  std::vector<std::string> cause(static_cast<std::size_t>(n));
  const detail::BatchJob job{group.data(),
                             n,
                             manip.data(),
                             expr.data(),
                             ref ? &*ref : nullptr,
                             x0.data(),
                             &met,
                             stop,
                             status.data(),
                             cause.data(),
                             sampled ? scfg.data() : nullptr,
                             sampled ? sensors.data() : nullptr};
  switch (level) {
    case SimdLevel::kAvx512:
      detail::run_batch_avx512(job);
      break;
    case SimdLevel::kAvx2:
      detail::run_batch_avx2(job);
      break;
    case SimdLevel::kSse2:
    case SimdLevel::kScalar:
      detail::run_batch_sse2(job);
      break;
  }
  for (int i = 0; i < n; ++i) {
    const RunConfig& c = *group[static_cast<std::size_t>(i)];
    SimStatus& st = status[static_cast<std::size_t>(i)];
    name_non_finite_expression(c, cause[static_cast<std::size_t>(i)], st);
    RunSummary s;
    s.status = st;
    s.metrics = met.metrics(i, 0);
    s.joints.push_back(s.metrics);
    out[where[static_cast<std::size_t>(i)]] = std::move(s);
  }
}

}  // namespace

std::vector<RunSummary> run_summaries(const std::vector<const RunConfig*>& cfgs, bool keep_spectrum,
                                      EngineKind engine, const StopSource* stop) {
  std::vector<RunSummary> out(cfgs.size());
  const SimdLevel level = engine == EngineKind::kSimd ? simd_level() : SimdLevel::kScalar;
  const int w = simd_width(level);
  // Groups of compatible runs in run order: a run joins the first open group it fits.
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < cfgs.size(); ++i) {
    if (w == 1 || !batchable(*cfgs[i])) {
      out[i] = run_summary(*cfgs[i], keep_spectrum, stop);
      continue;
    }
    bool placed = false;
    for (auto& g : groups) {
      if (static_cast<int>(g.size()) < w && batch_mismatch(*cfgs[g.front()], *cfgs[i]).empty()) {
        g.push_back(i);
        placed = true;
        break;
      }
    }
    if (!placed) groups.push_back({i});
  }
  for (const auto& g : groups) {
    std::vector<const RunConfig*> group;
    group.reserve(g.size());
    for (const std::size_t i : g) group.push_back(cfgs[i]);
    run_one_batch(group, level, keep_spectrum, stop, out, g);
  }
  return out;
}

}  // namespace fxsmc
