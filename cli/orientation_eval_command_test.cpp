// `posebench predict --task human_orientation` and `posebench eval --task human_orientation`
// through the real binary on a tiny human_stereo dataset: the metric keys of the JSON are the
// contract, and bad files exit 2 with one line naming the file and line.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/cli_testing.h"
#include "core/config.h"
#include "core/file.h"
#include "core/json.h"
#include "core/progress.h"
#include "core/strings.h"
#include "core/temp_dir.h"
#include "methods/method.h"
#include "scenes/generators.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::Quote;

// As methods/stereo_grid_test.cpp's: seconds under the sanitizers.
constexpr const char* kStereoConfig = R"(kind: human_stereo
seed: 5
frames: 6
body: {model: capsule, kernel_points: 64}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 160, height: 120, distance_min_m: 2.0, distance_max_m: 3.0}
crop: {probability: 0.0}
clutter: {max_boxes: 0}
stereo: {baseline_m: 0.2, num_disparities: 32}
)";

constexpr const char* kParams =
    "{num_clusters: 2, kmeans_restarts: 3, pixels_per_image: 40, predict_pixels: 60, "
    "stage1_trees: 2, stage1_depth: 6, stage2_trees: 1, stage2_depth: 4, candidate_features: 10, "
    "candidate_thresholds: 5, leaf_reservoir: 16}";

TEST(OrientationEvalCommand, PredictsAndScoresTheTaskAndBadFilesExitTwo) {
  core::ScopedTempDir temp("posebench-orientation-eval-test");
  const fs::path data = temp.path() / "stereo";
  const scenes::LoadedGenerator loaded = scenes::LoadGeneratorFromText(kStereoConfig, "s.yaml");
  scenes::GenerateOptions generate;
  generate.frames = loaded.frames;
  generate.progress.mode = core::ProgressMode::kSilent;
  scenes::GenerateDataset(*loaded.generator, data, generate);
  const methods::Method& method = methods::FindMethod("stereo_grid");
  const fs::path model = temp.path() / "grid.model";
  method.Train(data, method.ResolveParams(core::ParseYamlConfig(kParams, "params")), model, {});

  const fs::path predictions = temp.path() / "o.jsonl";
  testing::CliResult r = testing::RunPosebenchCommand(
      core::StrCat("--quiet predict --method stereo_grid --task human_orientation --model ",
                   Quote(model), " --dataset ", Quote(data), " --out ", Quote(predictions)));
  ASSERT_EQ(r.exit_code, 0) << r.error;
  const fs::path json = temp.path() / "eval.json";
  r = testing::RunPosebenchCommand(core::StrCat("--quiet eval --task human_orientation --dataset ",
                                                Quote(data), " --predictions ", Quote(predictions),
                                                " --json ", Quote(json)));
  ASSERT_EQ(r.exit_code, 0) << r.error;
  EXPECT_THAT(r.output, HasSubstr("| orientation_acc |"));
  const core::Json eval = core::ReadJsonFile(json);
  EXPECT_EQ(eval.at("task"), "human_orientation");
  EXPECT_EQ(eval.at("frames"), 6);
  for (const char* metric : {"orientation_acc", "direction8_acc"}) {
    const core::Json& m = eval.at("metrics").at(metric);
    for (const char* key : {"value", "ci_low", "ci_high"})
      EXPECT_TRUE(m.at(key).is_number()) << metric << " " << key;
  }
  EXPECT_EQ(eval.at("details").at("direction8_confusion").at("classes").size(), 8u);

  // A frame dropped, an unknown direction: exit 2, one line naming the file (and line).
  std::string text = core::ReadFileToString(predictions);
  const std::string without_last = text.substr(0, text.rfind('\n', text.size() - 2) + 1);
  core::WriteFileAtomically(temp.path() / "short.jsonl", without_last);
  r = testing::RunPosebenchCommand(core::StrCat("--quiet eval --task human_orientation --dataset ",
                                                Quote(data), " --predictions ",
                                                Quote(temp.path() / "short.jsonl")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.error,
              HasSubstr((temp.path() / "short.jsonl").string() + ": frame 5 has no prediction"));
  EXPECT_EQ(r.error.find('\n'), r.error.size() - 1) << r.error;
  const size_t at = text.find("\"direction8\":\"");
  text.insert(at + 14, "up-");
  core::WriteFileAtomically(temp.path() / "name.jsonl", text);
  r = testing::RunPosebenchCommand(core::StrCat("--quiet eval --task human_orientation --dataset ",
                                                Quote(data), " --predictions ",
                                                Quote(temp.path() / "name.jsonl")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.error, HasSubstr((temp.path() / "name.jsonl").string() + ":2: direction8"));
  // No ground truth to export.
  r = testing::RunPosebenchCommand(
      core::StrCat("--quiet export-gt --task human_orientation --dataset ", Quote(data), " --out ",
                   Quote(temp.path() / "gt.jsonl")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.error, HasSubstr("human_orientation has no ground-truth file"));
}

}  // namespace
}  // namespace posebench::cli
