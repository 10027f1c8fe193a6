// `posebench fit-pictures` through the real binary on a tiny capsule dataset: a sheet of one row
// per frame and three panels, and its bad input.
#include <gtest/gtest.h>

#include "cli/cli_testing.h"
#include "core/file.h"
#include "core/png.h"
#include "core/temp_dir.h"

namespace posebench::cli {
namespace {

using testing::Quote;
using testing::RunPosebenchCommand;

constexpr std::string_view kTinyConfig = R"(kind: human_depth
seed: 1
frames: 4
body: {model: capsule, kernel_points: 64, shapes: [3, 7, 12]}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 64, height: 48, distance_min_m: 2.0, distance_max_m: 3.0}
output: {correspondences: true}
)";

TEST(FitPicturesCommand, DrawsARowOfThreePanelsPerFrameAndRefusesBadInput) {
  core::ScopedTempDir temp("posebench-fit-pictures-test");
  core::WriteFileAtomically(temp.path() / "tiny.yaml", kTinyConfig);
  core::WriteFileAtomically(temp.path() / "params.yaml",
                            "{num_trees: 1, max_depth: 5, pixels_per_image: 60, "
                            "candidate_features: 10, candidate_thresholds: 4, "
                            "repopulate_pixels_per_image: 100, icp_iterations: 1, "
                            "fit_max_iterations: 30}\n");
  const std::string data = Quote(temp.path() / "data");
  const std::string model = Quote(temp.path() / "fit.model");
  ASSERT_EQ(
      RunPosebenchCommand("--quiet generate " + Quote(temp.path() / "tiny.yaml") + " --out " + data)
          .exit_code,
      0);
  const auto trained =
      RunPosebenchCommand("--quiet train --method msig_corr_fit --dataset " + data + " --params " +
                          Quote(temp.path() / "params.yaml") + " --out " + model);
  ASSERT_EQ(trained.exit_code, 0) << trained.error;
  const auto sheet = temp.path() / "sheet.png";
  const std::string command =
      "--quiet fit-pictures --model " + model + " --dataset " + data + " --out " + Quote(sheet);
  const auto drawn = RunPosebenchCommand(command + " --method msig_corr_fit --frames 0,2");
  ASSERT_EQ(drawn.exit_code, 0) << drawn.error;
  const core::Image<uint8_t> png = core::ReadPng8(sheet);
  EXPECT_EQ(png.width(), 3 * 64 + 2 * 4);
  EXPECT_EQ(png.height(), 2 * 48 + 4);
  EXPECT_EQ(png.channels(), 3);

  const auto wrong_method = RunPosebenchCommand(command + " --method msig_corr --frames 0");
  EXPECT_EQ(wrong_method.exit_code, 2);
  EXPECT_NE(wrong_method.error.find("--method"), std::string::npos) << wrong_method.error;
  const auto wrong_frame = RunPosebenchCommand(command + " --method msig_corr_fit --frames 9");
  EXPECT_EQ(wrong_frame.exit_code, 2);
  EXPECT_NE(wrong_frame.error.find("no frame 9"), std::string::npos) << wrong_frame.error;
  const auto wrong_model = RunPosebenchCommand(command + " --method vitruvian_parts_fit");
  EXPECT_EQ(wrong_model.exit_code, 2);
}

}  // namespace
}  // namespace posebench::cli
