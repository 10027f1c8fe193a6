#include "methods/internal/proposal_tuning.h"

#include <cmath>
#include <string>

#include "bodymodels/skeleton.h"
#include "core/thread_pool.h"

namespace posebench::methods::internal {

ValidationSet ReadValidationSet(const scenes::HumanDataset& data, int64_t first_frame,
                                int64_t num_frames, const PartForest& forest,
                                float max_offset_px_m) {
  ValidationSet set;
  set.frames.resize(static_cast<size_t>(num_frames));
  set.ground_truth.resize(static_cast<size_t>(num_frames));
  set.visible = metrics::VisibilityMask(num_frames, kNumJoints);
  core::ParallelFor(0, num_frames, 1, [&](int64_t b, int64_t e) {
    for (int64_t v = b; v < e; ++v) {
      const scenes::HumanFrame frame =
          data.Read(first_frame + v, {.depth = true, .parts = false, .mask = true});
      Foreground fg = ExtractForeground(frame);
      const auto i = static_cast<size_t>(v);
      set.frames[i].probabilities = PartProbabilities(forest, max_offset_px_m, fg);
      set.frames[i].points_m = std::move(fg.points_m);
      metrics::JointSet& truth = set.ground_truth[i];
      truth.resize(static_cast<Eigen::Index>(frame.joints_camera_m.size()), 3);
      for (size_t j = 0; j < frame.joints_camera_m.size(); ++j)
        truth.row(static_cast<Eigen::Index>(j)) = frame.joints_camera_m[j];
      for (int j = 0; j < kNumJoints; ++j)
        set.visible(v, j) = frame.joint_visible[static_cast<size_t>(j)] != 0;
    }
  });
  return set;
}

ProposalTuning TuneProposals(const ValidationSet& validation, const ShottonPartsOptions& options) {
  const auto num_frames = static_cast<int64_t>(validation.frames.size());
  struct Candidate {
    ProposalParams params;
    std::vector<double> ap;  // Per joint.
  };
  std::vector<Candidate> candidates;
  for (double lambda : options.grid_probability_thresholds) {
    for (double bandwidth : options.grid_bandwidths_m) {
      // The modes depend on the threshold and bandwidth only; push-back moves them afterwards.
      const std::vector<ProposalParams> grid(kNumJoints, {lambda, bandwidth, 0.0});
      std::vector<std::vector<std::vector<Mode>>> modes(static_cast<size_t>(num_frames));
      core::ParallelFor(0, num_frames, 1, [&](int64_t b, int64_t e) {
        for (int64_t v = b; v < e; ++v) {
          const ValidationSet::Frame& frame = validation.frames[static_cast<size_t>(v)];
          modes[static_cast<size_t>(v)] =
              ProposeJoints(frame.points_m, frame.probabilities, grid, options.mean_shift);
        }
      });
      for (double push_back : options.grid_push_backs_m) {
        std::vector<metrics::JointProposal> proposals;
        for (int64_t v = 0; v < num_frames; ++v) {
          for (int j = 0; j < kNumJoints; ++j) {
            for (const Mode& m : modes[static_cast<size_t>(v)][static_cast<size_t>(j)])
              proposals.push_back({v, j, PushBack(m.position_m, push_back), m.confidence});
          }
        }
        candidates.push_back({{lambda, bandwidth, push_back},
                              metrics::AveragePrecisionPerJoint(
                                  validation.ground_truth, validation.visible, proposals, 0.1)});
      }
    }
  }
  ProposalTuning tuning;
  tuning.grid_settings = static_cast<int64_t>(candidates.size());
  double ap_sum = 0.0;
  int ap_count = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto jj = static_cast<size_t>(j);
    double best = -1.0;
    for (const Candidate& c : candidates) {
      const double ap = c.ap[jj];
      if (std::isfinite(ap) && ap > best) {
        best = ap;
        tuning.chosen[jj] = c.params;
      }
    }
    if (best >= 0.0) {
      tuning.validation_ap[jj] = best;
      ap_sum += best;
      ++ap_count;
    }
  }
  tuning.validation_map = ap_count > 0 ? ap_sum / ap_count : 0.0;
  return tuning;
}

core::Json ProposalTuningToJson(const ProposalTuning& tuning) {
  core::Json json = core::Json::array();
  for (int j = 0; j < kNumJoints; ++j) {
    const auto jj = static_cast<size_t>(j);
    const ProposalParams& p = tuning.chosen[jj];
    json.push_back(
        {{"joint", std::string(bodymodels::JointName(j))},
         {"parts", JointParts()[jj]},
         {"probability_threshold", p.probability_threshold},
         {"bandwidth_m", p.bandwidth_m},
         {"push_back_m", p.push_back_m},
         {"validation_ap",
          tuning.validation_ap[jj] ? core::Json(*tuning.validation_ap[jj]) : core::Json(nullptr)}});
  }
  return json;
}

}  // namespace posebench::methods::internal
