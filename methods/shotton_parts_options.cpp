#include "methods/shotton_parts_options.h"

#include <cmath>

#include "core/error.h"
#include "core/json_params.h"

namespace posebench::methods {
namespace {

// A non-empty list of finite values >= 0 (> 0 unless allow_zero). Params: core::ConfigNode or
// core::JsonParams.
template <typename Params>
std::vector<double> GridValues(const Params& node, std::string_view key,
                               const std::vector<double>& defaults, bool allow_zero) {
  std::vector<double> values = node.template Get<std::vector<double>>(key, defaults);
  if (values.empty()) throw core::Error::BadInput(node.Where(key), "must not be empty");
  for (double v : values) {
    if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
      throw core::Error::BadInput(node.Where(key),
                                  allow_zero ? "values must be >= 0" : "values must be > 0");
  }
  return values;
}

// The one list of keys, defaults and ranges, for either source.
template <typename Params>
ShottonPartsOptions ReadOptions(const Params& node) {
  ShottonPartsOptions o;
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
  o.validation_fraction =
      node.template GetInRange<double>("validation_fraction", o.validation_fraction, 0.01, 0.9);
  o.seed = node.template Get<uint64_t>("seed", o.seed);
  o.grid_probability_thresholds =
      GridValues(node, "grid.probability_thresholds", o.grid_probability_thresholds, true);
  o.grid_bandwidths_m = GridValues(node, "grid.bandwidths_m", o.grid_bandwidths_m, false);
  o.grid_push_backs_m = GridValues(node, "grid.push_backs_m", o.grid_push_backs_m, true);
  MeanShiftOptions& m = o.mean_shift;
  m.max_seeds = node.template GetInRange<int>("mean_shift.max_seeds", m.max_seeds, 1, 10000);
  m.max_points = node.template GetInRange<int>("mean_shift.max_points", m.max_points, 1, 1 << 24);
  m.max_iterations =
      node.template GetInRange<int>("mean_shift.max_iterations", m.max_iterations, 1, 1000);
  m.tolerance = node.template GetInRange<double>("mean_shift.tolerance", m.tolerance, 1e-9, 1.0);
  m.max_modes = node.template GetInRange<int>("mean_shift.max_modes", m.max_modes, 1, 100);
  o.fill_missing_joints = node.template Get<bool>("fill_missing_joints", o.fill_missing_joints);
  return o;
}

}  // namespace

ShottonPartsOptions ShottonPartsOptionsFromConfig(const core::ConfigNode& node) {
  return ReadOptions(node);
}

ShottonPartsOptions ShottonPartsOptionsFromJson(const core::Json& params,
                                                std::string_view source_name) {
  const core::JsonParams reader(params, source_name);
  ShottonPartsOptions options = ReadOptions(reader);
  reader.RejectUnknownKeys();
  return options;
}

core::Json ShottonPartsOptionsToJson(const ShottonPartsOptions& o) {
  return {{"num_trees", o.num_trees},
          {"max_depth", o.max_depth},
          {"pixels_per_image", o.pixels_per_image},
          {"candidate_features", o.candidate_features},
          {"candidate_thresholds", o.candidate_thresholds},
          {"min_samples_leaf", o.min_samples_leaf},
          {"max_offset_m", o.max_offset_m},
          {"validation_fraction", o.validation_fraction},
          {"seed", o.seed},
          {"grid",
           {{"probability_thresholds", o.grid_probability_thresholds},
            {"bandwidths_m", o.grid_bandwidths_m},
            {"push_backs_m", o.grid_push_backs_m}}},
          {"mean_shift",
           {{"max_seeds", o.mean_shift.max_seeds},
            {"max_points", o.mean_shift.max_points},
            {"max_iterations", o.mean_shift.max_iterations},
            {"tolerance", o.mean_shift.tolerance},
            {"max_modes", o.mean_shift.max_modes}}},
          {"fill_missing_joints", o.fill_missing_joints}};
}

}  // namespace posebench::methods
