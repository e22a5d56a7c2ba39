/// @file
/// Sweeps: many runs of one (or a few) base configurations, each run set by `--set`-style
/// overrides so that it is validated exactly like a normal run (io/config.hpp). A spec (TOML)
/// names the base configuration(s), fixed overrides, a grid (Cartesian product of lists or
/// ranges of any configuration key) and random keys (uniform within bounds, drawn from
/// (seed, draw index) by a counter-based generator, never std::random_device). Run i is a pure
/// function of (spec, i): results do not depend on the thread count or the MPI rank layout.
///
/// Output folder: results.csv (header + one row per run, in run-index order, written atomically
/// when the sweep completes), results.partial.csv (finished rows appended in whole lines while
/// running; what --resume reads) and sweep.json (the spec hash, run count, columns, complete?).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fxsmc/core/stop.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/study/batch.hpp"

namespace fxsmc {

/// splitmix64 finaliser: a bijective mix of a 64-bit counter (Steele, Lea, Flood 2014).
[[nodiscard]] std::uint64_t splitmix64(std::uint64_t x) noexcept;

/// Uniform in [0, 1) from (seed, stream, draw): 53 random bits of splitmix64 of the counter.
[[nodiscard]] double uniform01(std::uint64_t seed, std::uint64_t stream,
                               std::uint64_t draw) noexcept;

/// One base configuration: its path (as resolved) and its text (read once).
struct SweepBase {
  std::string label;  ///< as written in the spec (the `base` column when there are several)
  std::string path;
  std::string text;
  /// `text` parsed once when the spec is read (each run reads a copy with its overrides).
  std::shared_ptr<const ParsedConfig> parsed;
  /// The run configuration of `overrides` on this base (from `parsed`, or from `text` when the
  /// spec was built without it).
  [[nodiscard]] RunConfig with(const std::vector<std::string>& overrides) const {
    return parsed ? parsed->with(overrides) : parse_config(text, path, overrides);
  }
};

/// One grid axis: a results column, the configuration keys it sets, and its levels. Each level
/// gives one TOML value text per key, plus the cell written to results.csv.
struct SweepAxis {
  std::string name;
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;  ///< [level][key]
  std::vector<std::string> labels;               ///< [level]
};

/// A numeric key drawn uniformly in [lo, hi].
struct RandomKey {
  std::string key;
  double lo{0.0}, hi{0.0};
};

struct SweepSpec {
  std::string source;             ///< the spec file
  std::vector<SweepBase> bases;   ///< several bases form the first grid axis, column `base`
  std::vector<std::string> sets;  ///< fixed overrides applied to every run (before the varied ones)
  std::vector<SweepAxis> grid;    ///< Cartesian product, the last axis varies fastest
  std::vector<RandomKey> random;
  long draws{1};  ///< random draws per grid point (`runs` in the spec)
  std::uint64_t seed{0};
  /// Chattering hf_share needs an FFT of u and d̂ per run (O(n^2) for the prime n = 9001 samples of
  /// the paper case: 25x the simulation); off by default, tv_per_s is always reported.
  bool hf_share{false};
  std::string hash;  ///< FNV-1a 64 of the spec and base texts (hex)

