// Level-wise (breadth-first) training of one tree: per level, the nodes that may split draw their
// candidates in blocks, score every candidate's thresholds (evaluate_thresholds.h), keep the best
// split per node and partition its samples; the nodes that do not split become leaves, fitted at
// the end. forest::Train (train.h) runs one TreeBuilder per tree.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/rng.h"
#include "core/thread_pool.h"
#include "forest/forest.h"
#include "forest/internal/candidate_thresholds.h"
#include "forest/internal/class_counts.h"
#include "forest/internal/evaluate_thresholds.h"
#include "forest/internal/tree_rng.h"
#include "forest/internal/tree_samples.h"
#include "forest/objectives.h"
#include "forest/train_options.h"

namespace posebench::forest::internal {

struct SplitChoice {
  double gain = -std::numeric_limits<double>::infinity();
  float threshold = 0.0f;
};

// What one tree's training adds to the summary, merged in tree order.
struct TreeStats {
  int64_t feature_evaluations = 0, num_leaves = 0;
  int max_depth_reached = 0;
  std::vector<double> gains;  // Of the accepted splits, in the order they were made.
};

// Trains tree `tree` of a forest; feature, objective and leaf model index the same samples
// 0..num_samples-1 and must outlive the builder. The tree depends only on the inputs, the
// options and the tree index, never on `threads` (the threads for its levels: 1 when trees train
// side by side).
template <typename Feature, typename Objective, typename LeafModel>
class TreeBuilder {
 public:
  using Params = typename Feature::Params;

  TreeBuilder(const Feature& feature, const Objective& objective, const LeafModel& leaf_model,
              int64_t num_samples, const TrainOptions& options, int tree, int threads)
      : feature_(feature),
        objective_(objective),
        leaf_model_(leaf_model),
        options_(options),
        t_(tree),
        threads_(threads),
        samples_(DrawTreeSamples(num_samples, options, tree)),
        scratch_(samples_.size()) {}

  void Build(Tree<Params>& tree, TreeStats& tally) {
    tree_ = &tree;
    tally_ = &tally;
    level_ = {{0, 0, static_cast<int64_t>(samples_.size()), 0}};
    tree.nodes.emplace_back();
    while (!level_.empty()) {
      const std::vector<int32_t> splittable = SplittableNodes();
      const std::vector<int> modes = DrawModes(splittable);
      PlanBlocks(splittable);
      SearchBlocks(splittable, modes);
      for (int32_t i : splittable) {
        const Open& o = level_[static_cast<size_t>(i)];
        tally.feature_evaluations += (o.end - o.begin) * options_.candidate_features;
      }
      SplitLevel(splittable);
    }
    FitLeaves();
  }

 private:
  // A node of the current level and its samples samples_[begin, end).
  struct Open {
    int32_t node;
    int64_t begin, end;
    int depth;
  };
  // A task: consecutive candidates first..first+count-1 of one node.
  struct Block {
    int32_t node;  // Index into splittable.
    int32_t first, count;
  };
  struct BlockResult {
    Params params{};
    SplitChoice choice;
  };
  struct SplitJob {
    int64_t begin, end;
    Params params;
    float threshold;
    int64_t mid = 0;
  };

  // Nodes that may split (indices into level_) get candidate_features candidates each.
  std::vector<int32_t> SplittableNodes() const {
    std::vector<int32_t> splittable;
    for (int32_t i = 0; i < static_cast<int32_t>(level_.size()); ++i) {
      const Open& o = level_[static_cast<size_t>(i)];
      const int64_t n = o.end - o.begin;
      if (o.depth < options_.max_depth && n >= options_.min_samples_split &&
          n >= 2 * int64_t{options_.min_samples_leaf})
        splittable.push_back(i);
    }
    return splittable;
  }

  // Each node's mode (which objective term it optimises) from its own statistics and stream.
  std::vector<int> DrawModes(const std::vector<int32_t>& splittable) const {
    std::vector<int> modes(splittable.size());
    core::ParallelFor(0, static_cast<int64_t>(splittable.size()), 16, [&](int64_t b, int64_t e) {
      std::vector<double> stats(static_cast<size_t>(objective_.stat_size()));
      for (int64_t j = b; j < e; ++j) {
        const Open& o = level_[static_cast<size_t>(splittable[static_cast<size_t>(j)])];
        // Only objectives that choose their mode from the node's statistics pay for them.
        if constexpr (ModeFromNodeStatsObjective<Objective>) {
          std::fill(stats.begin(), stats.end(), 0.0);
          for (int64_t i = o.begin; i < o.end; ++i)
            objective_.Add(samples_[static_cast<size_t>(i)], stats.data());
        }
        core::Rng rng = NodeRng(options_.seed, t_, o.node);
        modes[static_cast<size_t>(j)] = objective_.DrawMode(rng, stats.data());
      }
    });
    return modes;
  }

