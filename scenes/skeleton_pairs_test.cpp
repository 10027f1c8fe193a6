#include "scenes/skeleton_pairs.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/file.h"
#include "core/strings.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"
#include "scenes/dataset.h"
#include "scenes/dataset_writer.h"
#include "scenes/generators.h"

namespace posebench::scenes {
namespace {

namespace fs = std::filesystem;
using bodymodels::Index;
using bodymodels::Joint;

// A skeleton standing 3 m in front of the camera (camera frame), arms out to the sides.
Skeleton StandingSkeleton() {
  Skeleton s;
  for (int j = 0; j < bodymodels::kNumJoints; ++j) {
    s[static_cast<size_t>(j)] = Eigen::Vector3d(0.02 * j - 0.2, 0.05 * j - 0.5, 3.0);
  }
  return s;
}

core::PinholeIntrinsics Intrinsics() {
  return core::PinholeIntrinsics::FromHorizontalFov(64, 48, 60.0);
}

SkeletonEstimatorSimulatorOptions Noiseless() {
  SkeletonEstimatorSimulatorOptions o;
  o.sigma_occluded_m = 0.0;
  o.sigma_visible_m = 0.0;
  o.visible_bias_toward_camera_m = 0.0;
  o.shrink_toward_parent = 0.0;
  o.swap_probability_from_behind = 0.0;
  return o;
}

TEST(SimulateSkeletonEstimate, WithoutBiasOrNoiseReturnsTheGroundTruth) {
  const Skeleton gt = StandingSkeleton();
  core::Image<float> depth(64, 48, 1, 0.0f);  // Nothing in front of the joints.
  core::Rng rng(1);
  const auto est = SimulateSkeletonEstimate(Noiseless(), gt, Intrinsics(), depth,
                                            Eigen::Vector3d(0, 0, -1), rng);
  for (int j = 0; j < bodymodels::kNumJoints; ++j) {
    EXPECT_TRUE(est.estimate_camera_m[static_cast<size_t>(j)].isApprox(gt[static_cast<size_t>(j)]));
    EXPECT_FALSE(est.occluded[static_cast<size_t>(j)]);
  }
  EXPECT_FALSE(est.left_right_swapped);
}

TEST(SimulateSkeletonEstimate, VisibleJointsMoveTowardTheCameraByTheBias) {
  auto options = Noiseless();
  options.visible_bias_toward_camera_m = 0.03;
  const Skeleton gt = StandingSkeleton();
  core::Image<float> depth(64, 48, 1, 2.95f);  // Surface 5 cm in front: within the margin.
  core::Rng rng(1);
  const auto est =
      SimulateSkeletonEstimate(options, gt, Intrinsics(), depth, Eigen::Vector3d(0, 0, -1), rng);
  for (int j = 0; j < bodymodels::kNumJoints; ++j) {
    const Eigen::Vector3d& x = gt[static_cast<size_t>(j)];
    EXPECT_NEAR((est.estimate_camera_m[static_cast<size_t>(j)] - x).norm(), 0.03, 1e-12);
    EXPECT_LT(est.estimate_camera_m[static_cast<size_t>(j)].norm(), x.norm());
  }
}

TEST(SimulateSkeletonEstimate, OccludedJointsLandOnTheOccludingSurface) {
  auto options = Noiseless();
  options.occluded_push_back_m = 0.0;
  const Skeleton gt = StandingSkeleton();
  core::Image<float> depth(64, 48, 1, 2.0f);  // An occluder 1 m in front of every joint.
  core::Rng rng(1);
  const auto est =
      SimulateSkeletonEstimate(options, gt, Intrinsics(), depth, Eigen::Vector3d(0, 0, -1), rng);
  const core::PinholeIntrinsics k = Intrinsics();
  for (int j = 0; j < bodymodels::kNumJoints; ++j) {
    const Eigen::Vector3d& x = gt[static_cast<size_t>(j)];
    if (!k.InImage(k.Project(x))) continue;
    EXPECT_TRUE(est.occluded[static_cast<size_t>(j)]) << j;
    EXPECT_NEAR(est.estimate_camera_m[static_cast<size_t>(j)].z(), 2.0, 1e-9) << j;
  }
}

TEST(SimulateSkeletonEstimate, SwapsLeftAndRightOnlyWhenSeenFromBehind) {
  auto options = Noiseless();
  options.swap_probability_from_behind = 1.0;
  const Skeleton gt = StandingSkeleton();
  core::Image<float> depth(64, 48, 1, 0.0f);
  core::Rng rng(1);
  // Facing the camera (facing = -z in the camera frame): never swapped.
  EXPECT_FALSE(
      SimulateSkeletonEstimate(options, gt, Intrinsics(), depth, Eigen::Vector3d(0, 0, -1), rng)
          .left_right_swapped);
  // Back to the camera: always swapped, hands exchanged.
  const auto est =
      SimulateSkeletonEstimate(options, gt, Intrinsics(), depth, Eigen::Vector3d(0, 0, 1), rng);
  EXPECT_TRUE(est.left_right_swapped);
  EXPECT_TRUE(
      est.estimate_camera_m[Index(Joint::kHandLeft)].isApprox(gt[Index(Joint::kHandRight)]));
}

constexpr const char* kConfig = R"(kind: skeleton_pairs
seed: 5
frames: 6
camera: {width: 64, height: 48}
motion: {clips: [bvh_01_01, bvh_boxing_toes], frame_stride: 20, sequence_frames: 3}
body: {shapes: [0, 7, 14]}
)";

GenerateOptions Quiet(int64_t frames, Shard shard = {}) {
  GenerateOptions options;
  options.frames = frames;
  options.shard = shard;
  options.progress.mode = core::ProgressMode::kSilent;
  return options;
}

TEST(SkeletonPairs, GeneratesReadableDeterministicPairs) {
  const core::ScopedTempDir temp;
  auto loaded = LoadGeneratorFromText(kConfig, "skeleton_pairs_test.yaml");
  ASSERT_EQ(loaded.frames, 6);
  core::SetDefaultThreadCount(1);
  GenerateDataset(*loaded.generator, temp.path() / "one", Quiet(6));
  core::SetDefaultThreadCount(2);
  GenerateDataset(*loaded.generator, temp.path() / "two", Quiet(6));
  for (int i = 0; i < 3; ++i) {
    GenerateDataset(*loaded.generator, temp.path() / ("shard" + std::to_string(i)),
                    Quiet(6, Shard{i, 3}));
  }
  MergeDatasets({temp.path() / "shard0", temp.path() / "shard1", temp.path() / "shard2"},
                temp.path() / "merged");
  const std::string manifest = core::ReadFileToString(temp.path() / "one" / "manifest.json");
  EXPECT_EQ(manifest, core::ReadFileToString(temp.path() / "two" / "manifest.json"));
  EXPECT_EQ(manifest, core::ReadFileToString(temp.path() / "merged" / "manifest.json"));
  EXPECT_TRUE(VerifyDataset(temp.path() / "merged").ok());

  const auto pairs = SkeletonPairsDataset::Open(temp.path() / "one");
  EXPECT_EQ(pairs.frames(), 6);
  EXPECT_EQ(pairs.estimator().at("name"), "simulator");
  double error_sum_m = 0.0;
  for (int64_t k = 0; k < pairs.frames(); ++k) {
    const SkeletonPair pair = pairs.Read(k);
    EXPECT_EQ(pair.frame, k);
    EXPECT_EQ(pair.sequence, k / 3);
    EXPECT_TRUE(pair.shape_id == 0 || pair.shape_id == 7 || pair.shape_id == 14);
    for (int j = 0; j < bodymodels::kNumJoints; ++j) {
      // The camera frame and world frame agree through the camera pose.
      EXPECT_LT((pair.camera.WorldFromCamera(pair.gt_camera_m[static_cast<size_t>(j)]) -
                 pair.gt_world_m[static_cast<size_t>(j)])
                    .norm(),
                1e-9);
      EXPECT_GT(pair.gt_camera_m[static_cast<size_t>(j)].z(), 1.0);
      error_sum_m += (pair.estimate_camera_m[static_cast<size_t>(j)] -
                      pair.gt_camera_m[static_cast<size_t>(j)])
                         .norm();
    }
    // The pelvis projects near the image centre: the camera looks at the sequence's first pose.
    const Eigen::Vector2d pelvis = pair.camera.intrinsics.Project(pair.gt_camera_m[0]);
    EXPECT_TRUE(pair.camera.intrinsics.InImage(pelvis));
    // Frames of one sequence share shape and camera.
    if (k % 3 != 0) {
      const SkeletonPair first = pairs.Read(k - k % 3);
      EXPECT_EQ(first.shape_id, pair.shape_id);
      EXPECT_TRUE(first.camera.T_world_from_camera.isApprox(pair.camera.T_world_from_camera));
    }
  }
  // Mean sum of joint errors of the simulated estimator: non-zero and of the paper's order
  // (K-SYS inputs give msJE around 1.5–2 m over 20 joints).
  const double msje_m = error_sum_m / 6.0;
  EXPECT_GT(msje_m, 0.2);
  EXPECT_LT(msje_m, 5.0);
}

TEST(SkeletonPairs, FrameRangesOfOneClipShareNoMocapFrame) {
  const core::ScopedTempDir temp;
  const auto make = [&](const std::string& range, const std::string& name) {
    const std::string yaml = core::StrCat(
        "kind: skeleton_pairs\nseed: 5\nframes: 8\ncamera: {width: 64, height: 48}\n"
        "motion: {clips: [bvh_01_01], frame_stride: 10, sequence_frames: 4, frame_range: ",
        range, "}\nbody: {shapes: [0]}\noutput: {write_depth: false}\n");
    auto loaded = LoadGeneratorFromText(yaml, name + ".yaml");
    GenerateDataset(*loaded.generator, temp.path() / name, Quiet(8));
    return SkeletonPairsDataset::Open(temp.path() / name);
  };
  const SkeletonPairsDataset first = make("[0, 0.5]", "first");
  const SkeletonPairsDataset second = make("[0.5, 1]", "second");
  int64_t first_max = -1, second_min = std::numeric_limits<int64_t>::max();
  for (int64_t k = 0; k < 8; ++k) {
    first_max = std::max(first_max, first.Read(k).mocap_frame);
    second_min = std::min(second_min, second.Read(k).mocap_frame);
  }
  EXPECT_LT(first_max, second_min);
  // The key is recorded only when not the default, so older datasets keep their bytes.
  EXPECT_THAT(core::ReadFileToString(temp.path() / "first" / "config.yaml"),
              ::testing::HasSubstr("frame_range"));
}

TEST(SkeletonPairs, BadConfigsNameTheKey) {
  auto message = [](const std::string& yaml) {
    try {
      LoadGeneratorFromText(yaml, "bad.yaml");
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("kind: skeleton_pairs\nmotion: {clips: [bvh_99]}\n"),
              ::testing::HasSubstr("motion.clips"));
  EXPECT_THAT(message("kind: skeleton_pairs\nbody: {shapes: [15]}\n"),
              ::testing::HasSubstr("body.shapes"));
  EXPECT_THAT(message("kind: skeleton_pairs\ncamera: {width: 2}\n"),
              ::testing::HasSubstr("camera.width"));
  EXPECT_THAT(message("kind: skeleton_pairs\nmotion: {frame_range: [0.5, 0.5]}\n"),
              ::testing::HasSubstr("motion.frame_range"));
  EXPECT_THAT(message("kind: skeleton_pairs\nestimator: {name: kinect_sdk}\n"),
              ::testing::HasSubstr("estimator.name"));
  EXPECT_THAT(message("kind: skeleton_pairs\nestimator: {sigma_visble_m: 0.1}\n"),
              ::testing::HasSubstr("estimator.sigma_visble_m"));
}

}  // namespace
}  // namespace posebench::scenes
