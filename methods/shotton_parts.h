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

#include "core/config.h"
#include "core/json.h"
#include "forest/features.h"
#include "forest/forest.h"
#include "methods/canonical_body.h"
#include "methods/joint_proposals.h"
#include "methods/method.h"

namespace posebench::methods {

// Version 2 added the mean joint offsets of the missing-joint fallback.
inline constexpr int kShottonPartsModelVersion = 2;

struct ShottonPartsOptions {
  // Forest (Shotton 2011: 3 trees, depth 20, 2,000 pixels per image, 2,000 candidate features,
  // 50 thresholds).
  int num_trees = 3;
  int max_depth = 20;
  int pixels_per_image = 2000;
  int candidate_features = 2000;
  int candidate_thresholds = 50;
  int min_samples_leaf = 1;
  // Probe offsets uniform in [-o, o]^2 with o = max_offset_m * fx (pixel * metres): a probe lands
  // up to max_offset_m away on a plane at the pixel's depth. Shotton: 129 px m at fx ~ 525 px.
  double max_offset_m = 0.25;
  // The last validation_fraction of the training frames tune the proposal parameters.
  double validation_fraction = 0.2;
  uint64_t seed = 1;
  // Grid searched per joint (validation AP at 0.1 m).
  std::vector<double> grid_probability_thresholds = {0.05, 0.14, 0.3};
  std::vector<double> grid_bandwidths_m = {0.03, 0.065, 0.1};
  std::vector<double> grid_push_backs_m = {0.0, 0.02, 0.039, 0.06};
  MeanShiftOptions mean_shift;
  // Missing-joint fallback (docs/methods.md): a joint without any proposal is placed where the
  // training set's mean skeleton puts it once that skeleton is translated onto the joints that
  // were found (least squares: by their mean residual), or onto the foreground centroid when none
  // was. It gets no proposal, so AP is unchanged; msJE and worst-joint accuracy become finite.
  bool fill_missing_joints = true;
};

// Reads the options from a config map (unknown keys are left for the caller's RejectUnknownKeys).
ShottonPartsOptions ShottonPartsOptionsFromConfig(const core::ConfigNode& node);
core::Json ShottonPartsOptionsToJson(const ShottonPartsOptions& options);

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
