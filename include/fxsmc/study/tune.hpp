/// @file
/// `fxsmc tune` (issue 15): multi-objective gain tuning with pagmo2. A spec (TOML) names a base
/// run configuration, the parameters to tune (configuration keys, e.g. `gains.a[0]`, within
/// bounds, optionally log-scaled or tied to another parameter), scenarios (overrides of the base
/// that every candidate runs once each), objectives (metrics of metrics.json by dotted path, mean
/// or max over the scenarios, minimised) and constraints (bounds that must hold in every
/// scenario). Every candidate is a set of `key=value` overrides validated exactly like a normal
/// run (io/config.hpp) and run through the batch engine (study/batch.hpp run_summaries).
///
/// Constraints: pagmo's algorithms reject constrained problems, so the optimiser sees a
/// violation-penalised objective (docs/tuning.md): a feasible candidate keeps its objectives f;
/// an infeasible one gets every objective kPenaltyBase * (1 + v), v its normalised violation
/// (capped at kViolationCap). Feasible objectives must be finite with |f| < kPenaltyBase, so every
/// infeasible point is dominated by every feasible one, and of two infeasible points the one with
/// less violation dominates. The outputs always carry the true objectives.
///
/// Knee point: the point of the feasible front nearest (Euclidean) to the ideal point after each
/// objective is normalised to [0, 1] over the front (a constant objective counts 0); the first such
/// point in pareto.csv order on a tie. With one objective it is the best point.
#pragma once

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fxsmc/core/stop.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/study/batch.hpp"

namespace fxsmc {

/// One tuned parameter: a configuration key in [low, high] (searched in log space when log), or
/// tied to another parameter (then it takes that parameter's value and is no decision variable).
struct TuneParam {
  std::string key;  ///< as the spec writes it, e.g. "gains.a[0]"
  double low{0.0}, high{0.0};
  bool log{false};
  std::string tie;  ///< non-empty: the key of the parameter it copies
};

enum class TuneAggregate { kMean, kMax };

/// An objective: a metric of metrics.json (dotted path), aggregated over the scenarios.
struct TuneObjective {
  std::string metric;  ///< as written, e.g. "IAE_e1", "chattering.u.tv_per_s" or "IAE_e1_2"
  const MetricDef* def{nullptr};
  TuneAggregate agg{TuneAggregate::kMean};
  /// Multi-joint base (two-link, URDF): the 0-based joint of "<metric>_<j>" (j from 1, as the
  /// sweep's columns), or -1 for the plain name: the worst joint (max over the joints).
  int joint{-1};
};

/// One bound of a constraint: metric <= bound (upper) or metric >= bound, in every scenario. Its
/// value is the worst over the scenarios (max for an upper bound, min for a lower bound); a
/// convergence time that never came counts +inf.
struct TuneConstraint {
  std::string metric;
  std::string column;  ///< the metric, or "metric:max" / "metric:min" when it has both bounds
  const MetricDef* def{nullptr};
  bool upper{true};
  double bound{0.0};
  /// As TuneObjective::joint; the plain name on a multi-joint base bounds every joint (max over
  /// the joints for an upper bound, min for a lower one).
  int joint{-1};
};

/// The algorithms tune accepts: pagmo2's nsga2 and moead (two objectives or more), cmaes, pso
/// (pagmo's pso_gen) and sade (one objective); and two baselines of the same budget, population x
/// (generations + 1) points, any number of objectives: random (pagmo's uniform initialisation) and
/// lhs (a Latin hypercube over the whole budget), evaluated `population` points per generation.
inline constexpr std::array<std::string_view, 7> kTuneAlgorithms = {
    "nsga2", "moead", "cmaes", "pso", "sade", "random", "lhs"};

struct TuneSpec {
  std::string source;     ///< the spec file
  std::string base_path;  ///< resolved (relative to the spec); empty: no run configuration
  std::string base_text;
  /// base_text parsed once when the spec is read; every candidate's scenarios read copies of it
  /// (issue 31, "parse once"). nullptr: parse base_text (a spec built without it).
  std::shared_ptr<const ParsedConfig> base_parsed;
  /// The run configuration of `overrides` on the base.
  [[nodiscard]] RunConfig base_with(const std::vector<std::string>& overrides = {}) const {
    return base_parsed ? base_parsed->with(overrides)
                       : parse_config(base_text, base_path, overrides);
  }
  std::uint64_t seed{0};
  std::string algorithm{"nsga2"};
  long population{0};
  long generations{0};
  std::vector<TuneParam> params;                    ///< in spec order
  std::vector<std::vector<std::string>> scenarios;  ///< overrides per scenario (>= 1)
  std::vector<TuneObjective> objectives;
  std::vector<TuneConstraint> constraints;
  bool keep_spectrum{false};  ///< an hf_share metric is used
  std::string hash;           ///< FNV-1a 64 of the spec and base texts (hex)
  std::string echo;           ///< the spec text (tune.json)

