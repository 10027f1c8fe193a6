// The parameters of the correspondence forests `vitruvian_parts` and `msig_corr`
// (methods/correspondence_forest.h): the tree structure (grown on the first structure_fraction
// of the training frames), the leaf repopulation (all training frames) and the leaves' mean-shift
// modes, read from a YAML config (ResolveParams) or from the resolved JSON a model file carries,
// with the same keys and checks.
#pragma once

#include <cstdint>
#include <string_view>

#include "core/config.h"
#include "core/json.h"

namespace posebench::methods {

struct CorrespondenceForestOptions {
  // Structure (MSIG paper §5.1.1: 3 trees of depth 20; Shotton 2011's 2,000 pixels per image,
  // 2,000 candidate features and 50 thresholds).
  int num_trees = 3;
  int max_depth = 20;
  int pixels_per_image = 2000;
  int candidate_features = 2000;
  int candidate_thresholds = 50;
  int min_samples_leaf = 1;
  // Probe offsets uniform in [-o, o]^2 with o = max_offset_m * fx (pixel * metres), as
  // shotton_parts.
  double max_offset_m = 0.25;
  // The first structure_fraction of the training frames grow the trees; every training frame
  // repopulates the leaves (the paper grows each tree on 5,000 images and repopulates from
  // 20,000: a quarter).
  double structure_fraction = 0.25;
  int repopulate_pixels_per_image = 2000;
  // Leaf modes (Taylor et al. 2012): weighted mean shift of the Vitruvian-embedding points of a
  // reservoir of the leaf's pixels with a Gaussian kernel of bandwidth_m; the strongest mode is
  // projected to its nearest base-mesh vertex (MSIG paper §4.3).
  double mode_bandwidth_m = 0.05;
  int mode_reservoir = 100;
  int mode_max_iterations = 50;
  uint64_t seed = 1;
};

// Reads the options from a config map (unknown keys are left for the caller's RejectUnknownKeys).
CorrespondenceForestOptions CorrespondenceForestOptionsFromConfig(const core::ConfigNode& node);
// Reads the options from a JSON object (CorrespondenceForestOptionsToJson's form; absent keys take
// their defaults); a bad or unknown key is a bad-input Error "<source_name>: <key>: <what>".
CorrespondenceForestOptions CorrespondenceForestOptionsFromJson(const core::Json& params,
                                                                std::string_view source_name);
core::Json CorrespondenceForestOptionsToJson(const CorrespondenceForestOptions& options);

}  // namespace posebench::methods
