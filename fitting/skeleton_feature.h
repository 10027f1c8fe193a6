// The skeleton feature of "Regularity Guaranteed Human Pose Correction" (Eq. 1): a 20-joint
// skeleton mapped to its 19 bone directions on the unit sphere, with the cosine similarity of
// Eq. 7 between two such features. The pose priors (vmf_prior.h, gaussian_pairwise_prior.h) are
// modelled in this space, which drops the global translation and the individual's bone lengths.
#pragma once

#include <Eigen/Core>

#include "bodymodels/skeleton.h"

namespace posebench::fitting {

// Joint positions of one skeleton, rows in the canonical order of bodymodels/skeleton.h, metres,
// camera frame.
using JointPositions = Eigen::Matrix<double, bodymodels::kNumJoints, 3, Eigen::RowMajor>;

// One bone per joint except the root HipCenter: bone b runs from JointParent(b + 1) to joint
// b + 1 (BoneChild), so row b of a BoneDirections belongs to joint b + 1.
inline constexpr int kNumBones = bodymodels::kNumJoints - 1;
constexpr int BoneChild(int bone) {
  return bone + 1;
}

// Unit bone directions, row b for bone b.
using BoneDirections = Eigen::Matrix<double, kNumBones, 3, Eigen::RowMajor>;

// The unit vector from `from` to `to`. A zero-length bone (the two joints coincide) has the fixed
// direction +y, so the feature is defined for every finite skeleton and never NaN.
Eigen::Vector3d BoneDirection(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

// Eq. 1: h(S), row b = (x_j - x_parent(j)) / |x_j - x_parent(j)| for j = BoneChild(b); the root's
// zero row r_1 is dropped.
BoneDirections SkeletonFeature(const JointPositions& s);

// The individual's scale (metres): the sum of the 19 bone lengths. The paper normalises the
// correction bias by the individual's scale following "Exemplar-based human action pose
// correction and tagging" (its footnote 1 to Eq. 6); total bone length is the measure used here,
// independent of the pose and of the camera.
double SkeletonScale(const JointPositions& s);

// Eq. 7: s(h_a, h_b) = 1/(n-1) Σ_j <h_j(a), h_j(b)>, in [-1, 1], 1 for identical directions.
double CosineSimilarity(const BoneDirections& a, const BoneDirections& b);

}  // namespace posebench::fitting