  /// Indexes into params of the decision variables (the untied parameters).
  [[nodiscard]] std::vector<std::size_t> free_params() const;
  /// The constraint column names, in order.
  [[nodiscard]] std::vector<std::string> constraint_columns() const;
};

/// Reads and validates a spec; throws ConfigError listing every problem. The base path is
/// relative to the spec; every parameter and scenario key is probed against the base configuration.
[[nodiscard]] TuneSpec load_tune_spec(const std::string& path);
[[nodiscard]] TuneSpec parse_tune_spec(const std::string& text, const std::string& name,
                                       const std::string& dir);

/// The metric of metrics.json at a dotted path ("IAE_e1", "convergence.e1",
/// "chattering.u.tv_per_s"), from metrics/metric_table.hpp; nullptr when there is none.
[[nodiscard]] const MetricDef* find_json_metric(std::string_view dotted);

/// The override values of every parameter (tied ones included), in spec order, for a decision
/// vector in the optimiser's space (log parameters as natural logarithms).
[[nodiscard]] std::vector<double> param_values(const TuneSpec& spec, const std::vector<double>& x);

/// `key=value` overrides of the parameters for the values of param_values().
[[nodiscard]] std::vector<std::string> param_overrides(const TuneSpec& spec,
                                                       const std::vector<double>& values);

/// What one candidate gave: its true objectives and constraint values (NaN where a run gave
/// none), and whether it is feasible.
struct TuneEval {
  std::vector<double> f;
  std::vector<double> c;
  bool feasible{false};
  double violation{0.0};  ///< normalised, >= 0; kViolationCap for invalid / diverged candidates
  std::string
      status;  ///< "ok", "infeasible: ...", "invalid: ...", "diverged: ...", "g-failure: ..."
};

inline constexpr double kPenaltyBase = 1e30;
inline constexpr double kViolationCap = 1e6;

/// The penalised objectives the optimiser sees (see the file comment).
[[nodiscard]] std::vector<double> penalised(const TuneEval& e, std::size_t nobj);

/// Evaluates batches of candidates: decision vectors (in the optimiser's space) -> evaluations, in
/// order. Must be deterministic (the same vector always gives the same evaluation).
class TuneEvaluator {
 public:
  TuneEvaluator() = default;
  TuneEvaluator(const TuneEvaluator&) = delete;
  TuneEvaluator& operator=(const TuneEvaluator&) = delete;
  TuneEvaluator(TuneEvaluator&&) = delete;
  TuneEvaluator& operator=(TuneEvaluator&&) = delete;
  virtual ~TuneEvaluator() = default;
  [[nodiscard]] virtual std::vector<TuneEval> evaluate(
      const std::vector<std::vector<double>>& xs) = 0;
  /// The stop request evaluate() honours within a batch (throwing TuneStopped after the chunk of
  /// runs under way); nullptr: none. run_tune() sets it once the initial population is in.
  virtual void watch(const StopSource* stop) { (void)stop; }
};

/// Thrown by evaluate() when a stop request ended a batch early: its evaluations are incomplete.
struct TuneStopped : std::exception {
  [[nodiscard]] const char* what() const noexcept override { return "tune stopped in a batch"; }
};

/// The evaluator of a spec: candidates x scenarios run through run_summaries() in chunks shared
/// by `threads` threads. Under mpirun (study/sweep.hpp mpi_active()) every rank evaluates its
/// share of the candidates and receives the others'; evaluate() is then collective (every rank
/// calls it with the same candidates). The results depend neither on the thread count nor on the
/// number of ranks.
class SpecEvaluator final : public TuneEvaluator {
 public:
  SpecEvaluator(const TuneSpec& spec, EngineKind engine, int threads);
  [[nodiscard]] std::vector<TuneEval> evaluate(const std::vector<std::vector<double>>& xs) override;
  /// One process: the stop is checked before each chunk of runs (kChunk, two 8-lane batches);
  /// under mpirun, collectively at the start of each batch (every rank stops at the same one).
  void watch(const StopSource* stop) override { stop_ = stop; }
  /// Called after each chunk of runs of one process (tests: a stop request in mid-batch).
  std::function<void()> after_chunk;

