// `fxsmc tune` optimiser and outputs (study/tune.hpp): pagmo2's algorithms, one generation per
// evolve() call, a checkpoint after each, batch evaluation through a user-defined bfe. pagmo
// itself is in the module fxsmc_pagmo.so (src/study/tune_pagmo_module.cpp, loaded on first use).
// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329); it must be
// disabled before the standard headers are included.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../io/number_text.hpp"
#include "comm.hpp"
#include "fxsmc/core/error.hpp"
#include "fxsmc/core/module.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/json.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/io/schema.hpp"
#include "fxsmc/study/sweep.hpp"
#include "fxsmc/study/tune.hpp"
#include "tune_module.hpp"

namespace fxsmc {
namespace {

namespace fs = std::filesystem;
using vector_double = std::vector<double>;

constexpr const char* kCheckpoint = "checkpoint.json";
constexpr const char* kPareto = "pareto.csv";
constexpr const char* kHistory = "history.csv";
constexpr const char* kMeta = "tune.json";

/// Shortest round-trip text ("nan", "inf" included): checkpoints keep every bit.
using detail::number_text;
double parse_num(const std::string& s) { return std::strtod(s.c_str(), nullptr); }
nlohmann::json nums(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const double x : v) a.push_back(number_text(x));
  return a;
}
std::vector<double> from_nums(const nlohmann::json& a) {
  std::vector<double> v;
  for (const auto& x : a) v.push_back(parse_num(x.get<std::string>()));
  return v;
}
/// A CSV cell of a number: empty for NaN (no value).
std::string cell(double v) { return std::isnan(v) ? std::string() : number_text(v); }

/// One evaluation, as history.csv writes it.
struct Record {
  long generation{0};
  long index{0};
  std::vector<double> values;  ///< every parameter (tied ones included), spec order
  TuneEval eval;
};

nlohmann::json record_json(const Record& r) {
  return {{"g", r.generation},
          {"i", r.index},
          {"values", nums(r.values)},
          {"f", nums(r.eval.f)},
          {"c", nums(r.eval.c)},
          {"feasible", r.eval.feasible},
          {"violation", number_text(r.eval.violation)},
          {"status", r.eval.status}};
}
Record record_from(const nlohmann::json& j) {
  Record r;
  r.generation = j.at("g").get<long>();
  r.index = j.at("i").get<long>();
  r.values = from_nums(j.at("values"));
  r.eval.f = from_nums(j.at("f"));
  r.eval.c = from_nums(j.at("c"));
  r.eval.feasible = j.at("feasible").get<bool>();
  r.eval.violation = parse_num(j.at("violation").get<std::string>());
  r.eval.status = j.at("status").get<std::string>();
  return r;
}

/// What the pagmo problem and bfe share (pagmo copies them; the state stays one).
struct Shared {
  const TuneSpec* spec{nullptr};
  TuneEvaluator* eval{nullptr};
  std::size_t nobj{1};
  vector_double lb, ub;
  long generation{0};
  long next_index{0};
  std::vector<Record> history;
  /// The points of this generation evaluated ahead (prefetch), until the algorithm asks for them.
  std::map<vector_double, TuneEval> ahead;
  long speculated{0}, hits{0}, misses{0};

  /// One batch ahead of need: every distinct point not already known, in order of first
  /// appearance. Not in the history: a point enters it when the algorithm asks for it (run), so
  /// history.csv is the same as with one evaluation at a time.
  void prefetch(const std::vector<vector_double>& xs) {
    ahead.clear();
    std::vector<vector_double> todo;
    for (const vector_double& x : xs) {
      if (ahead.emplace(x, TuneEval{}).second) todo.push_back(x);
    }
    const std::vector<TuneEval> es = eval->evaluate(todo);
    for (std::size_t k = 0; k < todo.size(); ++k) ahead[todo[k]] = es[k];
    speculated += static_cast<long>(todo.size());
  }

