// `posebench skeleton-pictures` through the real binary on tiny skeleton_pairs and human_depth
// datasets: a sheet of one row per frame and one column per source, the sum of joint errors it
// prints (zero for the ground truth given back as a prediction), and its bad input.
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "cli/cli_testing.h"
#include "core/file.h"
#include "core/png.h"
#include "core/temp_dir.h"

namespace posebench::cli {
namespace {

using testing::Quote;
using testing::RunPosebenchCommand;

constexpr std::string_view kPairsConfig = R"(kind: skeleton_pairs
seed: 3
frames: 12
camera: {width: 80, height: 60}
motion: {clips: [bvh_01_01], frame_stride: 8, sequence_frames: 4}
output: {write_depth: false}
)";

constexpr std::string_view kDepthConfig = R"(kind: human_depth
seed: 1
frames: 3
body: {model: capsule, kernel_points: 64, shapes: [3]}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0}
camera: {width: 64, height: 48, distance_min_m: 2.0, distance_max_m: 3.0}
)";

// The sheet's size for `rows` frames and `columns` sources (cli/skeleton_pictures_command.cpp's
// layout: 64 px of frame numbers, 170 x 230 px panels plus 20 px of sJE, 6 px gaps, 24 px labels).
int SheetWidth(int columns, int views) {
  return 64 + columns * (views * 170 + 6);
}
int SheetHeight(int rows) {
  return 24 + rows * (230 + 20 + 6);
}

// Generates the dataset of `config` in temp/name and exports its ground truth for `task` to
// temp/name.jsonl; returns the two paths, quoted for a command line.
std::pair<std::string, std::string> GenerateWithTruth(const core::ScopedTempDir& temp,
                                                      const std::string& name,
                                                      std::string_view config,
                                                      const std::string& task) {
  core::WriteFileAtomically(temp.path() / (name + ".yaml"), config);
  const std::string data = Quote(temp.path() / name), gt = Quote(temp.path() / (name + ".jsonl"));
  EXPECT_EQ(RunPosebenchCommand("--quiet generate " + Quote(temp.path() / (name + ".yaml")) +
                                " --out " + data)
                .exit_code,
            0);
  EXPECT_EQ(RunPosebenchCommand("--quiet export-gt --task " + task + " --dataset " + data +
                                " --out " + gt)
                .exit_code,
            0);
  return {data, gt};
}

TEST(SkeletonPicturesCommand, DrawsTheTruthAndEachPredictionPerFrameOfSkeletonPairs) {
  core::ScopedTempDir temp("posebench-skeleton-pictures-test");
  const auto [data, gt] = GenerateWithTruth(temp, "pairs", kPairsConfig, "skeleton_correction");
  const std::string es = Quote(temp.path() / "es.jsonl");
  const std::string model = Quote(temp.path() / "sim.model");
  ASSERT_EQ(RunPosebenchCommand("--quiet train --method skeleton_simulator --dataset " + data +
                                " --out " + model)
                .exit_code,
            0);
  ASSERT_EQ(RunPosebenchCommand("--quiet predict --method skeleton_simulator --model " + model +
                                " --dataset " + data + " --out " + es)
                .exit_code,
            0);
  const auto sheet = temp.path() / "sheet.png";
  const std::string command =
      "--quiet skeleton-pictures --dataset " + data + " --out " + Quote(sheet);
  const auto drawn = RunPosebenchCommand(command + " --predictions ES=" + es +
                                         " --predictions TRUTH=" + gt + " --frames 0,5,9");
  ASSERT_EQ(drawn.exit_code, 0) << drawn.error;
  EXPECT_NE(drawn.output.find("frame 5, ES sJE "), std::string::npos) << drawn.output;
  EXPECT_NE(drawn.output.find("TRUTH sJE 0.000"), std::string::npos) << drawn.output;
  core::Image<uint8_t> png = core::ReadPng8(sheet);
  EXPECT_EQ(png.width(), SheetWidth(3, 1));
  EXPECT_EQ(png.height(), SheetHeight(3));
  EXPECT_EQ(png.channels(), 3);

  ASSERT_EQ(RunPosebenchCommand(command + " --predictions ES=" + es + " --side-view").exit_code, 0);
  png = core::ReadPng8(sheet);
  EXPECT_EQ(png.width(), SheetWidth(2, 2));
  EXPECT_EQ(png.height(), SheetHeight(1));

  const auto bad_spec = RunPosebenchCommand(command + " --predictions " + es);
  EXPECT_EQ(bad_spec.exit_code, 2);
  EXPECT_NE(bad_spec.error.find("LABEL=FILE"), std::string::npos) << bad_spec.error;
  const auto bad_frame = RunPosebenchCommand(command + " --frames 12");
  EXPECT_EQ(bad_frame.exit_code, 2);
  EXPECT_NE(bad_frame.error.find("no frame 12"), std::string::npos) << bad_frame.error;
}

TEST(SkeletonPicturesCommand, ReadsTheTruthOfHumanDepthDatasets) {
  core::ScopedTempDir temp("posebench-skeleton-pictures-test");
  const auto [data, gt] = GenerateWithTruth(temp, "depth", kDepthConfig, "human_joints");
  const auto sheet = temp.path() / "sheet.png";
  const auto drawn =
      RunPosebenchCommand("--quiet skeleton-pictures --dataset " + data +
                          " --predictions GT=" + gt + " --frames 0,2 --out " + Quote(sheet));
  ASSERT_EQ(drawn.exit_code, 0) << drawn.error;
  EXPECT_NE(drawn.output.find("frame 2, GT sJE 0.000"), std::string::npos) << drawn.output;
  const core::Image<uint8_t> png = core::ReadPng8(sheet);
  EXPECT_EQ(png.width(), SheetWidth(2, 1));
  EXPECT_EQ(png.height(), SheetHeight(2));
}

}  // namespace
}  // namespace posebench::cli
