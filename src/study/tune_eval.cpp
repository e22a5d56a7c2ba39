// `fxsmc tune` evaluation (study/tune.hpp): candidates x scenarios through the batch engine.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>

#include "../io/number_text.hpp"
#include "comm.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/study/sweep.hpp"
#include "fxsmc/study/tune.hpp"

namespace fxsmc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr long kChunk = 16;  // runs per task: two 8-lane batches (as the sweep)

using detail::float_text;

/// The metric of one run; a convergence time that never came is +inf.
double metric_value(const MetricDef& d, const Metrics& m) {
  const std::optional<double> v = d.get(m);
  return v ? *v : kInf;
}

/// The metric of one run of a multi-joint plant or not: joint j's (j >= 0), else the single
/// joint's, else the worst joint's (the largest, or with `largest` false the smallest).
double metric_value(const MetricDef& d, const RunSummary& s, int joint, bool largest) {
  if (joint >= 0) return metric_value(d, s.joints.at(static_cast<std::size_t>(joint)));
  if (s.joints.size() <= 1) return metric_value(d, s.metrics);
  double w = largest ? -kInf : kInf;
  for (const Metrics& m : s.joints) {
    const double x = metric_value(d, m);
    w = largest ? std::max(w, x) : std::min(w, x);
  }
  return w;
}

