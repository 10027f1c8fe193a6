// The `shotton_parts` method (Shotton et al. 2011, "Real-time human pose recognition in parts from
// single depth images"): a decision forest classifies every foreground pixel into the 31 body
// parts (depth-comparison features, Shannon objective, class-histogram leaves), and weighted mean
// shift per joint over the back-projected pixels gives joint proposals (methods/joint_proposals.h).
// The proposal parameters (probability threshold, bandwidth, push-back) are chosen per joint by a
// grid search on a validation split of the training frames for average precision at 0.1 m.
// Model file: a forest model file (forest/model_file.h) whose metadata holds the method's format
// name and version, its parameters and the chosen proposal parameters.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "forest/features.h"
#include "forest/forest.h"
#include "methods/canonical_body.h"
#include "methods/joint_proposals.h"
#include "methods/method.h"
#include "methods/shotton_parts_options.h"

namespace posebench::methods {

// Version 2 added the mean joint offsets of the missing-joint fallback.
inline constexpr int kShottonPartsModelVersion = 2;

// A loaded model.
struct ShottonPartsModel {
  forest::Forest<forest::DepthComparisonFeature::Params> forest;
  ShottonPartsOptions options;
  float max_offset_px_m = 0.0f;
  std::array<ProposalParams, kNumJoints> proposals;
  // Mean offset of each joint from the foreground centroid over the training frames (metres).
  std::array<Eigen::Vector3d, kNumJoints> mean_offsets_m;
};

// The fallback of ShottonPartsOptions::fill_missing_joints: fills the NaN rows of `joints` (20 x
// 3) from the mean offsets; `centroid_m` is the frame's foreground centroid.
void FillMissingJoints(const std::array<Eigen::Vector3d, kNumJoints>& mean_offsets_m,
                       const Eigen::Vector3d& centroid_m, Eigen::Ref<Eigen::MatrixXd> joints);

// Correspondences from part probabilities (docs/methods.md): the canonical-body point of each part
// that minimises the mean geodesic distance to the part's surface (its geodesic medoid), and for
// each pixel the medoid whose expected geodesic error under the forest's P(c | x) is smallest.
struct PartMedoids {
  std::array<uint32_t, kNumParts> point;  // Discretisation point; kNoCorrespondencePoint: none.
  // mean_distance_m[k][c]: mean geodesic distance from part k's medoid to the surface of part c.
  std::array<std::array<double, kNumParts>, kNumParts> mean_distance_m;
};
PartMedoids ComputePartMedoids(const CanonicalBody& body);
// The medoid (discretisation point) minimising sum_c P(c) mean_distance_m[k][c].
uint32_t BestCorrespondencePoint(const PartMedoids& medoids, std::span<const float> probabilities);
ShottonPartsModel LoadShottonPartsModel(const std::filesystem::path& path);

std::unique_ptr<Method> MakeShottonPartsMethod();

}  // namespace posebench::methods
