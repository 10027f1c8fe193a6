#include "methods/stereo_grid_options.h"

#include "core/error.h"
#include "core/json_params.h"

namespace posebench::methods {
namespace {

// An odd grid dimension >= 3 (§4.2: sizes from 3 x 3 upward in steps of 2).
template <typename Params>
int GridDimension(const Params& node, std::string_view key, int default_value) {
  const int v = node.template GetInRange<int>(key, default_value, 3, 31);
  if (v % 2 == 0) throw core::Error::BadInput(node.Where(key), "must be odd (3, 5, 7, ...)");
  return v;
}

// The one list of keys, defaults and ranges, for either source.
template <typename Params>
StereoGridOptions ReadOptions(const Params& node) {
  StereoGridOptions o;
  o.num_clusters = node.template GetInRange<int>("num_clusters", o.num_clusters, 1, 1000);
  o.kmeans_restarts = node.template GetInRange<int>("kmeans_restarts", o.kmeans_restarts, 1, 10000);
  o.grid_rows = GridDimension(node, "grid_rows", o.grid_rows);
  o.grid_cols = GridDimension(node, "grid_cols", o.grid_cols);
  o.grid_search_max = node.template GetInRange<int>("grid_search_max", o.grid_search_max, 0, 31);
  if (o.grid_search_max != 0 && (o.grid_search_max < 3 || o.grid_search_max % 2 == 0))
    throw core::Error::BadInput(node.Where("grid_search_max"), "must be 0 or odd and >= 3");
  o.validation_fraction =
      node.template GetInRange<double>("validation_fraction", o.validation_fraction, 0.01, 0.9);
  o.pixels_per_image =
      node.template GetInRange<int>("pixels_per_image", o.pixels_per_image, 1, 1 << 20);
  o.predict_pixels = node.template GetInRange<int>("predict_pixels", o.predict_pixels, 1, 1 << 20);
  o.stage1_trees = node.template GetInRange<int>("stage1_trees", o.stage1_trees, 1, 64);
  o.stage1_depth = node.template GetInRange<int>("stage1_depth", o.stage1_depth, 1, 30);
  o.stage2_trees = node.template GetInRange<int>("stage2_trees", o.stage2_trees, 1, 64);
  o.stage2_depth = node.template GetInRange<int>("stage2_depth", o.stage2_depth, 1, 30);
  o.candidate_features =
      node.template GetInRange<int>("candidate_features", o.candidate_features, 1, 100000);
  o.candidate_thresholds =
      node.template GetInRange<int>("candidate_thresholds", o.candidate_thresholds, 1, 10000);
  o.min_samples_leaf =
      node.template GetInRange<int>("min_samples_leaf", o.min_samples_leaf, 1, 1 << 20);
  o.leaf_bandwidth_m =
      node.template GetInRange<double>("leaf_bandwidth_m", o.leaf_bandwidth_m, 1e-4, 10.0);
  o.leaf_reservoir = node.template GetInRange<int>("leaf_reservoir", o.leaf_reservoir, 1, 100000);
  o.top_clusters = node.template GetInRange<int>("top_clusters", o.top_clusters, 1, 1000);
  o.vote_bandwidth_m =
      node.template GetInRange<double>("vote_bandwidth_m", o.vote_bandwidth_m, 1e-4, 10.0);
  o.vote_max_votes = node.template GetInRange<int>("vote_max_votes", o.vote_max_votes, 1, 1 << 24);
  o.seed = node.template Get<uint64_t>("seed", o.seed);
  return o;
}

template <typename Params>
StereoDepthCmpOptions ReadDepthCmpOptions(const Params& node) {
  StereoDepthCmpOptions o;
  o.pipeline = ReadOptions(node);
  if (o.pipeline.grid_search_max != 0)
    throw core::Error::BadInput(
        node.Where("grid_search_max"),
        "stereo_depthcmp uses grid_rows x grid_cols; it has no grid search");
  o.depth_candidate_features = node.template GetInRange<int>("depth_candidate_features",
                                                             o.depth_candidate_features, 1, 100000);
  o.depth_candidate_thresholds = node.template GetInRange<int>(
      "depth_candidate_thresholds", o.depth_candidate_thresholds, 1, 10000);
  o.max_offset_m = node.template GetInRange<double>("max_offset_m", o.max_offset_m, 1e-3, 10.0);
  o.own_orientation = node.template Get<bool>("own_orientation", o.own_orientation);
  return o;
}

}  // namespace

StereoDepthCmpOptions StereoDepthCmpOptionsFromConfig(const core::ConfigNode& node) {
  return ReadDepthCmpOptions(node);
}

StereoDepthCmpOptions StereoDepthCmpOptionsFromJson(const core::Json& params,
                                                    std::string_view source_name) {
  const core::JsonParams reader(params, source_name);
  StereoDepthCmpOptions options = ReadDepthCmpOptions(reader);
  reader.RejectUnknownKeys();
  return options;
}

core::Json StereoDepthCmpOptionsToJson(const StereoDepthCmpOptions& o) {
  core::Json json = StereoGridOptionsToJson(o.pipeline);
  json["depth_candidate_features"] = o.depth_candidate_features;
  json["depth_candidate_thresholds"] = o.depth_candidate_thresholds;
  json["max_offset_m"] = o.max_offset_m;
  json["own_orientation"] = o.own_orientation;
  return json;
}

StereoGridOptions StereoGridOptionsFromConfig(const core::ConfigNode& node) {
  return ReadOptions(node);
}

StereoGridOptions StereoGridOptionsFromJson(const core::Json& params,
                                            std::string_view source_name) {
  const core::JsonParams reader(params, source_name);
  StereoGridOptions options = ReadOptions(reader);
  reader.RejectUnknownKeys();
  return options;
}

core::Json StereoGridOptionsToJson(const StereoGridOptions& o) {
  return {{"num_clusters", o.num_clusters},
          {"kmeans_restarts", o.kmeans_restarts},
          {"grid_rows", o.grid_rows},
          {"grid_cols", o.grid_cols},
          {"grid_search_max", o.grid_search_max},
          {"validation_fraction", o.validation_fraction},
          {"pixels_per_image", o.pixels_per_image},
          {"predict_pixels", o.predict_pixels},
          {"stage1_trees", o.stage1_trees},
          {"stage1_depth", o.stage1_depth},
          {"stage2_trees", o.stage2_trees},
          {"stage2_depth", o.stage2_depth},
          {"candidate_features", o.candidate_features},
          {"candidate_thresholds", o.candidate_thresholds},
          {"min_samples_leaf", o.min_samples_leaf},
          {"leaf_bandwidth_m", o.leaf_bandwidth_m},
          {"leaf_reservoir", o.leaf_reservoir},
          {"top_clusters", o.top_clusters},
          {"vote_bandwidth_m", o.vote_bandwidth_m},
          {"vote_max_votes", o.vote_max_votes},
          {"seed", o.seed}};
}

}  // namespace posebench::methods
