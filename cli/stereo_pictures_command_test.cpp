// `posebench stereo-pictures` through the real binary on a tiny human_stereo dataset and a tiny
// stereo_grid model: a sheet of one row per frame (cli/stereo_pictures_command.cpp's layout), the
// directions it prints, and its bad input.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/cli_testing.h"
#include "core/config.h"
#include "core/png.h"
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
using testing::RunPosebenchCommand;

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

// 40 px of frame numbers, 4 panels of 160 x 120 px 4 px apart; text lines of 15 px (scale 1)
// as the header and under every row, rows 4 px apart.
constexpr int kSheetWidth = 40 + 4 * 160 + 3 * 4;
int SheetHeight(int rows) {
  return 15 + rows * (120 + 15 + 4) - 4;
}

TEST(StereoPicturesCommand, DrawsOneRowPerFrameOfTheImagesSkeletonsAndDirections) {
  core::ScopedTempDir temp("posebench-stereo-pictures-test");
  const fs::path data = temp.path() / "stereo";
  const scenes::LoadedGenerator loaded = scenes::LoadGeneratorFromText(kStereoConfig, "s.yaml");
  scenes::GenerateOptions generate;
  generate.frames = loaded.frames;
  generate.progress.mode = core::ProgressMode::kSilent;
  scenes::GenerateDataset(*loaded.generator, data, generate);
  const methods::Method& method = methods::FindMethod("stereo_grid");
  const fs::path model = temp.path() / "grid.model";
  method.Train(data, method.ResolveParams(core::ParseYamlConfig(kParams, "params")), model, {});

  const fs::path sheet = temp.path() / "sheet.png";
  const std::string command =
      core::StrCat("--quiet stereo-pictures --method stereo_grid --model ", Quote(model),
                   " --dataset ", Quote(data), " --out ", Quote(sheet));
  const auto drawn = RunPosebenchCommand(command + " --frames 0,3,5");
  ASSERT_EQ(drawn.exit_code, 0) << drawn.error;
  EXPECT_THAT(drawn.output, HasSubstr("frame 3: predicted "));
  EXPECT_THAT(drawn.output, HasSubstr(", true "));
  const core::Image<uint8_t> png = core::ReadPng8(sheet);
  EXPECT_EQ(png.width(), kSheetWidth);
  EXPECT_EQ(png.height(), SheetHeight(3));
  EXPECT_EQ(png.channels(), 3);

  const auto bad_frame = RunPosebenchCommand(command + " --frames 6");
  EXPECT_EQ(bad_frame.exit_code, 2);
  EXPECT_THAT(bad_frame.error, HasSubstr("no frame 6"));
  const auto bad_method = RunPosebenchCommand(
      core::StrCat("--quiet stereo-pictures --method stereo_depthcmp --model ", Quote(model),
                   " --dataset ", Quote(data), " --out ", Quote(sheet)));
  EXPECT_EQ(bad_method.exit_code, 2);
  EXPECT_THAT(bad_method.error, HasSubstr("not a stereo_depthcmp model"));
  const auto not_stereo = RunPosebenchCommand(
      core::StrCat("--quiet stereo-pictures --method vitruvian_parts --model ", Quote(model),
                   " --dataset ", Quote(data), " --out ", Quote(sheet)));
  EXPECT_EQ(not_stereo.exit_code, 2);
  EXPECT_THAT(not_stereo.error, HasSubstr("not a stereo method"));
}

}  // namespace
}  // namespace posebench::cli
