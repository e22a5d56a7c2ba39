// muParser's bulk mode against one Eval() per lane (issue 14, item 3): the batch engine evaluates
// an expression plant lane by lane (plant/lane_plants.hpp). muParser can evaluate an expression
// over arrays of variables at once (Parser::Eval(results, n)); Debian's build runs that loop
// element by element under OpenMP, so it is not SIMD. This measures whether it helps at the batch
// sizes the engine has (4, 8, 16 lanes) and beyond, on the paper's d(t, x) of eq. (35) and f of
// eq. (33) as configs/examples/manipulator_expression.toml writes them. docs/performance.md.
#include <benchmark/benchmark.h>
#include <muParser.h>

#include <array>
#include <cstddef>
#include <vector>

namespace {

constexpr const char* kD = "0.1*sqrt(x1^2 + x2^2) + 0.1*sin(10*t)";  // eq. (35)
constexpr const char* kF = "-(B/J)*x2 - (MGL/J)*sin(x1)";            // eq. (33)

void define_constants(mu::Parser& p) {
  p.DefineConst("J", 1.0);
  p.DefineConst("B", 2.0);
  p.DefineConst("MGL", 10.0);
}

/// n lanes' x1, x2, t.
std::array<std::vector<double>, 3> lane_inputs(std::size_t n) {
  std::array<std::vector<double>, 3> v{std::vector<double>(n), std::vector<double>(n),
                                       std::vector<double>(n, 0.3)};
  for (std::size_t i = 0; i < n; ++i) {
    v[0][i] = 0.1 * static_cast<double>(i);
    v[1][i] = -0.05 * static_cast<double>(i);
  }
  return v;
}

/// One Eval() per lane with scalar variables: what LanePlants does.
void BM_MuParserPerLane(benchmark::State& st, const char* expr) {
  const auto n = static_cast<std::size_t>(st.range(0));
  auto [x1, x2, t] = lane_inputs(n);
  std::vector<double> out(n);
  double a = 0.0, b = 0.0, c = 0.0;
  mu::Parser p;
  define_constants(p);
  p.DefineVar("x1", &a);
  p.DefineVar("x2", &b);
  p.DefineVar("t", &c);
  p.SetExpr(expr);
  (void)p.Eval();
  for (auto _ : st) {
    for (std::size_t i = 0; i < n; ++i) {
      a = x1[i];
      b = x2[i];
      c = t[i];
      out[i] = p.Eval();
    }
    benchmark::DoNotOptimize(out.data());
  }
  st.counters["ns_per_lane"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}

/// muParser's bulk mode: the variables are arrays of n, one Eval(results, n).
void BM_MuParserBulk(benchmark::State& st, const char* expr) {
  const auto n = static_cast<std::size_t>(st.range(0));
  auto [x1, x2, t] = lane_inputs(n);
  std::vector<double> out(n);
  mu::Parser p;
  define_constants(p);
  p.DefineVar("x1", x1.data());
  p.DefineVar("x2", x2.data());
  p.DefineVar("t", t.data());
  p.SetExpr(expr);
  (void)p.Eval();
  for (auto _ : st) {
    p.Eval(out.data(), static_cast<int>(n));
    benchmark::DoNotOptimize(out.data());
  }
  st.counters["ns_per_lane"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK_CAPTURE(BM_MuParserPerLane, d_eq35, kD)->Arg(4)->Arg(8)->Arg(16)->Arg(1024);
BENCHMARK_CAPTURE(BM_MuParserBulk, d_eq35, kD)->Arg(4)->Arg(8)->Arg(16)->Arg(1024);
BENCHMARK_CAPTURE(BM_MuParserPerLane, f_eq33, kF)->Arg(4)->Arg(8)->Arg(16)->Arg(1024);
BENCHMARK_CAPTURE(BM_MuParserBulk, f_eq33, kF)->Arg(4)->Arg(8)->Arg(16)->Arg(1024);

BENCHMARK_MAIN();
