// The samples one tree trains on: all of them, a subset without replacement, or a bootstrap
// (TrainOptions::samples_per_tree, bootstrap), drawn from the tree's own stream.
#pragma once

#include <cstdint>
#include <vector>

#include "forest/train_options.h"

namespace posebench::forest::internal {

// Sorted sample indices of tree `tree` (a bootstrap repeats indices).
std::vector<uint32_t> DrawTreeSamples(int64_t num_samples, const TrainOptions& options, int tree);

}  // namespace posebench::forest::internal