  std::vector<vector_double> run(const std::vector<vector_double>& xs) {
    std::vector<TuneEval> es;
    if (ahead.empty()) {
      es = eval->evaluate(xs);
    } else {
      std::vector<vector_double> miss;
      for (const vector_double& x : xs) {
        if (ahead.count(x) == 0) miss.push_back(x);
      }
      const std::vector<TuneEval> got =
          miss.empty() ? std::vector<TuneEval>{} : eval->evaluate(miss);
      std::size_t m = 0;
      for (const vector_double& x : xs) {
        const auto it = ahead.find(x);
        if (it != ahead.end()) {
          es.push_back(it->second);
          ++hits;
        } else {
          es.push_back(got[m++]);
          ++misses;
        }
      }
    }
    std::vector<vector_double> out;
    for (std::size_t k = 0; k < xs.size(); ++k) {
      history.push_back({generation, next_index++, param_values(*spec, xs[k]), es[k]});
      out.push_back(penalised(es[k], nobj));
    }
    return out;
  }
};

/// pagmo, from its module (loaded on first use; the error says where it was looked for).
const tune_module::Api& pagmo_api() {
  static const tune_module::Api api = [] {
    std::string error;
    const auto fn = reinterpret_cast<tune_module::ApiFn>(
        detail::module_symbol(tune_module::kName, tune_module::kEntry, error));
    tune_module::Api a;
    if (fn != nullptr) fn(a);
    if (fn != nullptr && a.abi != tune_module::kAbi) {
      error = fmt::format("fxsmc_pagmo.so was built for another fxsmc (interface {}, needs {})",
                          a.abi, tune_module::kAbi);
    }
    if (!error.empty()) {
      throw ConfigError(
          {Violation{"optimizer.algorithm", "(pagmo2's)",
                     "needs pagmo2, which fxsmc loads from its module: " + error, ""}});
    }
    return a;
  }();
  return api;
}

/// The baselines of equal budget: every point of `total` at once. random: pagmo's own uniform
/// initialisation (random_decision_vector, the sampler of pagmo::population) with a std::mt19937
/// seeded by `seed`; lhs: a Latin hypercube over the whole budget (per variable, a random
/// permutation of `total` equal strata and a uniform point in each; splitmix64 counters,
/// study/sweep.hpp uniform01).
std::vector<vector_double> sample_points(const std::string& name, const vector_double& lb,
                                         const vector_double& ub, std::size_t total,
                                         unsigned seed) {
  if (name == "random") return pagmo_api().random_points(lb, ub, total, seed);
  std::vector<vector_double> pts;
  const std::size_t dim = lb.size();
  pts.assign(total, vector_double(dim, 0.0));
  for (std::size_t d = 0; d < dim; ++d) {
    std::vector<std::size_t> perm(total);
    for (std::size_t i = 0; i < total; ++i) perm[i] = i;
    for (std::size_t i = total; i-- > 1;) {  // Fisher-Yates
      const auto j =
          static_cast<std::size_t>(uniform01(seed, 2 * d, i) * static_cast<double>(i + 1));
      std::swap(perm[i], perm[std::min(j, i)]);
    }
    for (std::size_t i = 0; i < total; ++i) {
      const double u = (static_cast<double>(perm[i]) + uniform01(seed, 2 * d + 1, i)) /
                       static_cast<double>(total);
      pts[i][d] = std::min(ub[d], lb[d] + (ub[d] - lb[d]) * u);
    }
  }
  return pts;
}

bool dominates(const std::vector<double>& a, const std::vector<double>& b) {
  bool better = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k] > b[k]) return false;
    if (a[k] < b[k]) better = true;
  }
  return better;
}

