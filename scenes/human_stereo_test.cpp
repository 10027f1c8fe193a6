#include "scenes/human_stereo.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"
#include "scenes/dataset.h"
#include "scenes/generators.h"
#include "scenes/human_dataset.h"

namespace posebench::scenes {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr std::string_view kTinyConfig = R"(kind: human_stereo
seed: 5
frames: 3
body: {model: capsule, kernel_points: 64}
pose: {clips: [bvh_01_01], perturbations_per_pose: 0, min_mean_joint_distance_m: 0.3}
camera: {width: 160, height: 120, distance_min_m: 2.0, distance_max_m: 3.0}
crop: {probability: 0.0}
clutter: {max_boxes: 1, probability: 0.5}
stereo: {baseline_m: 0.2, num_disparities: 32}
)";

const FrameGenerator& TinyGenerator() {
  static const LoadedGenerator loaded = LoadGeneratorFromText(kTinyConfig, "tiny.yaml");
  return *loaded.generator;
}

GenerateOptions Options(int64_t frames) {
  GenerateOptions options;
  options.frames = frames;
  options.progress.mode = core::ProgressMode::kSilent;
  return options;
}

std::string BadInputMessage(std::string_view yaml) {
  try {
    LoadGeneratorFromText(yaml, "bad.yaml");
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << yaml;
  return "";
}

TEST(HumanStereo, DisparityDepthAndMasksAgreeWithTheGroundTruth) {
  core::ScopedTempDir dir;
  core::SetDefaultThreadCount(2);
  GenerateDataset(TinyGenerator(), dir / "d", Options(3));
  const HumanDataset data = HumanDataset::Open(dir / "d");
  ASSERT_TRUE(data.stereo());
  int64_t body = 0, matched = 0, close = 0, mask_and = 0, mask_or = 0;
  for (int64_t k = 0; k < 3; ++k) {
    HumanFrameBuffers all;
    all.stereo = true;
    const HumanFrame f = data.Read(k, all);
    ASSERT_EQ(f.left_rgb.channels(), 3);
    ASSERT_EQ(f.right_rgb.width(), 160);
    EXPECT_DOUBLE_EQ(f.baseline_m, 0.2);
    const double fb = f.camera.intrinsics.fx * f.baseline_m;
    for (int y = 0; y < 120; ++y) {
      for (int x = 0; x < 160; ++x) {
        const float z = f.gt_depth_m(x, y);
        // GT disparity is d = fx b / z (core/camera.h StereoRig) on the GT depth.
        if (z > 0.0f) {
          EXPECT_NEAR(f.gt_disparity_px(x, y), fb / z, 1e-4 * fb / z);
        } else {
          EXPECT_EQ(f.gt_disparity_px(x, y), 0.0f);
        }
        // SGBM depth is fx b / SGBM disparity where valid.
        if (f.disparity_px(x, y) > 0.0f) {
          EXPECT_NEAR(f.depth_m(x, y), fb / f.disparity_px(x, y), 1e-4 * f.depth_m(x, y));
        }
        mask_and += f.mask(x, y) && f.gt_mask(x, y);
        mask_or += f.mask(x, y) || f.gt_mask(x, y);
        if (!f.gt_mask(x, y)) continue;
        ++body;
        if (f.depth_m(x, y) <= 0.0f) continue;
        ++matched;
        close += std::abs(f.depth_m(x, y) - z) < 0.1 * z;
      }
    }
  }
  ASSERT_GT(body, 500);
  EXPECT_GT(matched, body / 2);        // SGBM finds most of the textured body...
  EXPECT_GT(close, matched * 7 / 10);  // ...and most of its depths are within 10 %.
  EXPECT_GT(mask_and, mask_or / 2);    // Stereo foreground overlaps the silhouette (IoU > 0.5).
}

TEST(HumanStereo, IdenticalBytesForOneAndTwoThreads) {
  core::ScopedTempDir dir;
  core::SetDefaultThreadCount(1);
  GenerateDataset(TinyGenerator(), dir / "one", Options(2));
  core::SetDefaultThreadCount(2);
  GenerateDataset(TinyGenerator(), dir / "two", Options(2));
  EXPECT_EQ(core::ReadFileToString(dir / "one/manifest.json"),
            core::ReadFileToString(dir / "two/manifest.json"));
  EXPECT_NE(core::ReadFileToString(dir / "one/frames/000000/left.png"),
            core::ReadFileToString(dir / "one/frames/000001/left.png"));
}

TEST(HumanStereo, BadRigsAreRefusedNamingTheKey) {
  const std::string base = "kind: human_stereo\nbody: {model: capsule}\n";
  EXPECT_THAT(BadInputMessage(base + "stereo: {num_disparities: 40}\n"),
              HasSubstr("stereo.num_disparities"));
  EXPECT_THAT(BadInputMessage(base + "stereo: {baseline_m: 1.0, num_disparities: 16}\n"),
              HasSubstr("needs disparities up to"));
  EXPECT_THAT(BadInputMessage(base + "stereo: {block_size: 4}\n"), HasSubstr("stereo.block_size"));
  EXPECT_THAT(
      BadInputMessage(base + "texture: {stripe_probability: 0.8, check_probability: 0.5}\n"),
      HasSubstr("texture.check_probability"));
  EXPECT_THAT(BadInputMessage(base + "sensor: {model: stereo}\n"), HasSubstr("sensor"));
}

}  // namespace
}  // namespace posebench::scenes
