// `posebench bench correction` through the real binary at its smallest: the keys of its results
// (times are not checked: machines differ) and bad input.
#include <cmath>

#include <gtest/gtest.h>

#include "cli/cli_testing.h"
#include "core/json.h"
#include "core/temp_dir.h"

namespace posebench::cli {
namespace {

using testing::Quote;
using testing::RunPosebenchCommand;

TEST(BenchCorrectionCommand, WritesTheMillisecondsPerSkeletonOfEveryCorrector) {
  core::ScopedTempDir temp("posebench-bench-correction-test");
  const auto path = temp.path() / "correction.json";
  const auto result = RunPosebenchCommand(
      "--quiet bench correction --frames 4 --train-frames 40 --num-trees 2 --json " + Quote(path));
  ASSERT_EQ(result.exit_code, 0) << result.error;
  const core::Json r = core::ReadJsonFile(path);
  ASSERT_TRUE(r.contains("machine"));
  EXPECT_EQ(r.at("threads").get<int>(), 1);
  EXPECT_EQ(r.at("test_skeletons").get<int>(), 4);
  EXPECT_EQ(r.at("train_skeletons").get<int>(), 40);
  EXPECT_TRUE(r.at("data").contains("config"));
  for (const char* key : {"vmf_ms_per_skeleton", "rfr_ms_per_skeleton", "ksys_ms_per_skeleton",
                          "gdpm_ms_per_skeleton"})
    EXPECT_TRUE(r.at(key).is_number()) << key;
  for (const char* method : {"vmf_correction", "rfr_correction", "ksys_nn", "gdpm_correction"}) {
    const core::Json& m = r.at("methods").at(method);
    EXPECT_TRUE(std::isfinite(m.at("msJE").get<double>())) << method;
    if (m.at("params").contains("num_trees")) {
      EXPECT_EQ(m.at("params").at("num_trees").get<int>(), 2) << method;
    }
  }
  EXPECT_EQ(r.at("vmf_ms_per_skeleton"),
            r.at("methods").at("vmf_correction").at("ms_per_skeleton"));

  const auto bad = RunPosebenchCommand("--quiet bench correction --frames 0 --json " +
                                       Quote(temp.path() / "bad.json"));
  EXPECT_NE(bad.exit_code, 0);
}

}  // namespace
}  // namespace posebench::cli