  // Tasks: blocks of consecutive candidates of one node, up to kBlockResponses responses. A
  // feature with a block response pass (ResponsesBlock) computes a whole block sample by sample,
  // so each sample's probes of all the block's candidates share its cache lines; plain Shannon
  // gathers the node's labels once per block. The blocks only group work: every candidate's
  // parameters, thresholds and gains are what they would be alone, so the forest depends neither
  // on them nor on the thread count.
  void PlanBlocks(const std::vector<int32_t>& splittable) {
    const int num_candidates = options_.candidate_features;
    const int64_t num_results = static_cast<int64_t>(splittable.size()) * num_candidates;
    constexpr int64_t kBlockResponses = int64_t{1} << 20;
    blocks_.clear();
    node_first_block_.clear();
    // Enough blocks for every thread, several each, where a level has few nodes.
    const int64_t parallel_block =
        std::max<int64_t>(1, num_results / (4 * static_cast<int64_t>(threads_)));
    for (size_t j = 0; j < splittable.size(); ++j) {
      const Open& o = level_[static_cast<size_t>(splittable[j])];
      const int64_t per_block =
          std::min(parallel_block,
                   std::clamp<int64_t>(kBlockResponses / (o.end - o.begin), 1, num_candidates));
      node_first_block_.push_back(static_cast<int32_t>(blocks_.size()));
      for (int c = 0; c < num_candidates; c += static_cast<int>(per_block))
        blocks_.push_back({static_cast<int32_t>(j), c,
                           static_cast<int32_t>(std::min<int64_t>(per_block, num_candidates - c))});
    }
    node_first_block_.push_back(static_cast<int32_t>(blocks_.size()));
  }

  // Each block's best candidate (the first of its highest gain) only: a level's results per
  // candidate took tens of MB, zeroed every level.
  void SearchBlocks(const std::vector<int32_t>& splittable, const std::vector<int>& modes) {
    constexpr bool kBlockFeature = requires(const Feature& f, std::span<const Params> ps,
                                            std::span<const uint32_t> ss, float* out) {
      f.ResponsesBlock(ps, ss, out);
    };
    block_results_.assign(blocks_.size(), BlockResult{});
    core::ParallelFor(0, static_cast<int64_t>(blocks_.size()), 1, [&](int64_t b, int64_t e) {
      thread_local std::vector<float> responses;
      thread_local std::vector<double> bins;
      thread_local std::vector<int64_t> counts;
      thread_local std::vector<double> gains;
      thread_local std::vector<float> thresholds, pool;
      thread_local std::vector<core::Rng> rngs;
      thread_local std::vector<Params> params;
      for (int64_t k = b; k < e; ++k) {
        const Block& block = blocks_[static_cast<size_t>(k)];
        const auto j = static_cast<size_t>(block.node);
        const Open& o = level_[static_cast<size_t>(splittable[j])];
        const std::span<const uint32_t> node_samples(samples_.data() + o.begin,
                                                     static_cast<size_t>(o.end - o.begin));
        const size_t n = node_samples.size();
        rngs.clear();
        params.clear();
        for (int q = 0; q < block.count; ++q) {
          rngs.push_back(CandidateRng(options_.seed, t_, o.node, block.first + q));
          params.push_back(feature_.Draw(rngs.back()));
        }
        responses.resize(n * static_cast<size_t>(block.count));
        const int32_t* node_labels = nullptr;
        int node_classes = 0;
        if constexpr (UnitWeightLabelObjective<Objective>) {
          if (const int32_t* labels = objective_.UnitWeightLabels()) {
            thread_local std::vector<int32_t> gathered;
            gathered.resize(n);
            node_classes = GatherPresentClasses(labels, node_samples, objective_.num_classes(),
                                                gathered.data());
            node_labels = gathered.data();
          }
        }
        if constexpr (kBlockFeature) {
          feature_.ResponsesBlock(params, node_samples, responses.data());
        } else if constexpr (requires(const Feature& f, const Params& p, float* out) {
                               f.Responses(p, node_samples, out);
                             }) {
          for (int q = 0; q < block.count; ++q)
            feature_.Responses(params[static_cast<size_t>(q)], node_samples,
                               responses.data() + static_cast<size_t>(q) * n);
        } else {
          for (int q = 0; q < block.count; ++q)
            for (size_t i = 0; i < n; ++i)
              responses[static_cast<size_t>(q) * n + i] =
                  feature_.Response(params[static_cast<size_t>(q)], node_samples[i]);
        }
        BlockResult& best = block_results_[static_cast<size_t>(k)];
        for (int q = 0; q < block.count; ++q) {
          SplitChoice choice;
          const std::span<const float> candidate(responses.data() + static_cast<size_t>(q) * n, n);
          ChooseThresholds(candidate, options_.candidate_thresholds, options_.threshold_mode,
                           rngs[static_cast<size_t>(q)], thresholds, pool);
          if (thresholds.empty()) continue;
          gains.resize(thresholds.size());
          // The block's best gain so far: an objective with a bound on a candidate's gains
          // (MSIG) skips the exact scoring of a candidate that cannot beat it.
          EvaluateThresholds(objective_, node_samples, candidate, thresholds, modes[j],
                             options_.min_samples_leaf, bins, counts, gains, node_labels,
                             node_classes, best.choice.gain);
          for (size_t i = 0; i < thresholds.size(); ++i) {
            if (gains[i] > choice.gain) choice = {gains[i], thresholds[i]};
          }
          if (choice.gain > best.choice.gain) best = {params[static_cast<size_t>(q)], choice};
        }
      }
    });
  }

