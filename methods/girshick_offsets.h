// The `girshick_offsets` method (Girshick et al. 2011, "Efficient regression of general-activity
// human poses from depth images"; the stereo paper's "standard regression" baseline): one
// regression forest on Shotton et al.'s depth comparisons whose leaves hold, per joint, up to two
// mean-shift modes of the training pixels' offsets to it; every foreground pixel votes its point
// plus each short enough mode, and per joint the main mode of weighted mean shift is the joint.
// Runs on human_depth datasets (rendered depth and mask) and human_stereo ones (SGBM depth and
// the stereo mask). Model file: a model bundle (methods/internal/stereo_model_file.h) of the
// forest and a JSON header.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/config.h"
#include "core/json.h"
#include "forest/features.h"
#include "forest/forest.h"
#include "methods/joint_proposals.h"
#include "methods/method.h"

namespace posebench::methods {

inline constexpr int kGirshickOffsetsModelVersion = 1;

struct GirshickOffsetsOptions {
  // Forest (Girshick et al.: 3 trees of depth 20; candidates as the stereo paper's §4.2
  // reimplementation: 500 features and 20 thresholds per node).
  int num_trees = 3;
  int max_depth = 20;
  int pixels_per_image = 2000;
  int candidate_features = 500;
  int candidate_thresholds = 20;
  int min_samples_leaf = 2;
  // Probe offsets uniform in [-o, o]^2 with o = max_offset_m * fx (pixel * metres): Shotton et
  // al.'s 129 pixel * metres at fx = 525 px.
  double max_offset_m = 129.0 / 525.0;
  // Split objective on the offsets to all joints: Girshick et al.'s sum of squared deviations
  // (variance reduction, every offset counted), or with gaussian_entropy the stereo paper's Eq. 4
  // (Gaussian entropy, joints independent).
  bool gaussian_entropy = false;
  // Leaves: per joint up to leaf_modes (1 or 2) mean-shift modes of a reservoir of at most
  // leaf_reservoir offsets, Gaussian kernel of leaf_bandwidth_m, weighted by their support.
  int leaf_modes = 2;
  int leaf_reservoir = 64;
  double leaf_bandwidth_m = 0.05;
  // Prediction: up to predict_pixels foreground pixels per frame vote; a mode longer than its
  // joint's vote length threshold lambda_j casts no vote. lambda_j is vote_max_offset_m for every
  // joint, or vote_max_offsets_m[j] when that list (20 values) is given: fixed, not learnt.
  int predict_pixels = 1000;
  double vote_max_offset_m = 0.8;
  std::vector<double> vote_max_offsets_m;
  double vote_bandwidth_m = 0.08;
  int vote_max_votes = 1500;  // Per joint, the heaviest kept for mean shift (JointsFromVotes).
  // A joint without votes is placed by shotton_parts' fallback (FillMissingJoints).
  bool fill_missing_joints = true;
  uint64_t seed = 1;

  // lambda_j of every joint.
  std::array<double, kNumJoints> VoteLimits() const;
};

// Reads the options from a config map (unknown keys are left for the caller's RejectUnknownKeys).
GirshickOffsetsOptions GirshickOffsetsOptionsFromConfig(const core::ConfigNode& node);
// Reads the options from a JSON object (GirshickOffsetsOptionsToJson's form; absent keys take
// their defaults); a bad or unknown key is a bad-input Error "<source_name>: <key>: <what>".
GirshickOffsetsOptions GirshickOffsetsOptionsFromJson(const core::Json& params,
                                                      std::string_view source_name);
core::Json GirshickOffsetsOptionsToJson(const GirshickOffsetsOptions& options);

struct GirshickOffsetsModel {
  GirshickOffsetsOptions options;
  float max_offset_px_m = 0.0f;
  // Mean over training frames of each joint's offset from the frame's sampled foreground
  // centroid (metres), for the missing-joint fallback.
  std::array<Eigen::Vector3d, kNumJoints> mean_offsets_m;
  forest::Forest<forest::DepthComparisonFeature::Params> forest;
};
// Bad input naming the file for another method's model, another version or a damaged file.
GirshickOffsetsModel LoadGirshickOffsetsModel(const std::filesystem::path& path);

std::unique_ptr<Method> MakeGirshickOffsetsMethod();

}  // namespace posebench::methods
