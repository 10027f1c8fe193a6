// The skeleton_pairs dataset kind (pose-correction paper, §3): pairs of an estimated skeleton (ES)
// and its ground truth (GS), 20 canonical joints, over retargeted mocap sequences seen by a
// virtual depth camera. The estimator is pluggable; today's is a documented systematic-error
// simulator (SkeletonEstimatorSimulator below) that plays the role of the Kinect SDK's skeleton
// tracker, until posebench's own forest estimators produce ES from the rendered depth. Every file
// records which estimator produced it.
//
// Files (see docs/datasets.md): skeleton_pairs.json (joints, parents, camera size, estimator and
// its parameters), frames/<frame:06d>.json (GS and ES in camera and world frames, per-joint
// occlusion, camera, mocap clip and frame, body shape) and, with `write_depth`,
// frames/<frame:06d>_depth.png (the rendered depth, uint16 millimetres).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "bodymodels/skeleton.h"
#include "core/camera.h"
#include "core/image.h"
#include "core/json.h"
#include "core/rng.h"
#include "scenes/dataset.h"
#include "scenes/generators.h"

namespace posebench::scenes {

using Skeleton = std::array<Eigen::Vector3d, bodymodels::kNumJoints>;

// The simulator's model of a depth-based skeleton estimator's errors, per joint j with GS x_j,
// camera centre c and unit viewing direction r_j = (x_j - c) / |x_j - c|:
//  1. occlusion: j is self-occluded when the rendered surface at its pixel lies more than
//     occlusion_margin_m in front of it; an occluded joint is estimated on the occluding surface
//     (the back-projected depth s_j) pushed back by occluded_push_back_m along r_j, with noise
//     sigma_occluded_m: an estimator that sees only the front surface cannot do better;
//  2. a visible joint is pulled towards the camera (estimates from surface pixels are not pushed
//     back far enough): x_j - visible_bias_toward_camera_m r_j, with noise sigma_visible_m;
//  3. limbs shrink: every non-root estimate moves by shrink_toward_parent times the GS bone
//     (x_parent - x_j), the systematic bias of mean-shift modes inside the limb;
//  4. left/right confusion seen from behind: with probability
//     swap_probability_from_behind * max(0, -cos(angle between the body's facing direction and
//     the direction to the camera)) the left and right arms and legs swap estimates.
// Noise is isotropic Gaussian from Rng::ForItem(seed, kEstimatorSimulator, frame).
struct SkeletonEstimatorSimulatorOptions {
  double occlusion_margin_m = 0.10;
  double occluded_push_back_m = 0.04;
  double sigma_occluded_m = 0.05;
  double visible_bias_toward_camera_m = 0.025;
  double sigma_visible_m = 0.015;
  double shrink_toward_parent = 0.06;
  double swap_probability_from_behind = 0.3;

  core::Json ToJson() const;
};

struct SimulatedEstimate {
  Skeleton estimate_camera_m;
  std::array<bool, bodymodels::kNumJoints> occluded{};
  bool left_right_swapped = false;
};

// Applies the simulator to the GS (camera frame) with the rendered depth of the same view;
// `facing_camera` is the body's facing direction in the camera frame (unit).
SimulatedEstimate SimulateSkeletonEstimate(const SkeletonEstimatorSimulatorOptions& options,
                                           const Skeleton& gt_camera_m,
                                           const core::PinholeIntrinsics& intrinsics,
                                           const core::Image<float>& depth_m,
                                           const Eigen::Vector3d& facing_camera, core::Rng& rng);

// Registry factory of the kind (generators.cpp).
std::unique_ptr<KindGenerator> CreateSkeletonPairsGenerator(GeneratorConfig& config,
                                                            const GeneratorContext& context);

// One pair as read back.
struct SkeletonPair {
  int64_t frame = 0;
  std::string mocap_clip;
  int64_t mocap_frame = 0;
  int64_t sequence = 0;  // Frames of one sequence share body shape and camera.
  int shape_id = 0;
  core::Camera camera;
  Skeleton gt_camera_m;
  Skeleton estimate_camera_m;
  Skeleton gt_world_m;
  Skeleton estimate_world_m;
  std::array<bool, bodymodels::kNumJoints> occluded{};
  bool left_right_swapped = false;
  double view_angle_deg = 0.0;  // Between the body's facing direction and the camera direction.
};

// Reader of a skeleton_pairs dataset.
class SkeletonPairsDataset {
 public:
  static SkeletonPairsDataset Open(const std::filesystem::path& dir);
  const Dataset& dataset() const { return dataset_; }
  int64_t frames() const { return dataset_.frames(); }
  // The estimator that produced the ES: {"name": ..., "parameters": {...}}.
  const core::Json& estimator() const { return estimator_; }
  SkeletonPair Read(int64_t frame) const;

 private:
  Dataset dataset_;
  core::Json estimator_;
};

}  // namespace posebench::scenes
