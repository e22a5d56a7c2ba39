// A metric added in a test build touches one table row (issue 28). The library's indexes are the
// rows of FXSMC_METRIC_ROWS (metrics/metric_table.hpp): each row generates its Metrics field,
// its kMetricTable entry and the accumulator's integrand or tracked error, and metrics_json and
// sweep_columns walk the table of the value struct they are given. Adding a library index is
// that one row. A test cannot add it to the compiled library, so here the row (the IAE of x1
// itself) extends the list for a second value struct, TestMetrics: it derives from Metrics and
// declares the row's field, FXSMC_METRIC_TABLE builds its table, MetricTableOf names it, and
// the accumulator (accumulator_impl.hpp, instantiated here for TestMetrics), metrics_json and
// sweep_columns run unchanged: the new index comes out of each, and every library index is the
// same, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fxsmc/io/config.hpp"
#include "fxsmc/io/json.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/metrics/accumulator_impl.hpp"
#include "fxsmc/metrics/metric_table.hpp"
#include "fxsmc/study/run.hpp"
#include "fxsmc/study/sweep.hpp"

// The one row.
#define FXSMC_TEST_EXTRA_ROW(X)                                                           \
  X(IAE_x1, kIntegral, "IAE_x1", "eq. (29) form: ∫ |x1| dt", "rad s", "", "", -1, -1, -1, \
    std::abs(s.x1))
#define FXSMC_TEST_ROWS(X) FXSMC_METRIC_ROWS(X) FXSMC_TEST_EXTRA_ROW(X)

namespace fxsmc {
namespace {
struct TestMetrics : Metrics {
  FXSMC_TEST_EXTRA_ROW(FXSMC_METRIC_FIELD)
};
constexpr auto kTestTable = FXSMC_METRIC_TABLE(TestMetrics, FXSMC_TEST_ROWS);
}  // namespace

template <>
struct MetricTableOf<TestMetrics> {
  static constexpr const auto& rows = kTestTable;
};

namespace {

const std::string kSrc = FXSMC_SOURCE_DIR;

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Both {
  Metrics lib;
  TestMetrics ext;
  std::vector<Signals> log;
  double step{0.0};
};

Both accumulate_both() {
  const RunConfig cfg = load_config(kSrc + "/configs/paper/ffsmc.toml", {"simulation.t_final=2"});
  RunOutput r = run(cfg);
  MetricsAccumulator lib(r.sim.step, cfg.metrics);
  BasicMetricsAccumulator<TestMetrics> ext(r.sim.step, cfg.metrics);
  for (const Signals& s : r.sim.log) {
    lib.add(s);
    ext.add(s);
  }
  return {lib.finish(), ext.finish(), std::move(r.sim.log), r.sim.step};
}

TEST(MetricTable, OneRowAddsAnIndexToTheAccumulator) {
  const Both b = accumulate_both();
  ASSERT_GT(b.log.size(), 100u);
  // eq. (29) by hand: trapezoid over the samples.
  double ref = 0.0;
  for (std::size_t k = 0; k < b.log.size(); ++k) {
    const double w = k == 0 || k + 1 == b.log.size() ? 0.5 : 1.0;
    ref += w * std::abs(b.log[k].x1);
  }
  ref *= b.step;
  EXPECT_GT(b.ext.IAE_x1, 0.0);
  EXPECT_NEAR(b.ext.IAE_x1, ref, 1e-12 * ref);
  // The library's indexes are untouched by the extra row.
  for (const MetricDef& d : kMetricTable) {
    const std::optional<double> x = d.get(b.lib), y = d.get(b.ext);
    ASSERT_EQ(x.has_value(), y.has_value()) << d.name;
    if (x) {
      EXPECT_TRUE(same(*x, *y)) << d.name << ": " << *x << " vs " << *y;
    }
  }
  EXPECT_EQ(kTestTable.size(), kMetricTable.size() + 1);
}

TEST(MetricTable, OneRowAddsAnIndexToMetricsJson) {
  const Both b = accumulate_both();
  nlohmann::json j = metrics_json(b.ext);
  ASSERT_TRUE(j.contains("IAE_x1"));
  EXPECT_TRUE(same(j["IAE_x1"].get<double>(), b.ext.IAE_x1));
  j.erase("IAE_x1");
  EXPECT_EQ(j, metrics_json(b.lib));
}

TEST(MetricTable, OneRowAddsASweepColumn) {
  const SweepSpec one = parse_sweep_spec(
      "base = \"configs/paper/ffsmc.toml\"\n[grid]\nmethod = [\"ffsmc\", \"ftsmc\"]\n", "inline",
      kSrc);
  // The row follows the list's last row (conv_xi), before the chattering indexes.
  std::vector<std::string> want = sweep_columns(one);
  want.insert(std::find(want.begin(), want.end(), "tv_u"), "IAE_x1");
  EXPECT_EQ(sweep_columns<TestMetrics>(one), want);
  // Per joint for a two-link base.
  const SweepSpec two =
      parse_sweep_spec("base = \"configs/examples/two_link.toml\"\n", "inline", kSrc);
  const std::vector<std::string> cols = sweep_columns<TestMetrics>(two);
  EXPECT_EQ(cols.size(), sweep_columns(two).size() + 2);
  EXPECT_NE(std::find(cols.begin(), cols.end(), "IAE_x1_1"), cols.end());
  EXPECT_NE(std::find(cols.begin(), cols.end(), "IAE_x1_2"), cols.end());
}

}  // namespace
}  // namespace fxsmc