  /// grid points x draws. Run i = g draws + r: grid point g, random draw r (the same draws
  /// at every grid point: common random numbers across, e.g., methods).
  [[nodiscard]] long runs() const;
};

/// Reads and validates a spec; throws ConfigError (key, value, rule) on bad input. Paths in the
/// spec are relative to the spec file. Every varied key is probed against the base configuration
/// so that a misspelt key is a spec error, not 10 000 invalid runs.
[[nodiscard]] SweepSpec load_sweep_spec(const std::string& path);
[[nodiscard]] SweepSpec parse_sweep_spec(const std::string& text, const std::string& name,
                                         const std::string& dir);

/// The overrides and the varied cells of run i.
struct RunPoint {
  std::size_t base{0};
  std::vector<std::string> overrides;
  std::vector<std::string> cells;
};
[[nodiscard]] RunPoint run_point(const SweepSpec& spec, long i);

/// Joints of the widest base (with the spec's fixed overrides): 2 when a base is a two-link arm.
[[nodiscard]] int sweep_joints(const SweepSpec& spec);

/// results.csv columns: run, the varied columns, status, partial, derivatives, then every index of
/// M's table (metrics/metric_table.hpp: t_end, integrals, times, chattering). With several
/// joints, the indexes of joint 1 suffixed _1, then joint 2's suffixed _2 (as the two-link
/// timeseries.csv).
template <MetricValues M = Metrics>
[[nodiscard]] std::vector<std::string> sweep_columns(const SweepSpec& spec) {
  std::vector<std::string> c = {"run"};
  for (const SweepAxis& a : spec.grid) c.push_back(a.name);
  for (const RandomKey& r : spec.random) c.push_back(r.key);
  c.emplace_back("status");
  c.emplace_back("partial");
  c.emplace_back("derivatives");
  const int joints = sweep_joints(spec);
  for (int j = 0; j < joints; ++j) {
    for (const auto& d : MetricTableOf<M>::rows) {
      c.push_back(joints == 1 ? std::string(d.name)
                              : std::string(d.name) + "_" + std::to_string(j + 1));
    }
  }
  return c;
}

/// Runs run i and formats its CSV row (no newline). Never throws for a bad or diverging run:
/// status is "ok", "diverged at t = ... in SIGNAL (...)", "g(t, x1) = ... (eq. 8)" or
/// "invalid: MESSAGE"; partial is true for every early stop (the indexes cover the samples
/// before it), false for an ok run and empty for an invalid one.
[[nodiscard]] std::string sweep_row(const SweepSpec& spec, long i,
                                    EngineKind engine = kDefaultEngine);
/// The rows of several runs at once, in the order given, batched by `engine` (study/batch.hpp):
/// byte-identical to sweep_row() of each run with the same engine.
[[nodiscard]] std::vector<std::string> sweep_rows(const SweepSpec& spec,
                                                  const std::vector<long>& runs, EngineKind engine);

/// One CSV cell: quoted when it holds a comma, quote or newline.
[[nodiscard]] std::string csv_cell(const std::string& s);

/// Runs f(i) for i in [0, n) on at most `threads` threads: the caller and the workers of one pool
/// for the whole process (started once, src/study/pool.cpp), work shared by an atomic counter.
/// A nested call, or one while another thread's call runs, runs in the calling thread. The first
/// exception of any f(i) is rethrown after every index ran.
void parallel_for(long n, int threads, const std::function<void(long)>& f);

struct SweepOptions {
  std::string out;
  int threads{1};
  bool resume{false};
  bool force{false};
  /// `--engine`: batches of runs in SIMD lanes (default) or one run at a time.
  EngineKind engine{kDefaultEngine};
  /// Called on the writing rank after each batch: (runs done, total, seconds since start).
  std::function<void(long, long, double)> progress;
};

/// How many invalid runs a SweepSummary names (the CLI prints them, then "... and N more").
inline constexpr std::size_t kInvalidListed = 5;

struct SweepSummary {
  bool writer{true};  ///< false on MPI ranks other than 0 (they print nothing)
  long total{0};
  long done_before{0};  ///< finished rows found by --resume
  long computed{0};     ///< runs computed now
  /// Over all rows (after the sweep). g_failure: stopped when g broke eq. (8); like a diverged
  /// row it is marked partial (results.csv `partial`) and keeps the indexes up to the stop.
  long ok{0}, diverged{0}, g_failure{0}, invalid{0};
  /// The first kInvalidListed invalid rows (resumed ones included), in run order: (run, reason).
  std::vector<std::pair<long, std::string>> invalid_runs;
  bool interrupted{false};
  bool complete{false};
  double seconds{0.0};
  int ranks{1};
};

/// Runs the sweep into opts.out (see the file comment). Stops taking new runs once a stop is
/// requested (finishes the batch in flight, keeps its rows). Throws ConfigError for an output
/// folder it must not write into (non-empty and not a sweep, without --force; a different spec on
/// --resume). Under MPI (built with FXSMC_WITH_MPI and launched by mpirun) runs are sharded across
/// ranks and rank 0 writes; mpi_active() tells whether that is the case.
[[nodiscard]] SweepSummary run_sweep(const SweepSpec& spec, const SweepOptions& opts,
                                     const StopSource* stop = nullptr);

/// Initialises MPI when the process was launched by mpirun (and fxsmc was built with MPI);
/// returns true then. finalize_mpi() is a no-op otherwise.
bool init_mpi_if_launched(int* argc, char*** argv);
void finalize_mpi();
[[nodiscard]] bool mpi_active();

}  // namespace fxsmc
