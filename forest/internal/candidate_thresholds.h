// The candidate thresholds of one split candidate, drawn from its responses over the node's
// samples (TrainOptions::threshold_mode, candidate_thresholds).
#pragma once

#include <span>
#include <vector>

#include "core/rng.h"
#include "forest/train_options.h"

namespace posebench::forest::internal {

// The candidate thresholds for one feature, sorted ascending and distinct, from its responses;
// `pool` is scratch.
void ChooseThresholds(std::span<const float> responses, int count, ThresholdMode mode,
                      core::Rng& rng, std::vector<float>& thresholds, std::vector<float>& pool);

}  // namespace posebench::forest::internal