  // Best candidate per node (ties to the lowest candidate: blocks hold consecutive candidates,
  // and each block's best is its first of the highest gain); nodes without a split above min_gain
  // become leaves, the others split, their samples partitioned, children in level order.
  void SplitLevel(const std::vector<int32_t>& splittable) {
    Tree<Params>& tree = *tree_;
    std::vector<Open> next;
    std::vector<int> best_of(level_.size(), -1);
    for (size_t j = 0; j < splittable.size(); ++j) {
      int best = -1;
      double best_gain = options_.min_gain;
      for (int32_t k = node_first_block_[j]; k < node_first_block_[j + 1]; ++k) {
        const double g = block_results_[static_cast<size_t>(k)].choice.gain;
        if (g > best_gain) {
          best_gain = g;
          best = k;
        }
      }
      best_of[static_cast<size_t>(splittable[j])] = best;
    }
    std::vector<SplitJob> jobs;
    for (size_t i = 0; i < level_.size(); ++i) {
      const Open& o = level_[i];
      if (best_of[i] < 0) {
        tree.nodes[static_cast<size_t>(o.node)].child =
            -1 - static_cast<int32_t>(leaves_to_fit_.size());
        leaves_to_fit_.push_back(o);
        continue;
      }
      const BlockResult& r = block_results_[static_cast<size_t>(best_of[i])];
      Node<Params>& node = tree.nodes[static_cast<size_t>(o.node)];
      node.params = r.params;
      node.threshold = r.choice.threshold;
      node.child = static_cast<int32_t>(tree.nodes.size());
      tree.nodes.emplace_back();
      tree.nodes.emplace_back();
      jobs.push_back({o.begin, o.end, r.params, r.choice.threshold});
      tally_->gains.push_back(r.choice.gain);
      tally_->max_depth_reached = std::max(tally_->max_depth_reached, o.depth + 1);
    }
    // Stable partition of each split node's samples into left then right.
    core::ParallelFor(0, static_cast<int64_t>(jobs.size()), 1, [&](int64_t b, int64_t e) {
      for (int64_t k = b; k < e; ++k) {
        SplitJob& job = jobs[static_cast<size_t>(k)];
        int64_t l = job.begin;
        int64_t rr = job.begin;
        for (int64_t i = job.begin; i < job.end; ++i) {
          const uint32_t s = samples_[static_cast<size_t>(i)];
          if (feature_.Response(job.params, s) < job.threshold)
            samples_[static_cast<size_t>(l++)] = s;
          else
            scratch_[static_cast<size_t>(rr++)] = s;
        }
        std::copy(scratch_.begin() + job.begin, scratch_.begin() + rr, samples_.begin() + l);
        job.mid = l;
      }
    });
    size_t job_index = 0;
    for (size_t i = 0; i < level_.size(); ++i) {
      if (best_of[i] < 0) continue;
      const Open& o = level_[i];
      const SplitJob& job = jobs[job_index++];
      const int32_t left = tree.nodes[static_cast<size_t>(o.node)].child;
      next.push_back({left, o.begin, job.mid, o.depth + 1});
      next.push_back({left + 1, job.mid, o.end, o.depth + 1});
    }
    level_ = std::move(next);
  }

  // The leaf model fitted to every leaf's samples, in leaf-index order.
  void FitLeaves() {
    Tree<Params>& tree = *tree_;
    const int leaf_size = leaf_model_.leaf_size();
    tree.leaf_data.assign(leaves_to_fit_.size() * static_cast<size_t>(leaf_size), 0.0f);
    core::ParallelFor(0, static_cast<int64_t>(leaves_to_fit_.size()), 1, [&](int64_t b, int64_t e) {
      for (int64_t k = b; k < e; ++k) {
        const Open& o = leaves_to_fit_[static_cast<size_t>(k)];
        core::Rng rng = LeafRng(options_.seed, t_, o.node);
        leaf_model_.Fit(std::span<const uint32_t>(samples_.data() + o.begin,
                                                  static_cast<size_t>(o.end - o.begin)),
                        rng, tree.leaf_data.data() + k * leaf_size);
      }
    });
    tally_->num_leaves = static_cast<int64_t>(leaves_to_fit_.size());
  }

  const Feature& feature_;
  const Objective& objective_;
  const LeafModel& leaf_model_;
  const TrainOptions& options_;
  const int t_;
  const int threads_;
  std::vector<uint32_t> samples_;  // The tree's samples, partitioned node by node.
  std::vector<uint32_t> scratch_;
  Tree<Params>* tree_ = nullptr;
  TreeStats* tally_ = nullptr;
  std::vector<Open> level_;
  std::vector<Open> leaves_to_fit_;  // In leaf-index order.
  // Reused across levels: the tasks (blocks of candidates), each node's first block, results.
  std::vector<Block> blocks_;
  std::vector<int32_t> node_first_block_;
  std::vector<BlockResult> block_results_;
};

}  // namespace posebench::forest::internal
