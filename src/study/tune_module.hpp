// The interface between libfxsmc (src/study/tune_opt.cpp) and the pagmo module fxsmc_pagmo.so
// (src/study/tune_pagmo_module.cpp), loaded on first use (core/module.hpp). Both are built by the
// same compiler in the same build: C++ types cross the boundary; kAbi guards the rest.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fxsmc::tune_module {

inline constexpr int kAbi = 2;
inline constexpr const char* kName = "fxsmc_pagmo";
inline constexpr const char* kEntry = "fxsmc_pagmo_api_v1";

using Point = std::vector<double>;
using Points = std::vector<Point>;
/// Evaluates a batch of decision vectors: one row of penalised objectives per point, in order.
using Batch = std::function<Points(const Points&)>;
/// Evaluates a batch ahead of need: the points a generation will ask for, found by a dry run of
/// that generation (its answers are then looked up, not computed one at a time). Empty: none.
using Prefetch = std::function<void(const Points&)>;

/// One pagmo algorithm and its population on the tune's box-bounded problem.
class Optimiser {
 public:
  Optimiser() = default;
  Optimiser(const Optimiser&) = delete;
  Optimiser& operator=(const Optimiser&) = delete;
  Optimiser(Optimiser&&) = delete;
  Optimiser& operator=(Optimiser&&) = delete;
  virtual ~Optimiser() = default;
  /// The first population: `size` points from pagmo's initialisation (seed), evaluated in one
  /// batch.
  virtual void initial(long size, unsigned seed) = 0;
  /// One generation (pagmo's evolve()). cmaes and sade (no batch evaluator in pagmo 2.18: they
  /// ask for one fitness at a time) first run the generation on a copy of themselves (same random
  /// engine) whose problem only records the points, hand them to the Prefetch in one batch, then
  /// run the real generation. moead asks one at a time (its later points depend on the earlier
  /// points' fitness, src/study/tune_pagmo_module.cpp).
  virtual void evolve() = 0;
  [[nodiscard]] virtual Points x() const = 0;
  [[nodiscard]] virtual Points f() const = 0;
  /// The algorithm's state (random engine, CMA-ES's covariance, ...) as a Boost text archive.
  [[nodiscard]] virtual std::string save() const = 0;
  /// Back to a checkpoint: the saved algorithm and its population (x, f).
  virtual void restore(const std::string& state, const Points& x, const Points& f,
                       unsigned seed) = 0;
};

struct Api {
  int abi{0};
  /// The optimiser of `algorithm` (nsga2, moead, cmaes, pso, sade) with its own seed.
  std::unique_ptr<Optimiser> (*make)(const std::string& algorithm, std::size_t nobj, long pop,
                                     unsigned seed, const Point& lb, const Point& ub, Batch batch,
                                     Prefetch prefetch){nullptr};
  /// `total` points of pagmo's uniform initialisation (random_decision_vector, std::mt19937).
  Points (*random_points)(const Point& lb, const Point& ub, std::size_t total,
                          unsigned seed){nullptr};
  /// The hypervolume of `pts` against `ref` (pagmo::hypervolume).
  double (*hypervolume)(const Points& pts, const Point& ref){nullptr};
  /// "" when `algorithm` accepts a population of `size` (dim variables, nobj objectives), else
  /// pagmo's reason (a dry run on a constant problem).
  std::string (*population_problem)(const std::string& algorithm, std::size_t dim, std::size_t nobj,
                                    long size){nullptr};
};

using ApiFn = void (*)(Api& out);

}  // namespace fxsmc::tune_module