 private:
  [[nodiscard]] std::vector<TuneEval> evaluate_here(const std::vector<std::vector<double>>& xs,
                                                    bool check_stop);
  const TuneSpec& spec_;
  EngineKind engine_;
  int threads_;
  const StopSource* stop_{nullptr};
};

struct TuneOptions {
  std::string out;
  int threads{1};
  bool resume{false};
  bool force{false};
  EngineKind engine{kDefaultEngine};
  /// Stop (as if interrupted) after this many generations of this call; 0: no limit (tests).
  long stop_after{0};
  /// cmaes, sade: each generation's points evaluated ahead in one batch (a dry run of the
  /// generation finds them; TuneUdp in src/study/tune_pagmo_module.cpp); false: one at a time as
  /// pagmo asks (the same results, tests compare the two). moead always asks one at a time.
  bool speculate{true};
  /// Called after each generation: (generation done, generations, front size, seconds).
  std::function<void(long, long, std::size_t, double)> progress;
};

struct TuneSummary {
  long generations_done{0};
  long evaluations{0};
  /// diverged: a scenario stopped early (diverged or g-failure, eq. 8)
  long feasible{0}, infeasible{0}, invalid{0}, diverged{0};
  std::size_t front{0};
  bool interrupted{false};
  bool complete{false};
  bool resumed{false};
  bool writer{true};  ///< false on MPI ranks other than 0 (they write and print nothing)
  int ranks{1};       ///< MPI ranks the evaluations were shared by (1 without mpirun)
  double seconds{0.0};
  /// Speculation (TuneOptions::speculate): points evaluated ahead, and of the points the
  /// algorithm then asked for, those found among them (hits) and those evaluated one at a time
  /// (misses). All zero for nsga2, pso and the baselines (they evaluate whole batches anyway) and
  /// for moead (one at a time).
  long speculated{0}, hits{0}, misses{0};
  std::vector<std::string> written;  ///< paths of the files written (complete runs)
};

/// Runs the optimiser into opts.out: a checkpoint (checkpoint.json) after every generation; when
/// complete, pareto.csv, history.csv, tune.json and best/*.toml (best/ only when the spec has a
/// base configuration). Throws ConfigError for an output folder it must not write into (not
/// empty and not a tune without --force; a tune of another spec on --resume).
[[nodiscard]] TuneSummary run_tune(const TuneSpec& spec, TuneEvaluator& eval,
                                   const TuneOptions& opts, const StopSource* stop = nullptr);

namespace detail {
/// "" when pagmo's `algorithm` accepts a population of `size` on a problem of `dim` variables and
/// `nobj` objectives, else pagmo's own message (a dry run on a constant problem).
[[nodiscard]] std::string pagmo_population_problem(const std::string& algorithm, std::size_t dim,
                                                   std::size_t nobj, long size);
}  // namespace detail

}  // namespace fxsmc
