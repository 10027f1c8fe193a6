// Proposal-parameter tuning of `shotton_parts` (Shotton et al. 2011, joint proposals: the
// probability threshold, bandwidth and push-back tuned on held-out images): each validation frame's
// part probabilities are computed once, then every setting of the grid is scored per joint by
// average precision at 0.1 m and each joint keeps its best.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/json.h"
#include "methods/internal/part_forest.h"
#include "methods/joint_proposals.h"
#include "methods/shotton_parts_options.h"
#include "metrics/joint_metrics.h"
#include "scenes/human_dataset.h"

namespace posebench::methods::internal {

// The validation frames with the forest's output, each frame read once.
struct ValidationSet {
  struct Frame {
    std::vector<Eigen::Vector3d> points_m;  // Foreground, camera frame.
    std::vector<float> probabilities;       // points x kNumParts, row-major, P(c | x).
  };
  std::vector<Frame> frames;
  std::vector<metrics::JointSet> ground_truth;  // Per frame, kNumJoints x 3.
  metrics::VisibilityMask visible;              // frames x kNumJoints.
};
// Frames [first_frame, first_frame + num_frames) of `data` through `forest`.
ValidationSet ReadValidationSet(const scenes::HumanDataset& data, int64_t first_frame,
                                int64_t num_frames, const PartForest& forest,
                                float max_offset_px_m);

struct ProposalTuning {
  // Per joint the grid setting with the highest validation AP (ties: first in grid order); a
  // joint never visible in validation keeps Shotton's published values.
  std::array<ProposalParams, kNumJoints> chosen;
  std::array<std::optional<double>, kNumJoints> validation_ap;  // nullopt: never visible.
  int64_t grid_settings = 0;
  double validation_map = 0.0;  // Mean of the joints' validation APs (0 when none has one).
};
// Scores options' grid (probability thresholds x bandwidths x push-backs, mean shift with
// options.mean_shift) on `validation`.
ProposalTuning TuneProposals(const ValidationSet& validation, const ShottonPartsOptions& options);

// The model file's "proposals" metadata: per joint its name, parts, chosen parameters and
// validation AP (null when it has none).
core::Json ProposalTuningToJson(const ProposalTuning& tuning);

}  // namespace posebench::methods::internal