/// The non-dominated feasible records among `cand` (record indexes, ascending; no duplicate
/// parameter sets: the first is kept), sorted by the objectives.
std::vector<std::size_t> front_of(const std::vector<Record>& h,
                                  const std::vector<std::size_t>& cand) {
  std::vector<std::size_t> feas;
  for (const std::size_t i : cand) {
    if (h[i].eval.feasible) feas.push_back(i);
  }
  std::sort(feas.begin(), feas.end());
  std::vector<std::size_t> out;
  for (const std::size_t i : feas) {
    bool keep = true;
    for (const std::size_t j : feas) {
      if (j == i) continue;
      if (dominates(h[j].eval.f, h[i].eval.f) ||
          (j < i && h[j].eval.f == h[i].eval.f && h[j].values == h[i].values)) {
        keep = false;
        break;
      }
    }
    if (keep) out.push_back(i);
  }
  std::stable_sort(out.begin(), out.end(),
                   [&](std::size_t a, std::size_t b) { return h[a].eval.f < h[b].eval.f; });
  return out;
}

/// The front of records [0, upto) from the front of [0, from) (a point dominated by an earlier
/// one stays dominated: the front of a union is the front of the fronts).
std::vector<std::size_t> extend_front(const std::vector<Record>& h, std::vector<std::size_t> front,
                                      std::size_t from, std::size_t upto) {
  for (std::size_t i = from; i < upto; ++i) front.push_back(i);
  return front_of(h, front);
}

/// The knee (study/tune.hpp): nearest to the ideal point after normalising over the front.
std::size_t knee_of(const std::vector<Record>& h, const std::vector<std::size_t>& front) {
  const std::size_t m = h[front.front()].eval.f.size();
  std::vector<double> lo(m, std::numeric_limits<double>::infinity()), hi(m, -lo[0]);
  for (const std::size_t i : front) {
    for (std::size_t k = 0; k < m; ++k) {
      lo[k] = std::min(lo[k], h[i].eval.f[k]);
      hi[k] = std::max(hi[k], h[i].eval.f[k]);
    }
  }
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < front.size(); ++r) {
    double d = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      const double span = hi[k] - lo[k];
      const double z = span > 0 ? (h[front[r]].eval.f[k] - lo[k]) / span : 0.0;
      d += z * z;
    }
    if (d < best_d) {
      best_d = d;
      best = r;
    }
  }
  return best;
}

nlohmann::json json_number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(number_text(v));
}

/// toml++ node of a JSON value of the configuration echo.
std::unique_ptr<toml::node> toml_of(const nlohmann::json& j) {
  if (j.is_boolean()) return std::make_unique<toml::value<bool>>(j.get<bool>());
  if (j.is_number_integer()) return std::make_unique<toml::value<int64_t>>(j.get<int64_t>());
  if (j.is_number()) return std::make_unique<toml::value<double>>(j.get<double>());
  if (j.is_string()) return std::make_unique<toml::value<std::string>>(j.get<std::string>());
  auto a = std::make_unique<toml::array>();
  if (j.is_array()) {
    for (const auto& e : j) {
      auto n = toml_of(e);
      a->push_back(std::move(*n));
    }
  }
  return a;
}

