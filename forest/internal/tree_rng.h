// The random streams of one tree's training, keyed by what they draw (core/rng.h): a node's
// mode, a split candidate's feature parameters and thresholds, a leaf model's own draws. Keyed by
// (seed, tree, node[, candidate]), never by thread, so forests do not depend on scheduling.
#pragma once

#include <cstdint>

#include "core/rng.h"

namespace posebench::forest::internal {

// The node's DrawMode.
inline core::Rng NodeRng(uint64_t seed, int tree, int64_t node) {
  return core::Rng::ForItem(
      seed, core::RngStream::kForestNode,
      core::HashCombine(static_cast<uint64_t>(tree), static_cast<uint64_t>(node)));
}

// Candidate `candidate` of the node: its feature parameters, then its thresholds.
inline core::Rng CandidateRng(uint64_t seed, int tree, int64_t node, int candidate) {
  return core::Rng::ForItem(
      seed, core::RngStream::kForestCandidate,
      core::HashCombine(core::HashCombine(static_cast<uint64_t>(tree), static_cast<uint64_t>(node)),
                        static_cast<uint64_t>(candidate)));
}

// The leaf model's draws for the leaf (reservoir sampling, mean-shift starts).
inline core::Rng LeafRng(uint64_t seed, int tree, int64_t node) {
  return core::Rng::ForItem(
      seed, core::RngStream::kForestLeaf,
      core::HashCombine(static_cast<uint64_t>(tree), static_cast<uint64_t>(node)));
}

}  // namespace posebench::forest::internal
