// fxsmc simulate streams timeseries.csv (io/output.hpp CsvStreamSink, study/run.hpp
// run_to_folder): the file equals the one formatted from the stored log, byte for byte; a stop
// request leaves nothing behind, a run whose g broke eq. (8) keeps its partial, marked output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fxsmc/core/error.hpp"
#include "fxsmc/io/config.hpp"
#include "fxsmc/io/output.hpp"
#include "fxsmc/study/run.hpp"

namespace fxsmc {
namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("fxsmc-streaming-" + name);
  fs::remove_all(p);
  return p;
}

struct Case {
  const char* name;
  const char* config;
  std::vector<std::string> sets;
};

class StreamedCsv : public ::testing::TestWithParam<Case> {};

TEST_P(StreamedCsv, EqualsTheCsvOfTheStoredLog) {
  const RunConfig cfg =
      load_config(std::string(FXSMC_SOURCE_DIR) + "/" + GetParam().config, GetParam().sets);
  const std::string tag = std::string("csv-") + GetParam().name;
  const fs::path out = fresh(tag) / "nested" / "run";
  const RunOutput streamed = run_to_folder(cfg, out.string());
  const RunOutput stored = run(cfg);
  const bool oracle = cfg.controller.derivatives == DerivativeSource::kOracle;
  EXPECT_EQ(slurp(out / "timeseries.csv"),
            timeseries_csv(stored.sim.log, cfg.output.decimation, oracle, stored.sim.status));
  EXPECT_EQ(slurp(out / "metrics.json"), run_json_text(cfg, stored) + "\n");
  EXPECT_TRUE(streamed.sim.log.empty());  // nothing stored
  EXPECT_TRUE(is_fxsmc_output_dir(out.string()));
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
  }
  fs::remove_all(fresh(tag));
}

INSTANTIATE_TEST_SUITE_P(
    Configs, StreamedCsv,
    ::testing::Values(
        Case{"paper", "configs/paper/ffsmc.toml", {"simulation.t_final=1"}},
        // every 7th row, and the bad last row (t = 0.24 s is not on that stride)
        Case{"diverged_every7", "configs/examples/unstable.toml", {"output.decimation=7"}},
        Case{"diverged", "configs/examples/unstable.toml", {}},
        Case{"sampled_every3",
             "configs/robustness/ffsmc_levant_sampled.toml",
             {"simulation.t_final=0.5", "output.decimation=3"}}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

TEST(StreamedCsv, StopRequestLeavesNoFolder) {
  const RunConfig cfg =
      load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/paper/ffsmc.toml", {});
  const fs::path top = fresh("stop");
  StopSource stop;
  stop.request(SIGINT);
  EXPECT_TRUE(run_to_folder(cfg, (top / "a" / "b").string(), &stop).sim.status.interrupted());
  EXPECT_FALSE(fs::exists(top));
}

// The one finishing rule: a g-failure is written like a divergence, marked with its own status.
TEST(StreamedCsv, BrokenEq8KeepsThePartialRunMarkedGFailure) {
  const RunConfig cfg =
      load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/examples/manipulator_expression.toml",
                  {"plant.g=\"1 - t\"", "simulation.t_final=2"});
  const fs::path top = fresh("g");
  const RunOutput r = run_to_folder(cfg, (top / "run").string());
  ASSERT_EQ(r.sim.status.word(), "g-failure");
  const nlohmann::json m = nlohmann::json::parse(slurp(top / "run" / "metrics.json"));
  EXPECT_EQ(m["status"], "g-failure");
  EXPECT_EQ(m["partial"], true);
  EXPECT_EQ(m["stopped"]["status"], "g-failure");
  EXPECT_DOUBLE_EQ(m["stopped"]["t"].get<double>(), r.sim.status.t);
  EXPECT_FALSE(m.contains("diverged"));
  EXPECT_TRUE(m["convergence"]["e1"].is_null());  // no convergence time for a cut-short run
  // The CSV ends with the last sample before the stop (g <= g_min at t_stop is never logged).
  const std::string csv = slurp(top / "run" / "timeseries.csv");
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_LT(std::stod(last), r.sim.status.t);
  EXPECT_NEAR(std::stod(last), r.sim.status.t - cfg.sim.step, 1e-12);
  fs::remove_all(top);
}

}  // namespace
}  // namespace fxsmc
