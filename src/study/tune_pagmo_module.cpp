// fxsmc_pagmo.so: pagmo2's algorithms for `fxsmc tune` (src/study/tune_module.hpp). pagmo lives in
// this file only; libfxsmc loads it on first use (core/module.hpp), so a process that does not
// tune never loads pagmo (its start-up registers every algorithm with Boost.Serialization).
#include <algorithm>
#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/moead.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/null_algorithm.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/rng.hpp>
#include <pagmo/s11n.hpp>
#include <pagmo/utils/generic.hpp>
#include <pagmo/utils/hypervolume.hpp>
#include <sstream>

#include "tune_module.hpp"

namespace fxsmc::tune_module {
namespace {

using pagmo::vector_double;

/// A dry run's record of the points a generation asks for (TuneUdp::fitness while `on`).
struct Recorder {
  bool on{false};
  Points points;
};

/// The user-defined problem: the box of the decision variables, the penalised objectives
/// (evaluated by fxsmc through `batch`; pagmo copies the problem, the batch and recorder stay
/// one). While recording, fitness() answers a constant without evaluating: a large value, as if
/// no trial improved on anything (CMA-ES's and SADE's points do not depend on it).
struct TuneUdp {
  std::shared_ptr<const Batch> batch;
  std::shared_ptr<Recorder> rec;
  Point lb, ub;
  std::size_t nobj{1};
  [[nodiscard]] vector_double fitness(const vector_double& x) const {
    if (rec && rec->on) {
      rec->points.push_back(x);
      // NOLINTNEXTLINE(modernize-return-braced-init-list): nobj copies, not a 2-element list
      return vector_double(nobj, 1e300);
    }
    return (*batch)({x})[0];
  }
  [[nodiscard]] std::pair<vector_double, vector_double> get_bounds() const { return {lb, ub}; }
  [[nodiscard]] vector_double::size_type get_nobj() const { return nobj; }
  [[nodiscard]] std::string get_name() const { return "fxsmc tune"; }
};

/// The user-defined batch evaluator: every decision vector of a batch in one call (fxsmc's engine
/// runs them on its threads; deterministic for any thread count).
struct TuneBfe {
  [[nodiscard]] vector_double operator()(const pagmo::problem& p, const vector_double& dvs) const {
    const auto* u = p.extract<TuneUdp>();
    const std::size_t dim = p.get_nx();
    Points xs;
    for (std::size_t i = 0; i + dim <= dvs.size(); i += dim)
      xs.emplace_back(dvs.begin() + static_cast<std::ptrdiff_t>(i),
                      dvs.begin() + static_cast<std::ptrdiff_t>(i + dim));
    vector_double out;
    for (const Point& f : (*u->batch)(xs)) out.insert(out.end(), f.begin(), f.end());
    return out;
  }
  [[nodiscard]] std::string get_name() const { return "fxsmc batch engine"; }
};

/// A constant problem for pagmo's dry run of the population rules.
struct DryUdp {
  std::size_t dim{1}, nobj{1};
  [[nodiscard]] vector_double fitness(const vector_double& x) const {
    vector_double f(nobj, 0.0);
    for (std::size_t k = 0; k < nobj; ++k) f[k] = k == 0 ? x[0] : 1.0 - x[0];
    return f;
  }
  [[nodiscard]] std::pair<vector_double, vector_double> get_bounds() const {
    return {vector_double(dim, 0.0), vector_double(dim, 1.0)};
  }
  [[nodiscard]] vector_double::size_type get_nobj() const { return nobj; }
};

/// A box problem with constant objectives: its bounds are all pagmo's samplers read.
struct BoxUdp {
  Point lb, ub;
  [[nodiscard]] vector_double fitness(const vector_double& /*x*/) const { return {0.0}; }
  [[nodiscard]] std::pair<vector_double, vector_double> get_bounds() const { return {lb, ub}; }
};

/// pagmo's one generation of `name` (the seed of the algorithm's own random engine).
pagmo::algorithm make_algorithm(const std::string& name, std::size_t nobj, long pop, unsigned seed,
                                bool with_bfe) {
  if (name == "nsga2") {
    pagmo::nsga2 a(1u, 0.95, 10., 0.01, 50., seed);
    if (with_bfe) a.set_bfe(pagmo::bfe(TuneBfe{}));
    return pagmo::algorithm(a);
  }
  if (name == "moead") {
    // "grid" weights need C(H + M - 1, M - 1) individuals: any size for two objectives.
    const auto nb = static_cast<pagmo::population::size_type>(std::clamp<long>(pop - 1, 2, 20));
    return pagmo::algorithm(pagmo::moead(1u, nobj == 2 ? "grid" : "low discrepancy", "tchebycheff",
                                         nb, 1.0, 0.5, 20., 0.9, 2u, true, seed));
  }
  if (name == "cmaes") {
    // memory: the covariance, step size and mean carry over from one evolve() call to the next
    return pagmo::algorithm(pagmo::cmaes(1u, -1, -1, -1, -1, 0.5, 1e-6, 1e-6, true, true, seed));
  }
  if (name == "pso") {
    pagmo::pso_gen a(1u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, true, seed);
    if (with_bfe) a.set_bfe(pagmo::bfe(TuneBfe{}));
    return pagmo::algorithm(a);
  }
  if (name == "sade") return pagmo::algorithm(pagmo::sade(1u, 2u, 1u, 1e-6, 1e-6, true, seed));
  return pagmo::algorithm(pagmo::null_algorithm{});
}

/// The bfe of the algorithms that take one: ours (evaluating) or pagmo's default (serialisable).
void set_bfe(pagmo::algorithm& a, bool ours) {
  const pagmo::bfe b = ours ? pagmo::bfe(TuneBfe{}) : pagmo::bfe{};
  if (auto* n = a.extract<pagmo::nsga2>()) n->set_bfe(b);
  if (auto* p = a.extract<pagmo::pso_gen>()) p->set_bfe(b);
}

/// pagmo's "what: ..." line of an exception message.
std::string pagmo_what(const std::string& m) {
  const std::size_t at = m.find("what: ");
  std::string s = at == std::string::npos ? m : m.substr(at + 6);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

class PagmoOptimiser final : public Optimiser {
 public:
  PagmoOptimiser(const std::string& name, std::size_t nobj, long pop, unsigned seed, Point lb,
                 Point ub, Batch batch, Prefetch prefetch)
      : rec_(std::make_shared<Recorder>()),
        prob_(TuneUdp{std::make_shared<const Batch>(std::move(batch)), rec_, std::move(lb),
                      std::move(ub), nobj}),
        algo_(make_algorithm(name, nobj, pop, seed, true)),
        prefetch_(std::move(prefetch)),
        // MOEA/D is steady-state: each child replaces its neighbours at once and the next
        // child's parents come from the updated population, so a dry run's later points miss
        // (26 of 192 hits on a 32 x 6 paper-case tune, 19 % more CPU than one at a time): it
        // evaluates one point at a time as pagmo asks. CMA-ES and SADE draw a whole generation
        // from the previous one (every point a hit).
        speculate_(prefetch_ && (name == "cmaes" || name == "sade")) {}

  void initial(long size, unsigned seed) override {
    pop_ = pagmo::population(prob_, pagmo::bfe(TuneBfe{}),
                             static_cast<pagmo::population::size_type>(size), seed);
  }
  void evolve() override {
    if (speculate_) {
      // The dry run: a copy of the algorithm (its random engine's state included) on the same
      // population; the recorder makes the problem note each point instead of evaluating it.
      pagmo::algorithm dry = algo_;
      rec_->points.clear();
      rec_->on = true;
      try {
        (void)dry.evolve(pop_);
      } catch (const std::exception&) {
        // a dry run that fails prefetches what it recorded; the real run reports the error
      }
      rec_->on = false;
      if (!rec_->points.empty()) prefetch_(rec_->points);
      rec_->points.clear();
    }
    pop_ = algo_.evolve(pop_);
  }
  [[nodiscard]] Points x() const override { return pop_.get_x(); }
  [[nodiscard]] Points f() const override { return pop_.get_f(); }
  [[nodiscard]] std::string save() const override {
    // The batch evaluator is not serialisable (it is this process's engine): store the
    // algorithm with pagmo's default bfe; restore() puts ours back.
    pagmo::algorithm copy = algo_;
    set_bfe(copy, false);
    std::ostringstream os;
    {
      boost::archive::text_oarchive oa(os);
      oa << copy;
    }
    return os.str();
  }
  void restore(const std::string& state, const Points& x, const Points& f, unsigned seed) override {
    std::istringstream is(state);
    boost::archive::text_iarchive ia(is);
    ia >> algo_;
    set_bfe(algo_, true);
    pop_ = pagmo::population(prob_, 0u, seed);
    for (std::size_t k = 0; k < x.size(); ++k) pop_.push_back(x[k], f[k]);
  }

 private:
  std::shared_ptr<Recorder> rec_;
  pagmo::problem prob_;
  pagmo::algorithm algo_;
  pagmo::population pop_;
  Prefetch prefetch_;
  bool speculate_{false};
};

std::unique_ptr<Optimiser> make(const std::string& algorithm, std::size_t nobj, long pop,
                                unsigned seed, const Point& lb, const Point& ub, Batch batch,
                                Prefetch prefetch) {
  return std::make_unique<PagmoOptimiser>(algorithm, nobj, pop, seed, lb, ub, std::move(batch),
                                          std::move(prefetch));
}

Points random_points(const Point& lb, const Point& ub, std::size_t total, unsigned seed) {
  const pagmo::problem prob{BoxUdp{lb, ub}};
  pagmo::detail::random_engine_type e(seed);
  Points pts;
  pts.reserve(total);
  for (std::size_t i = 0; i < total; ++i) pts.push_back(pagmo::random_decision_vector(prob, e));
  return pts;
}

double hypervolume(const Points& pts, const Point& ref) {
  return pagmo::hypervolume(pts, false).compute(ref);
}

std::string population_problem(const std::string& algorithm, std::size_t dim, std::size_t nobj,
                               long size) {
  try {
    pagmo::algorithm a = make_algorithm(algorithm, nobj, size, 1u, false);
    pagmo::population pop(pagmo::problem(DryUdp{dim, nobj}),
                          static_cast<pagmo::population::size_type>(size), 1u);
    (void)a.evolve(pop);
  } catch (const std::exception& e) {
    return pagmo_what(e.what());
  }
  return "";
}

}  // namespace
}  // namespace fxsmc::tune_module

// The module's one entry point (core/module.hpp looks it up by this name).
extern "C" __attribute__((visibility("default"))) void fxsmc_pagmo_api_v1(
    fxsmc::tune_module::Api& out) {
  using namespace fxsmc::tune_module;
  out = Api{kAbi, &make, &random_points, &hypervolume, &population_problem};
}
