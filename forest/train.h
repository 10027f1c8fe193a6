// Training of a decision forest from three compile-time parts: a Feature (random parameters, a
// response per sample), an Objective (per-bin statistics and a split score; its contract is in
// objectives.h) and a LeafModel (outputs built from a leaf's samples). The caller promises that
// feature, objective and leaf model all index the same samples 0..num_samples-1. Trees grow level
// by level (breadth-first, internal/tree_builder.h); no virtual call per sample.
#pragma once

#include <algorithm>
#include <concepts>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/error.h"  // Train throws core::Error on bad options.
#include "core/rng.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "forest/forest.h"
#include "forest/internal/tree_builder.h"
#include "forest/objectives.h"
#include "forest/train_options.h"

namespace posebench::forest {

// Params Draw(core::Rng&) const: fresh random parameters; float Response(const Params&, uint32_t
// sample) const. Optional fast paths: Responses(params, samples, out) for one candidate over a
// node, ResponsesBlock(params, samples, out) for a block of candidates, sample by sample.
template <typename F>
concept ForestFeature = requires(const F f, core::Rng& rng, const typename F::Params& p) {
  { f.Draw(rng) } -> std::same_as<typename F::Params>;
  { f.Response(p, uint32_t{0}) } -> std::convertible_to<float>;
  { F::kTag } -> std::convertible_to<uint32_t>;
};

// int leaf_size() const; void Fit(std::span<const uint32_t> samples, core::Rng&, float* out)
// const writes leaf_size floats.
template <typename L>
concept ForestLeafModel = requires(const L l, std::span<const uint32_t> samples, core::Rng& rng,
                                   float* out) {
  { l.leaf_size() } -> std::convertible_to<int>;
  l.Fit(samples, rng, out);
  { L::kTag } -> std::convertible_to<uint32_t>;
};

namespace internal {
void ValidateOptions(const TrainOptions& options, int64_t num_samples);
}  // namespace internal

// Trains options.num_trees trees. Deterministic: the forest depends only on the inputs and
// options (randomness keyed by (seed, tree, node, candidate)), never on the thread count.
template <ForestFeature Feature, ForestObjective Objective, ForestLeafModel LeafModel>
Forest<typename Feature::Params> Train(const Feature& feature, const Objective& objective,
                                       const LeafModel& leaf_model, int64_t num_samples,
                                       const TrainOptions& options,
                                       TrainSummary* summary = nullptr) {
  using Params = typename Feature::Params;
  internal::ValidateOptions(options, num_samples);
  const auto start = core::SteadyClock::now();
  Forest<Params> forest;
  forest.tags = {Feature::kTag, Objective::kTag, LeafModel::kTag};
  forest.leaf_size = leaf_model.leaf_size();
  TrainSummary sum;
  double gain_total = 0.0;
  sum.min_gain = std::numeric_limits<double>::infinity();

  std::vector<Tree<Params>> trees(static_cast<size_t>(options.num_trees));
  std::vector<internal::TreeStats> tree_stats(static_cast<size_t>(options.num_trees));
  // Trains tree t with `threads` threads for its levels (1 when trees run side by side).
  auto train_tree = [&](int t, int threads) {
    internal::TreeBuilder<Feature, Objective, LeafModel> builder(feature, objective, leaf_model,
                                                                 num_samples, options, t, threads);
    builder.Build(trees[static_cast<size_t>(t)], tree_stats[static_cast<size_t>(t)]);
  };
  // Whole rounds of `threads` trees train side by side, one tree per thread (each tree's levels
  // inline: a nested ParallelFor runs on its caller), which keeps every thread busy through the
  // small top levels and the serial steps between levels; the trees left over train one after
  // the other with their levels in parallel. Each tree depends only on its own randomness, so
  // the forest is the same either way.
  const int threads = core::DefaultThreadCount();
  const int side_by_side = threads > 1 ? options.num_trees / threads * threads : 0;
  core::ParallelFor(0, side_by_side, 1, [&](int64_t b, int64_t e) {
    for (int64_t t = b; t < e; ++t) train_tree(static_cast<int>(t), 1);
  });
  for (int t = side_by_side; t < options.num_trees; ++t) train_tree(t, threads);
  for (int t = 0; t < options.num_trees; ++t) {
    Tree<Params>& tree = trees[static_cast<size_t>(t)];
    const internal::TreeStats& tally = tree_stats[static_cast<size_t>(t)];
    sum.feature_evaluations += tally.feature_evaluations;
    sum.max_depth_reached = std::max(sum.max_depth_reached, tally.max_depth_reached);
    for (const double g : tally.gains) {
      ++sum.num_splits;
      gain_total += g;
      sum.max_gain = std::max(sum.max_gain, g);
      sum.min_gain = std::min(sum.min_gain, g);
    }
    sum.num_nodes += static_cast<int64_t>(tree.nodes.size());
    sum.num_leaves += tally.num_leaves;
    forest.trees.push_back(std::move(tree));
  }
  if (sum.num_splits > 0)
    sum.mean_gain = gain_total / static_cast<double>(sum.num_splits);
  else
    sum.min_gain = 0.0;
  sum.elapsed_s = core::SecondsSince(start);
  if (summary != nullptr) *summary = sum;
  return forest;
}

}  // namespace posebench::forest
