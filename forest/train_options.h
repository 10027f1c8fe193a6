// What training a forest takes and reports: TrainOptions (Ceres-style, every member defaulted)
// and TrainSummary, for forest::Train (train.h).
#pragma once

#include <cstdint>

namespace posebench::forest {

enum class ThresholdMode {
  kQuantiles,  // Thresholds at evenly spaced order statistics of a random subsample of responses.
  kUniform,    // Thresholds uniform at random in the node's response range.
};

struct TrainOptions {
  int num_trees = 3;
  int max_depth = 20;             // Root has depth 0; a tree of max_depth d has <= 2^d leaves.
  int min_samples_leaf = 1;       // Splits leaving fewer samples on one side are rejected.
  int min_samples_split = 2;      // Nodes with fewer samples become leaves.
  int candidate_features = 100;   // Fresh random features drawn per node.
  int candidate_thresholds = 32;  // Thresholds tried per candidate feature.
  ThresholdMode threshold_mode = ThresholdMode::kQuantiles;
  int64_t samples_per_tree = 0;  // Samples drawn per tree; 0 means all of them.
  bool bootstrap = false;        // Draw them with replacement (bagging) instead of without.
  double min_gain = 1e-9;        // A split must reduce the impurity per sample by more than this.
  uint64_t seed = 1;
};

struct TrainSummary {
  double elapsed_s = 0.0;
  int64_t num_nodes = 0;
  int64_t num_leaves = 0;
  int max_depth_reached = 0;
  int64_t num_splits = 0;
  double mean_gain = 0.0;  // Over all accepted splits.
  double max_gain = 0.0;
  double min_gain = 0.0;
  int64_t feature_evaluations = 0;  // Responses computed while searching for splits.
};

}  // namespace posebench::forest