/// A complete run configuration: the base with the tuned values (every tuned key's whole value,
/// an array for an element key, taken from the resolved configuration's echo).
std::string best_toml(const TuneSpec& spec, const Record& r, const std::string& what) {
  const RunConfig cfg = spec.base_with(param_overrides(spec, r.values));
  const nlohmann::json echo = config_echo(cfg);
  toml::table root = toml::parse(spec.base_text, spec.base_path);
  // A relative plant.urdf is read from the base's folder: write the file's absolute path, so the
  // configuration runs from its own folder (best/) or any other.
  if (toml::table* plant = root["plant"].as_table()) {
    if (const auto* u = plant->get_as<std::string>("urdf"); u && fs::path(u->get()).is_relative()) {
      const fs::path f = fs::absolute(fs::path(spec.base_path).parent_path() / u->get());
      plant->insert_or_assign("urdf", f.lexically_normal().string());
    }
  }
  for (const TuneParam& p : spec.params) {
    const std::string top = p.key.substr(0, p.key.find('['));
    std::string ptr = "/" + top;
    std::replace(ptr.begin(), ptr.end(), '.', '/');
    const nlohmann::json::json_pointer jp(ptr);
    if (!echo.contains(jp)) continue;
    toml::table* t = &root;
    std::size_t from = 0;
    for (std::size_t dot = top.find('.'); dot != std::string::npos; dot = top.find('.', from)) {
      const std::string part = top.substr(from, dot - from);
      if (!t->contains(part) || !(*t)[part].is_table()) t->insert_or_assign(part, toml::table{});
      t = (*t)[part].as_table();
      from = dot + 1;
    }
    const auto n = toml_of(echo.at(jp));
    if (n->is_array())
      t->insert_or_assign(top.substr(from), std::move(*n->as_array()));
    else if (n->is_floating_point())
      t->insert_or_assign(top.substr(from), n->as_floating_point()->get());
    else if (n->is_integer())
      t->insert_or_assign(top.substr(from), n->as_integer()->get());
  }
  std::string head =
      fmt::format("# fxsmc tune: {} of {} (spec hash {}): the base {} with the tuned parameters\n",
                  what, spec.source, spec.hash, spec.base_path);
  for (std::size_t i = 0; i < spec.params.size(); ++i)
    head += fmt::format("#   {} = {}\n", spec.params[i].key, number_text(r.values[i]));
  head += "# The scenario overrides are not applied here (run it once per scenario with --set):\n";
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    std::string o;
    for (const std::string& x : spec.scenarios[s]) o += (o.empty() ? "" : " ") + x;
    head += fmt::format("#   scenario {}: {}\n", s + 1, o.empty() ? "(the base as is)" : o);
  }
  std::ostringstream os;
  os << root;
  std::string text = head + os.str() + "\n";
  (void)parse_config(text, what);  // complete and valid: fxsmc simulate accepts it as it is
  return text;
}

}  // namespace

namespace detail {
std::string pagmo_population_problem(const std::string& algorithm, std::size_t dim,
                                     std::size_t nobj, long size) {
  return pagmo_api().population_problem(algorithm, dim, nobj, size);
}
}  // namespace detail

