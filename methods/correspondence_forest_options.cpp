#include "methods/correspondence_forest_options.h"

#include "core/json_params.h"

namespace posebench::methods {
namespace {

// The one list of keys, defaults and ranges, for either source (core::ConfigNode or
// core::JsonParams).
template <typename Params>
CorrespondenceForestOptions ReadOptions(const Params& node) {
  CorrespondenceForestOptions o;
  o.num_trees = node.template GetInRange<int>("num_trees", o.num_trees, 1, 64);
  o.max_depth = node.template GetInRange<int>("max_depth", o.max_depth, 1, 30);
  o.pixels_per_image =
      node.template GetInRange<int>("pixels_per_image", o.pixels_per_image, 1, 1 << 20);
  o.candidate_features =
      node.template GetInRange<int>("candidate_features", o.candidate_features, 1, 100000);
  o.candidate_thresholds =
      node.template GetInRange<int>("candidate_thresholds", o.candidate_thresholds, 1, 10000);
  o.min_samples_leaf =
      node.template GetInRange<int>("min_samples_leaf", o.min_samples_leaf, 1, 1 << 20);
  o.max_offset_m = node.template GetInRange<double>("max_offset_m", o.max_offset_m, 1e-3, 10.0);
  o.structure_fraction =
      node.template GetInRange<double>("structure_fraction", o.structure_fraction, 0.01, 1.0);
  o.repopulate_pixels_per_image = node.template GetInRange<int>(
      "repopulate_pixels_per_image", o.repopulate_pixels_per_image, 1, 1 << 20);
  o.mode_bandwidth_m =
      node.template GetInRange<double>("modes.bandwidth_m", o.mode_bandwidth_m, 1e-4, 1.0);
  o.mode_reservoir = node.template GetInRange<int>("modes.reservoir", o.mode_reservoir, 1, 10000);
  o.mode_max_iterations =
      node.template GetInRange<int>("modes.max_iterations", o.mode_max_iterations, 1, 1000);
  o.seed = node.template Get<uint64_t>("seed", o.seed);
  return o;
}

}  // namespace

CorrespondenceForestOptions CorrespondenceForestOptionsFromConfig(const core::ConfigNode& node) {
  return ReadOptions(node);
}

CorrespondenceForestOptions CorrespondenceForestOptionsFromJson(const core::Json& params,
                                                                std::string_view source_name) {
  const core::JsonParams reader(params, source_name);
  CorrespondenceForestOptions options = ReadOptions(reader);
  reader.RejectUnknownKeys();
  return options;
}

core::Json CorrespondenceForestOptionsToJson(const CorrespondenceForestOptions& o) {
  return {{"num_trees", o.num_trees},
          {"max_depth", o.max_depth},
          {"pixels_per_image", o.pixels_per_image},
          {"candidate_features", o.candidate_features},
          {"candidate_thresholds", o.candidate_thresholds},
          {"min_samples_leaf", o.min_samples_leaf},
          {"max_offset_m", o.max_offset_m},
          {"structure_fraction", o.structure_fraction},
          {"repopulate_pixels_per_image", o.repopulate_pixels_per_image},
          {"modes",
           {{"bandwidth_m", o.mode_bandwidth_m},
            {"reservoir", o.mode_reservoir},
            {"max_iterations", o.mode_max_iterations}}},
          {"seed", o.seed}};
}

}  // namespace posebench::methods
