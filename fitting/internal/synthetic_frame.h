// Synthetic fitting inputs for the tests and for timing: the body in a known pose in front of a
// camera at the origin (looking along +z, y down), its camera-facing vertices as exact
// correspondences and as the depth points, and a prior learned from procedural poses.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "bodymodels/lbs.h"
#include "fitting/correspondence.h"
#include "fitting/fit_body.h"
#include "fitting/pose_prior.h"

namespace posebench::fitting::internal {

struct SyntheticFrame {
  bodymodels::PoseVector theta;  // The true pose, camera frame.
  std::array<Eigen::Vector3d, bodymodels::kNumJoints> joints_m;
  std::vector<Correspondence> correspondences;  // Exact, except the outliers.
  std::vector<Eigen::Vector3d> depth_points_m;  // Every camera-facing vertex.
};

// Procedural pose `item` (bodymodels::SampleProceduralPose, seed 0) turned to face a camera at
// the origin from `distance_m` away. Up to num_correspondences camera-facing vertices (an even
// stride), of which outlier_fraction get a random wrong vertex (Rng stream kTest of `seed`).
SyntheticFrame MakeSyntheticFrame(const FitBody& body, int64_t item, int num_correspondences,
                                  double outlier_fraction, uint64_t seed, double distance_m = 3.0);

// The capsule body (bodymodels::MakeCapsuleBody) prepared for fitting, built once per process.
const FitBody& TestCapsuleBody();

// The prior of procedural poses 0 .. num_poses-1 (seed 0) of the body's rig.
GaussianPosePrior ProceduralPosePrior(const FitBody& body, int num_poses);

}  // namespace posebench::fitting::internal
