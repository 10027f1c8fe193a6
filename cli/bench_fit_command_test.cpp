// `posebench bench fit` through the real binary at its smallest: the keys of its results, ratios
// consistent with the times they come from, and bad input.
#include <gtest/gtest.h>

#include "cli/cli_testing.h"
#include "core/file.h"
#include "core/json.h"
#include "core/temp_dir.h"

namespace posebench::cli {
namespace {

using testing::Quote;
using testing::RunPosebenchCommand;

TEST(BenchFitCommand, WritesTheFitTimesAndTheMsigOverPartsRatio) {
  core::ScopedTempDir temp("posebench-bench-fit-test");
  const auto params = temp.path() / "forest.yaml";
  core::WriteFileAtomically(params,
                            "{num_trees: 1, max_depth: 4, pixels_per_image: 50, "
                            "candidate_features: 10, candidate_thresholds: 4, "
                            "repopulate_pixels_per_image: 50}\n");
  const auto path = temp.path() / "fit.json";
  const auto result = RunPosebenchCommand("--quiet bench fit --frames 1 --train-frames 4 " +
                                          std::string("--forest-params ") + Quote(params) +
                                          " --json " + Quote(path));
  ASSERT_EQ(result.exit_code, 0) << result.error;
  const core::Json r = core::ReadJsonFile(path);
  ASSERT_TRUE(r.contains("machine"));
  EXPECT_EQ(r.at("fit_threads").get<int>(), 1);
  for (const char* key : {"fit_ms_per_frame", "fit_icp_ms_per_frame"})
    EXPECT_GT(r.at(key).get<double>(), 0.0) << key;
  EXPECT_EQ(r.at("fitting").at("fit_ms_per_frame"), r.at("fit_ms_per_frame"));
  const core::Json& forests = r.at("forests");
  EXPECT_DOUBLE_EQ(r.at("msig_over_parts_train_time").get<double>(),
                   forests.at("msig_corr_train_s").get<double>() /
                       forests.at("vitruvian_parts_train_s").get<double>());
  EXPECT_EQ(forests.at("forest_params").at("max_depth").get<int>(), 4);

  core::WriteFileAtomically(params, "{max_depth: 4, typo: 1}\n");
  const auto bad = RunPosebenchCommand("--quiet bench fit --frames 1 --train-frames 4 " +
                                       std::string("--forest-params ") + Quote(params) +
                                       " --json " + Quote(temp.path() / "bad.json"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.error.find("typo"), std::string::npos) << bad.error;
}

}  // namespace
}  // namespace posebench::cli
