// fxsmc simulate streams timeseries.csv (io/output.hpp CsvStreamSink, study/run.hpp
// run_to_folder): the file equals the one formatted from the stored log, byte for byte, and a run
// that ends without output (stop request, eq. 8 broken) leaves nothing behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
  EXPECT_EQ(slurp(out / "metrics.json"), run_json(cfg, stored).dump(2) + "\n");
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
  EXPECT_THROW((void)run_to_folder(cfg, (top / "a" / "b").string(), &stop), Interrupted);
  EXPECT_FALSE(fs::exists(top));
}

TEST(StreamedCsv, BrokenEq8LeavesNoFolderAndNamesPlantG) {
  const RunConfig cfg =
      load_config(std::string(FXSMC_SOURCE_DIR) + "/configs/examples/manipulator_expression.toml",
                  {"plant.g=\"1 - t\"", "simulation.t_final=2"});
  const fs::path top = fresh("g");
  EXPECT_THAT([&] { (void)run_to_folder(cfg, (top / "run").string()); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr("plant.g")));
  EXPECT_FALSE(fs::exists(top));
}

}  // namespace
}  // namespace fxsmc
