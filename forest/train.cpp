#include "forest/train.h"

#include <cmath>

#include "core/error.h"

namespace posebench::forest::internal {

void ValidateOptions(const TrainOptions& o, int64_t num_samples) {
  auto bad = [](const char* key, const char* what) { throw core::Error::BadInput(key, what); };
  if (num_samples <= 0) bad("forest.samples", "no training samples");
  if (num_samples > int64_t{1} << 31) bad("forest.samples", "at most 2^31 samples");
  if (o.num_trees < 1) bad("forest.num_trees", "must be >= 1");
  if (o.max_depth < 0 || o.max_depth > 30) bad("forest.max_depth", "must be in [0, 30]");
  if (o.min_samples_leaf < 1) bad("forest.min_samples_leaf", "must be >= 1");
  if (o.min_samples_split < 2) bad("forest.min_samples_split", "must be >= 2");
  if (o.candidate_features < 1) bad("forest.candidate_features", "must be >= 1");
  if (o.candidate_thresholds < 1) bad("forest.candidate_thresholds", "must be >= 1");
  if (o.samples_per_tree < 0) bad("forest.samples_per_tree", "must be >= 0");
  if (!o.bootstrap && o.samples_per_tree > num_samples)
    bad("forest.samples_per_tree", "exceeds the samples available without bootstrap");
  if (!std::isfinite(o.min_gain)) bad("forest.min_gain", "must be finite");
}

}  // namespace posebench::forest::internal