// One rank's evaluations as bytes (doubles bit for bit), for the gather across MPI ranks.
template <class T>
void put(std::string& b, const T& v) {
  b.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
T take(const std::string& b, std::size_t& at) {
  T v{};
  std::memcpy(&v, b.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

std::string pack(const std::vector<TuneEval>& es) {
  std::string b;
  put(b, es.size());
  for (const TuneEval& e : es) {
    put(b, e.f.size());
    for (const double x : e.f) put(b, x);
    put(b, e.c.size());
    for (const double x : e.c) put(b, x);
    put(b, static_cast<char>(e.feasible ? 1 : 0));
    put(b, e.violation);
    put(b, e.status.size());
    b += e.status;
  }
  return b;
}

void unpack(const std::string& b, std::vector<TuneEval>& out) {
  std::size_t at = 0;
  const auto n = take<std::size_t>(b, at);
  for (std::size_t i = 0; i < n; ++i) {
    TuneEval e;
    e.f.resize(take<std::size_t>(b, at));
    for (double& x : e.f) x = take<double>(b, at);
    e.c.resize(take<std::size_t>(b, at));
    for (double& x : e.c) x = take<double>(b, at);
    e.feasible = take<char>(b, at) != 0;
    e.violation = take<double>(b, at);
    const auto len = take<std::size_t>(b, at);
    e.status = b.substr(at, len);
    at += len;
    out.push_back(std::move(e));
  }
}

}  // namespace

std::vector<double> param_values(const TuneSpec& spec, const std::vector<double>& x) {
  std::vector<double> out(spec.params.size(), 0.0);
  const std::vector<std::size_t> free = spec.free_params();
  for (std::size_t k = 0; k < free.size() && k < x.size(); ++k) {
    const TuneParam& p = spec.params[free[k]];
    double val = p.log ? std::exp(x[k]) : x[k];
    val = std::clamp(val, p.low, p.high);  // exp(log(high)) may round above high
    out[free[k]] = val;
  }
  for (std::size_t i = 0; i < spec.params.size(); ++i) {
    if (spec.params[i].tie.empty()) continue;
    for (std::size_t j = 0; j < spec.params.size(); ++j) {
      if (spec.params[j].key == spec.params[i].tie) out[i] = out[j];
    }
  }
  return out;
}

std::vector<std::string> param_overrides(const TuneSpec& spec, const std::vector<double>& values) {
  std::vector<std::string> o;
  for (std::size_t i = 0; i < spec.params.size() && i < values.size(); ++i)
    o.push_back(spec.params[i].key + "=" + float_text(values[i]));
  return o;
}

std::vector<double> penalised(const TuneEval& e, std::size_t nobj) {
  if (e.feasible) return e.f;
  const double v = std::min(std::max(e.violation, 0.0), kViolationCap);
  std::vector<double> f(nobj, kPenaltyBase * (1.0 + v));
  return f;
}

SpecEvaluator::SpecEvaluator(const TuneSpec& spec, EngineKind engine, int threads)
    : spec_(spec), engine_(engine), threads_(std::max(1, threads)) {}

std::vector<TuneEval> SpecEvaluator::evaluate(const std::vector<std::vector<double>>& xs) {
  const detail::Comm comm = detail::world();
  if (comm.size <= 1) return evaluate_here(xs, true);
  if (stop_ != nullptr && comm.any(stop_requested(stop_))) throw TuneStopped();
  // Under mpirun: rank r evaluates the r-th contiguous share of the candidates; every rank gets
  // every evaluation, in order, so every rank's optimiser takes the same next step. A candidate's
  // evaluation does not depend on its neighbours (batch lanes are independent), so the results
  // equal one process's for any number of ranks (tests/mpi_tune.sh).
  const std::size_t n = xs.size(), r = static_cast<std::size_t>(comm.rank),
                    size = static_cast<std::size_t>(comm.size);
  const std::vector<std::vector<double>> mine(
      xs.begin() + static_cast<std::ptrdiff_t>(n * r / size),
      xs.begin() + static_cast<std::ptrdiff_t>(n * (r + 1) / size));
  std::vector<TuneEval> out;
  out.reserve(n);
  for (const std::string& b : comm.gather(pack(evaluate_here(mine, false)), true)) unpack(b, out);
  return out;
}

std::vector<TuneEval> SpecEvaluator::evaluate_here(const std::vector<std::vector<double>>& xs,
                                                   bool check_stop) {
  const std::size_t ns = spec_.scenarios.size();
  const std::size_t n = xs.size();
  std::vector<TuneEval> out(n);
  const StopSource* stop = check_stop ? stop_ : nullptr;
  // Every (candidate, scenario) configuration, parsed on the threads (parsing and validating costs
  // about as much as a short run); an invalid one makes its candidate invalid.
  std::vector<RunConfig> cfgs(n * ns);
  std::vector<std::string> invalid(n * ns);
  parallel_for(static_cast<long>(n * ns), threads_, [&](long k) {
    const auto i = static_cast<std::size_t>(k) / ns, s = static_cast<std::size_t>(k) % ns;
    std::vector<std::string> o = spec_.scenarios[s];
    const std::vector<std::string> po = param_overrides(spec_, param_values(spec_, xs[i]));
    o.insert(o.end(), po.begin(), po.end());
    try {
      cfgs[static_cast<std::size_t>(k)] = spec_.base_with(o);
    } catch (const ConfigError& e) {
      std::string msg;
      for (const Violation& x : e.violations()) {
        Violation y = x;
        y.where.clear();
        msg += (msg.empty() ? "" : "; ") + y.message();
      }
      invalid[static_cast<std::size_t>(k)] = fmt::format("invalid: scenario {}: {}", s + 1, msg);
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t s = 0; s < ns && out[i].status.empty(); ++s)
      out[i].status = invalid[i * ns + s];
  }
  std::vector<const RunConfig*> run;
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < n; ++i) {
    if (!out[i].status.empty()) continue;
    for (std::size_t s = 0; s < ns; ++s) {
      run.push_back(&cfgs[i * ns + s]);
      at.push_back(i * ns + s);
    }
  }
  std::vector<RunSummary> sums(run.size());
  const long chunks = (static_cast<long>(run.size()) + kChunk - 1) / kChunk;
  std::atomic<bool> stopped{false};
  parallel_for(chunks, threads_, [&](long c) {
    // a stop request: the chunks under way finish, no other starts (the batch is incomplete)
    if (stop_requested(stop)) {
      stopped.store(true);
      return;
    }
    const auto from = static_cast<std::size_t>(c * kChunk);
    const std::size_t to = std::min(run.size(), from + static_cast<std::size_t>(kChunk));
    const std::vector<const RunConfig*> part(run.begin() + static_cast<std::ptrdiff_t>(from),
                                             run.begin() + static_cast<std::ptrdiff_t>(to));
    std::vector<RunSummary> r = run_summaries(part, spec_.keep_spectrum, engine_);
    for (std::size_t k = 0; k < r.size(); ++k) sums[from + k] = std::move(r[k]);
    if (after_chunk) after_chunk();
  });
  if (stopped.load()) throw TuneStopped();
  std::vector<const RunSummary*> by_run(n * ns, nullptr);
  for (std::size_t k = 0; k < at.size(); ++k) by_run[at[k]] = &sums[k];
  for (std::size_t i = 0; i < n; ++i) {
    TuneEval& e = out[i];
    e.f.assign(spec_.objectives.size(), std::numeric_limits<double>::quiet_NaN());
    e.c.assign(spec_.constraints.size(), std::numeric_limits<double>::quiet_NaN());
    if (!e.status.empty()) {
      e.violation = kViolationCap;
      continue;
    }
    for (std::size_t s = 0; s < ns && e.status.empty(); ++s) {
      const SimStatus& st = by_run[i * ns + s]->status;
      if (!st.ok()) {
        // "diverged" or "g-failure" (eq. 8): the scenario's run stopped early (SimStatus::word)
        e.status = fmt::format("{}: scenario {}: {}", st.word(), s + 1, st.describe());
      }
    }
    if (!e.status.empty()) {
      e.violation = kViolationCap;
      continue;
    }
    for (std::size_t k = 0; k < spec_.objectives.size(); ++k) {
      const TuneObjective& ob = spec_.objectives[k];
      double acc = ob.agg == TuneAggregate::kMax ? -kInf : 0.0;
      for (std::size_t s = 0; s < ns; ++s) {
        const double x = metric_value(*ob.def, *by_run[i * ns + s], ob.joint, true);
        acc = ob.agg == TuneAggregate::kMax ? std::max(acc, x) : acc + x;
      }
      e.f[k] = ob.agg == TuneAggregate::kMax ? acc : acc / static_cast<double>(ns);
    }
    std::string why;
    for (std::size_t k = 0; k < spec_.constraints.size(); ++k) {
      const TuneConstraint& c = spec_.constraints[k];
      double worst = c.upper ? -kInf : kInf;
      for (std::size_t s = 0; s < ns; ++s) {
        const double x = metric_value(*c.def, *by_run[i * ns + s], c.joint, c.upper);
        worst = c.upper ? std::max(worst, x) : std::min(worst, x);
      }
      e.c[k] = worst;
      const double over = c.upper ? worst - c.bound : c.bound - worst;
      if (over > 0.0 || std::isnan(over)) {
        // normalised by the bound's size: violations of different metrics add up comparably
        const double v =
            std::isfinite(over) ? over / std::max(std::abs(c.bound), 1e-12) : kViolationCap;
        e.violation = std::min(kViolationCap, e.violation + v);
        if (why.empty())
          why = fmt::format("{} = {} {} {}", c.column, worst, c.upper ? ">" : "<", c.bound);
      }
    }
    for (std::size_t k = 0; k < e.f.size() && why.empty(); ++k) {
      if (!std::isfinite(e.f[k]) || std::abs(e.f[k]) >= kPenaltyBase) {
        why = fmt::format("{} = {} is not a finite objective", spec_.objectives[k].metric, e.f[k]);
        e.violation = kViolationCap;
      }
    }
    e.feasible = why.empty();
    e.status = e.feasible ? "ok" : "infeasible: " + why;
  }
  return out;
}

}  // namespace fxsmc
