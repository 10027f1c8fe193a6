// `posebench bench stereo` through the real binary at its smallest (the capsule body at 160 x 120,
// tiny forests): the keys of its results (times are not checked: machines differ) and bad input.
#include <string>

#include <gtest/gtest.h>

#include "cli/cli_testing.h"
#include "core/json.h"
#include "core/temp_dir.h"

namespace posebench::cli {
namespace {

using testing::Quote;
using testing::RunPosebenchCommand;

// As methods/stereo_grid_test.cpp's dataset and parameters: seconds under the sanitizers.
constexpr const char* kTinyScale =
    " --set body.model=capsule --set body.kernel_points=64 --set 'pose.clips=[bvh_01_01]'"
    " --set pose.perturbations_per_pose=0 --set camera.width=160 --set camera.height=120"
    " --set camera.distance_min_m=2.0 --set camera.distance_max_m=3.0 --set crop.probability=0.0"
    " --set clutter.max_boxes=0 --set stereo.baseline_m=0.2 --set stereo.num_disparities=32"
    " --params '{num_clusters: 2, kmeans_restarts: 3, pixels_per_image: 40, predict_pixels: 60,"
    " stage1_trees: 2, stage1_depth: 6, stage2_trees: 1, stage2_depth: 4, candidate_features: 10,"
    " candidate_thresholds: 5, leaf_reservoir: 16}'";

TEST(BenchStereoCommand, WritesTheFramesPerSecondOfBothStereoMethods) {
  core::ScopedTempDir temp("posebench-bench-stereo-test");
  const auto path = temp.path() / "stereo.json";
  const auto result = RunPosebenchCommand(
      std::string("--quiet bench stereo --frames 3 --train-frames 6 --passes 1") + kTinyScale +
      " --json " + Quote(path));
  ASSERT_EQ(result.exit_code, 0) << result.error;
  const core::Json r = core::ReadJsonFile(path);
  ASSERT_TRUE(r.contains("machine"));
  EXPECT_EQ(r.at("threads").get<int>(), 2);
  EXPECT_EQ(r.at("frames").get<int>(), 3);
  EXPECT_EQ(r.at("train_frames").get<int>(), 6);
  EXPECT_EQ(r.at("resolution").at("width").get<int>(), 160);
  EXPECT_EQ(r.at("resolution").at("height").get<int>(), 120);
  for (const char* key : {"stereo_grid_fps", "stereo_grid_fps_with_io", "stereo_depthcmp_fps",
                          "stereo_depthcmp_fps_with_io", "read_fps"})
    EXPECT_TRUE(r.at(key).is_number()) << key;
  for (const char* method : {"stereo_grid", "stereo_depthcmp"}) {
    const core::Json& m = r.at("methods").at(method);
    EXPECT_TRUE(m.at("train_s").is_number()) << method;
    EXPECT_EQ(m.at("params").at("num_clusters").get<int>(), 2) << method;
  }
  EXPECT_EQ(r.at("ratios").at("threads").get<int>(), 2);

  const auto bad = RunPosebenchCommand("--quiet bench stereo --frames 0 --json " +
                                       Quote(temp.path() / "bad.json"));
  EXPECT_NE(bad.exit_code, 0);
}

}  // namespace
}  // namespace posebench::cli
