// Training poses from mocap: near-duplicate frames removed by furthest-point selection (no two kept
// poses within a mean joint distance of 5 cm, as in Shotton et al. 2011), random perturbations
// bounded by per-joint limits, and left/right mirroring. Samples remember their clip, so motions
// stay separable (train on one clip, test on another).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "bodymodels/lbs.h"
#include "bodymodels/retarget.h"
#include "bodymodels/rig.h"

namespace posebench::bodymodels {

// Mean Euclidean distance between corresponding joints, root-relative (translation removed).
double MeanJointDistance(const std::array<Eigen::Vector3d, kNumJoints>& a,
                         const std::array<Eigen::Vector3d, kNumJoints>& b);

// Furthest-point selection over the clip's frames: starts from frame 0, repeatedly keeps the
// frame furthest (MeanJointDistance of posed joints) from every kept frame, and stops when that
// distance drops below min_distance_m. Returns kept frame indices in selection order.
std::vector<int> SelectDistinctFrames(const Rig& rig, const MotionClip& clip,
                                      double min_distance_m);

// θ of the mirror image (x -> -x in the body frame): left and right joints swap, each quaternion
// (w, x, y, z) becomes (w, x, -y, -z), the translation's x flips. Exact for a symmetric rig.
PoseVector MirrorPose(const PoseVector& theta);

// Per-joint limit: the largest rotation angle from the rest pose seen in the given clips (radians),
// the same for a joint and its mirror; the root is unlimited.
using JointLimits = std::array<double, kNumJoints>;
JointLimits JointLimitsFromClips(const std::vector<const MotionClip*>& clips);

struct PoseSamplerOptions {
  uint64_t seed = 0;
  double min_mean_joint_distance_m = 0.05;
  double perturbation_deg = 8.0;   // Largest extra rotation per joint (random axis).
  int perturbations_per_pose = 0;  // Extra perturbed copies of each kept frame.
  bool mirror = true;              // Also add the mirror image of every pose.
};

struct PoseSample {
  std::string clip;
  int frame = 0;
  bool mirrored = false;
  int perturbation = -1;  // -1: the mocap frame itself.
  PoseVector theta;
};

struct PoseSamplerSummary {
  size_t input_frames = 0;
  size_t distinct_frames = 0;
  size_t samples = 0;
};

// Samples from one clip. Perturbation k of frame f draws from Rng::ForItem(seed, kPoseSampler,
// hash(clip, f, k)), so the result does not depend on threads or on other clips.
std::vector<PoseSample> SamplePoses(const Rig& rig, const MotionClip& clip,
                                    const JointLimits& limits, const PoseSamplerOptions& options,
                                    PoseSamplerSummary* summary = nullptr);

}  // namespace posebench::bodymodels
