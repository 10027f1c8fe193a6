// The parameters of the `stereo_grid` method (methods/stereo_grid.h; "Human Pose Estimation in
// Stereo Images"): orientation clusters, the grid feature, the orientation forest (stage 1), the
// per-cluster pose forests (stage 2) and the vote aggregation, read from a YAML config
// (ResolveParams) or from the resolved JSON a model file carries, with the same keys and checks.
#pragma once

#include <cstdint>
#include <string_view>

#include "core/config.h"
#include "core/json.h"

namespace posebench::methods {

struct StereoGridOptions {
  // Orientation clusters (§3.3): K and the k-means restarts the modal partition is taken from.
  int num_clusters = 30;
  int kmeans_restarts = 100;
  // Grid feature (Eq. 1): rows x cols cells, each odd and >= 3 (§4.2). grid_search_max > 0
  // instead tries every rows, cols in {3, 5, ..., grid_search_max} with the orientation forest on
  // the last validation_fraction of the training frames and keeps the most accurate.
  int grid_rows = 5;
  int grid_cols = 3;
  int grid_search_max = 0;
  double validation_fraction = 0.2;
  // Foreground pixels per training frame and per predicted frame (§3.5: "a random subset").
  int pixels_per_image = 200;
  int predict_pixels = 300;
  // Stage 1 (§3.3, §4.2: 5 trees, depth 20) and stage 2 (§3.4, §4.3: the same).
  int stage1_trees = 5;
  int stage1_depth = 20;
  int stage2_trees = 5;
  int stage2_depth = 20;
  int candidate_features = 50;  // Feature dimensions drawn per node.
  int candidate_thresholds = 20;
  int min_samples_leaf = 2;
  // Stage-2 leaves (§3.4): per joint the main mean-shift mode of the leaf's offsets, from a
  // reservoir of at most leaf_reservoir of them, with a Gaussian kernel of leaf_bandwidth_m.
  double leaf_bandwidth_m = 0.05;
  int leaf_reservoir = 64;
  // Prediction (§3.5): the top_clusters most probable clusters' forests vote; per joint the main
  // mode of weighted mean shift over the votes with a kernel of vote_bandwidth_m, over at most
  // vote_max_votes votes per joint (the heaviest; the cap of Shotton's joint proposals).
  int top_clusters = 3;
  double vote_bandwidth_m = 0.08;
  int vote_max_votes = 1500;
  uint64_t seed = 1;
};

// The `stereo_depthcmp` baseline (§4.2-4.3): the same pipeline with Shotton et al.'s depth
// comparison feature in the orientation forest and the pose forests. Its stage 2 is fed by the
// grid feature's stage 1 (trained alongside, on pipeline's grid_rows x grid_cols), as the paper
// does for a fair regression comparison, unless own_orientation.
struct StereoDepthCmpOptions {
  StereoGridOptions pipeline;
  int depth_candidate_features = 500;  // §4.2: 500 candidates and 20 thresholds per node.
  int depth_candidate_thresholds = 20;
  // Probe offsets uniform in [-o, o]^2 with o = max_offset_m * fx (pixel * metres). §4.2 takes
  // Shotton et al.'s settings, whose maximum probe offset is 129 pixel * metres at fx = 525 px
  // (the paper prints 1.29): 129 / 525 m.
  double max_offset_m = 129.0 / 525.0;
  bool own_orientation = false;
};

// Reads the options from a config map (unknown keys are left for the caller's RejectUnknownKeys).
StereoGridOptions StereoGridOptionsFromConfig(const core::ConfigNode& node);
// Reads the options from a JSON object (StereoGridOptionsToJson's form; absent keys take their
// defaults); a bad or unknown key is a bad-input Error "<source_name>: <key>: <what>".
StereoGridOptions StereoGridOptionsFromJson(const core::Json& params, std::string_view source_name);
core::Json StereoGridOptionsToJson(const StereoGridOptions& options);

// The same for stereo_depthcmp: the pipeline's keys plus its own.
StereoDepthCmpOptions StereoDepthCmpOptionsFromConfig(const core::ConfigNode& node);
StereoDepthCmpOptions StereoDepthCmpOptionsFromJson(const core::Json& params,
                                                    std::string_view source_name);
core::Json StereoDepthCmpOptionsToJson(const StereoDepthCmpOptions& options);

}  // namespace posebench::methods