TuneSummary run_tune(const TuneSpec& spec, TuneEvaluator& eval, const TuneOptions& opts,
                     const StopSource* stop) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path out(opts.out);
  TuneSummary sum;
  // Under mpirun every rank runs this same optimiser on the same (gathered) evaluations; rank 0
  // alone reads and writes the folder, and tells the others what it found.
  const detail::Comm comm = detail::world();
  sum.writer = comm.root();
  sum.ranks = comm.size;
  // The folder: refuse what is not ours, resume only the same spec.
  std::string error;
  std::string ck_text;
  const bool has_ck = comm.root() && fs::exists(out / kCheckpoint);
  if (comm.root() && fs::exists(out) && !fs::is_directory(out)) {
    error = "is a file, not a folder";
  } else if (!comm.root() || opts.force) {
    // rank 0 checks; --force starts over (files of the earlier tune are replaced, others kept)
  } else if (opts.resume && has_ck) {
    std::ifstream in(out / kCheckpoint);
    ck_text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    const nlohmann::json ck = nlohmann::json::parse(ck_text);
    const std::string level(
        to_string(opts.engine == EngineKind::kSimd ? simd_level() : SimdLevel::kScalar));
    if (ck.value("spec_hash", "") != spec.hash) {
      error = fmt::format(
          "holds a tune of a different spec (hash {} there, {} now); use --force to start over",
          ck.value("spec_hash", "?"), spec.hash);
    } else if (ck.value("engine", "") != to_string(opts.engine) ||
               ck.value("simd_level", "") != level) {
      // the engines agree to ~1e-10 only: a resume on another one would not give the same files
      error = fmt::format(
          "holds a tune run with --engine {} (SIMD level {}); resume it with the same engine "
          "(now {}, {})",
          ck.value("engine", "?"), ck.value("simd_level", "?"), to_string(opts.engine), level);
    }
  } else if (has_ck || fs::exists(out / kMeta)) {
    error = opts.resume ? "holds a finished tune without a checkpoint; use --force to start over"
                        : "already holds a tune; use --resume to continue it or --force to start "
                          "over";
  } else if (fs::exists(out) && !fs::is_empty(out)) {
    error = "is not empty and holds no fxsmc tune; use --force to write into it";
  }
  comm.bcast_string(error);
  if (!error.empty()) {
    if (!comm.root()) {
      sum.writer = false;
      return sum;
    }
    throw ConfigError({Violation{"--out", "\"" + opts.out + "\"", error, ""}});
  }
  comm.bcast_string(ck_text);
  const nlohmann::json ck = ck_text.empty() ? nlohmann::json() : nlohmann::json::parse(ck_text);

  const std::size_t nobj = spec.objectives.size();
  auto sh = std::make_shared<Shared>();
  sh->spec = &spec;
  sh->eval = &eval;
  sh->nobj = nobj;
  for (const std::size_t i : spec.free_params()) {
    const TuneParam& p = spec.params[i];
    sh->lb.push_back(p.log ? std::log(p.low) : p.low);
    sh->ub.push_back(p.log ? std::log(p.high) : p.high);
  }
  const auto alg_seed = static_cast<unsigned>(splitmix64(spec.seed) >> 32);
  const auto pop_seed = static_cast<unsigned>(splitmix64(spec.seed + 1) >> 32);
  const std::unique_ptr<tune_module::Optimiser> opt = pagmo_api().make(
      spec.algorithm, nobj, spec.population, alg_seed, sh->lb, sh->ub,
      [sh](const tune_module::Points& xs) { return sh->run(xs); },
      opts.speculate
          ? tune_module::Prefetch([sh](const tune_module::Points& xs) { sh->prefetch(xs); })
          : tune_module::Prefetch());
  long done = -1;  // generations done (0: the initial population)
  double seconds_before = 0.0;
  if (!ck.is_null()) {
    sum.resumed = true;
    done = ck.at("generation").get<long>();
    seconds_before = ck.value("seconds", 0.0);
    for (const auto& r : ck.at("history")) sh->history.push_back(record_from(r));
    sh->next_index = static_cast<long>(sh->history.size());
    tune_module::Points xs, fs_;
    for (const auto& x : ck.at("population").at("x")) xs.push_back(from_nums(x));
    for (const auto& f : ck.at("population").at("f")) fs_.push_back(from_nums(f));
    opt->restore(ck.at("algorithm").get<std::string>(), xs, fs_, pop_seed);
  }
  if (comm.root()) fs::create_directories(out);
  if (comm.root()) mark_output_dir(out.string());
  if (comm.root() && opts.force) {
    for (const char* f : {kCheckpoint, kPareto, kHistory, kMeta, "pareto.png", "pareto.svg"})
      fs::remove(out / f);
    fs::remove_all(out / "best");
  }
  const auto checkpoint = [&] {
    if (!comm.root()) return;
    nlohmann::json px = nlohmann::json::array(), pf = nlohmann::json::array();
    for (const vector_double& x : opt->x()) px.push_back(nums(x));
    for (const vector_double& f : opt->f()) pf.push_back(nums(f));
    nlohmann::json hist = nlohmann::json::array();
    for (const Record& r : sh->history) hist.push_back(record_json(r));
    const double secs =
        seconds_before +
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const nlohmann::json j = {
        {"fxsmc", "tune-checkpoint"},
        {"spec_hash", spec.hash},
        {"generation", done},
        {"engine", to_string(opts.engine)},
        {"simd_level",
         to_string(opts.engine == EngineKind::kSimd ? simd_level() : SimdLevel::kScalar)},
        {"seconds", secs},
        {"algorithm", opt->save()},
        {"population", {{"x", px}, {"f", pf}}},
        {"history", hist}};
    atomic_write((out / kCheckpoint).string(), j.dump() + "\n");
  };
  std::vector<std::size_t> running;  // the front so far (progress line)
  std::size_t running_upto = 0;
  const auto front_size = [&] {
    running = extend_front(sh->history, running, running_upto, sh->history.size());
    running_upto = sh->history.size();
    return running.size();
  };
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const bool sampler = spec.algorithm == "random" || spec.algorithm == "lhs";
  std::vector<vector_double> samples;
  const auto sample_generation = [&](long g) {  // the baselines: generation g's slice
    if (samples.empty())
      samples = sample_points(spec.algorithm, sh->lb, sh->ub,
                              static_cast<std::size_t>(spec.population * (spec.generations + 1)),
                              pop_seed);
    const auto from = static_cast<std::ptrdiff_t>(g * spec.population);
    (void)sh->run({samples.begin() + from, samples.begin() + from + spec.population});
  };
  if (done < 0) {
    sh->generation = 0;
    if (sampler) {
      sample_generation(0);
    } else {
      opt->initial(spec.population, pop_seed);
    }
    done = 0;
    checkpoint();
  }
  if (comm.root() && opts.progress) opts.progress(done, spec.generations, front_size(), elapsed());
  // From here a stop request ends the tune within a batch (after the chunk of runs under way):
  // the generation in progress is dropped, the checkpoint holds the last complete one.
  eval.watch(stop);
  const std::unique_ptr<TuneEvaluator, void (*)(TuneEvaluator*)> unwatch(
      &eval, [](TuneEvaluator* e) { e->watch(nullptr); });  // also when an exception leaves
  long this_call = 0;
  while (done < spec.generations) {
    // one answer for every rank: they must stop after the same generation
    if (comm.any(stop_requested(stop)) || (opts.stop_after > 0 && this_call >= opts.stop_after)) {
      sum.interrupted = true;
      break;
    }
    sh->generation = done + 1;
    const std::size_t had = sh->history.size();
    try {
      if (sampler)
        sample_generation(done + 1);
      else
        opt->evolve();
    } catch (const TuneStopped&) {
      sh->history.resize(had);  // the incomplete generation's evaluations are dropped
      sh->next_index = static_cast<long>(had);
      sum.interrupted = true;
      break;
    }
    sh->ahead.clear();
    ++done;
    ++this_call;
    checkpoint();
    if (comm.root() && opts.progress)
      opts.progress(done, spec.generations, front_size(), elapsed());
  }
  eval.watch(nullptr);  // the outputs below (the base point) are not cut short
  sum.generations_done = done;
  sum.speculated = sh->speculated;
  sum.hits = sh->hits;
  sum.misses = sh->misses;
  const std::vector<Record>& h = sh->history;
  sum.evaluations = static_cast<long>(h.size());
  for (const Record& r : h) {
    if (r.eval.feasible)
      ++sum.feasible;
    else if (r.eval.status.rfind("diverged", 0) == 0 || r.eval.status.rfind("g-failure", 0) == 0)
      ++sum.diverged;  // a scenario stopped early (diverged or eq. 8 broken)
    else if (r.eval.status.rfind("invalid", 0) == 0)
      ++sum.invalid;
    else
      ++sum.infeasible;
  }
  const std::vector<std::size_t> front = extend_front(h, {}, 0, h.size());
  sum.front = front.size();
  sum.seconds = seconds_before + elapsed();
  if (sum.interrupted) return sum;

  // ---- outputs ----
  std::vector<std::string> pcols;
  for (const TuneParam& p : spec.params) pcols.push_back(p.key);
  std::vector<std::string> ocols;
  for (const TuneObjective& o : spec.objectives) ocols.push_back(o.metric);
  const std::vector<std::string> ccols = spec.constraint_columns();
  const auto header = [&](std::string lead) {
    for (const std::vector<std::string>* cols :
         std::initializer_list<const std::vector<std::string>*>{&pcols, &ocols, &ccols})
      for (const std::string& c : *cols) lead += (lead.empty() ? "" : ",") + csv_cell(c);
    return lead + "\n";
  };
  const auto values_of = [&](const Record& r) {
    std::string s;
    for (const double x : r.values) s += "," + cell(x);
    for (const double x : r.eval.f) s += "," + cell(x);
    for (const double x : r.eval.c) s += "," + cell(x);
    return s;
  };
  std::string pareto = header("");
  for (const std::size_t i : front) pareto += values_of(h[i]).substr(1) + "\n";
  std::string history = header("generation,index,status");
  for (const Record& r : h)
    history +=
        fmt::format("{},{},{}{}\n", r.generation, r.index, csv_cell(r.eval.status), values_of(r));
  FileSet files;
  files.add((out / kPareto).string(), pareto);
  files.add((out / kHistory).string(), history);
  nlohmann::json best = nlohmann::json::object();
  const auto row_json = [&](const Record& r) {
    nlohmann::json j = nlohmann::json::object();
    for (std::size_t i = 0; i < pcols.size(); ++i) j[pcols[i]] = json_number(r.values[i]);
    for (std::size_t i = 0; i < ocols.size(); ++i) j[ocols[i]] = json_number(r.eval.f[i]);
    for (std::size_t i = 0; i < ccols.size(); ++i) j[ccols[i]] = json_number(r.eval.c[i]);
    return j;
  };
  if (!front.empty()) {
    const std::size_t knee = front[knee_of(h, front)];
    best["knee"] = row_json(h[knee]);
    if (!spec.base_text.empty())
      files.add((out / "best" / "knee.toml").string(), best_toml(spec, h[knee], "knee point"));
    for (std::size_t k = 0; k < nobj; ++k) {
      std::size_t b = front.front();
      for (const std::size_t i : front) {
        if (h[i].eval.f[k] < h[b].eval.f[k]) b = i;
      }
      best[ocols[k]] = row_json(h[b]);
      if (!spec.base_text.empty())
        files.add((out / "best" / (ocols[k] + ".toml")).string(),
                  best_toml(spec, h[b], "best " + ocols[k]));
    }
  }
  // Hypervolume of the feasible front found up to each generation, against one reference point:
  // the worst feasible value of each objective over the whole run plus 10 % of its range.
  nlohmann::json hv = nlohmann::json::object();
  if (nobj >= 2 && !front.empty()) {
    std::vector<double> lo(nobj, std::numeric_limits<double>::infinity()), hi(nobj, -lo[0]);
    for (const Record& r : h) {
      if (!r.eval.feasible) continue;
      for (std::size_t k = 0; k < nobj; ++k) {
        lo[k] = std::min(lo[k], r.eval.f[k]);
        hi[k] = std::max(hi[k], r.eval.f[k]);
      }
    }
    std::vector<double> ref(nobj);
    for (std::size_t k = 0; k < nobj; ++k) {
      const double span = hi[k] > lo[k] ? hi[k] - lo[k] : std::max(std::abs(hi[k]), 1.0);
      ref[k] = hi[k] + 0.1 * span;
    }
    nlohmann::json per = nlohmann::json::array();
    std::size_t upto = 0;
    std::vector<std::size_t> sofar;
    for (long g = 0; g <= done; ++g) {
      const std::size_t from = upto;
      while (upto < h.size() && h[upto].generation <= g) ++upto;
      sofar = extend_front(h, sofar, from, upto);
      std::vector<vector_double> pts;
      pts.reserve(sofar.size());
      for (const std::size_t i : sofar) pts.push_back(h[i].eval.f);
      per.push_back(pts.empty() ? 0.0 : pagmo_api().hypervolume(pts, ref));
    }
    hv = {{"reference_point", ref},
          {"reference_rule",
           "worst feasible value of each objective over the run + 10 % of its "
           "range"},
          {"per_generation", per}};
  }
  // The base configuration's own point (parameters at their base values), for the figure.
  nlohmann::json base_point = nullptr;
  if (!spec.base_text.empty()) {
    try {
      const nlohmann::json echo = config_echo(spec.base_with());
      std::vector<double> x;
      bool ok = true;
      for (const std::size_t i : spec.free_params()) {
        const TuneParam& p = spec.params[i];
        std::string ptr = "/" + p.key;
        std::replace(ptr.begin(), ptr.end(), '.', '/');
        for (char& c : ptr) {
          if (c == '[') c = '/';
        }
        ptr.erase(std::remove(ptr.begin(), ptr.end(), ']'), ptr.end());
        const nlohmann::json::json_pointer jp(ptr);
        const double v = echo.contains(jp) ? echo.at(jp).get<double>() : 0.0;
        ok = ok && echo.contains(jp) && (!p.log || v > 0);
        x.push_back(p.log && v > 0 ? std::log(v) : v);
      }
      if (ok) {
        const TuneEval e = eval.evaluate({x}).front();
        Record r{-1, -1, param_values(spec, x), e};
        base_point = row_json(r);
        base_point["status"] = e.status;
      }
    } catch (const std::exception&) {
      base_point = nullptr;  // not part of the result; the figure then marks no base point
    }
  }
  const nlohmann::json meta = {
      {"fxsmc", "tune"},
      {"spec", spec.source},
      {"spec_hash", spec.hash},
      {"spec_text", spec.echo},
      {"base", spec.base_path},
      {"algorithm", spec.algorithm},
      {"seed", spec.seed},
      {"population", spec.population},
      {"generations", spec.generations},
      {"scenarios", spec.scenarios},
      {"parameters", pcols},
      {"objectives", ocols},
      {"constraints", ccols},
      {"counts",
       {{"evaluations", sum.evaluations},
        {"simulations", sum.evaluations * static_cast<long>(spec.scenarios.size())},
        {"feasible", sum.feasible},
        {"infeasible", sum.infeasible},
        {"invalid", sum.invalid},
        {"diverged", sum.diverged},
        {"front", sum.front}}},
      {"best", best},
      {"base_point", base_point},
      {"knee_definition",
       "the front point nearest the ideal point after each objective is normalised to [0, 1] over "
       "the front"},
      {"constraint_handling",
       fmt::format("violation-penalised objectives: an infeasible candidate gets every objective "
                   "{:g} * (1 + v), v its normalised violation (at most {:g})",
                   kPenaltyBase, kViolationCap)},
      {"hypervolume", hv},
      {"timings",
       {{"seconds", sum.seconds},
        {"simulations_per_s", sum.seconds > 0
                                  ? static_cast<double>(sum.evaluations) *
                                        static_cast<double>(spec.scenarios.size()) / sum.seconds
                                  : 0.0},
        {"resumed", sum.resumed}}},
      {"speculation",
       {{"evaluated_ahead", sum.speculated}, {"hits", sum.hits}, {"misses", sum.misses}}},
      {"threads", opts.threads},
      {"ranks", comm.size},
      {"engine", to_string(opts.engine)},
      {"simd_level",
       to_string(opts.engine == EngineKind::kSimd ? simd_level() : SimdLevel::kScalar)}};
  files.add((out / kMeta).string(), meta.dump(2) + "\n");
  if (!comm.root()) return sum;
  files.commit(stop);
  sum.written = {(out / kPareto).string(), (out / kHistory).string(), (out / kMeta).string()};
  if (!front.empty() && !spec.base_text.empty()) {
    sum.written.push_back((out / "best" / "knee.toml").string());
    for (const std::string& o : ocols)
      sum.written.push_back((out / "best" / (o + ".toml")).string());
  }
  sum.complete = true;
  return sum;
}

}  // namespace fxsmc
