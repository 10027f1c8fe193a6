// The parameters of the `shotton_parts` method (methods/shotton_parts.h): the body-part forest,
// the proposal grid and the missing-joint fallback, read once from a YAML config (ResolveParams)
// or from the resolved JSON a training run and a model file carry, with the same keys and checks.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "core/config.h"
#include "core/json.h"
#include "methods/joint_proposals.h"

namespace posebench::methods {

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
// Reads the options from a JSON object (ShottonPartsOptionsToJson's form; absent keys take their
// defaults); a bad or unknown key is a bad-input Error "<source_name>: <key>: <what>".
ShottonPartsOptions ShottonPartsOptionsFromJson(const core::Json& params,
                                                std::string_view source_name);
core::Json ShottonPartsOptionsToJson(const ShottonPartsOptions& options);

}  // namespace posebench::methods
