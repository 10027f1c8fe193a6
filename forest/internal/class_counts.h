// Integer class counts for plain (unit-weight) Shannon scoring: a node's labels over only the
// classes it holds, and the count-weighted entropy of a histogram, bit for bit what
// WeightedClassEntropy gives for the same counts as doubles.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "forest/internal/x_log_x.h"

namespace posebench::forest::internal {

// WeightedClassEntropy (n ln n - sum_c c ln c) of integer counts, bit-identical to it on the same
// counts (zero classes add exactly 0, so they need no branch); table = XLogXTable().
inline double WeightedCountEntropy(const int32_t* counts, int num_classes, const double* table) {
  int64_t n = 0;
  double sum = 0.0;
  for (int c = 0; c < num_classes; ++c) {
    n += counts[c];
    sum += XLogXOfCount(counts[c], table);
  }
  return XLogXOfCount(n, table) - sum;
}

// out[i] = the rank of labels[samples[i]] among the classes present in the samples (classes in
// increasing order): a node's class counts over only the classes it holds. Returns how many there
// are. The entropies of the counts are bit for bit those over all num_classes classes: an absent
// class adds x ln x = +0.0 to a non-negative sum, which leaves it unchanged.
inline int GatherPresentClasses(const int32_t* labels, std::span<const uint32_t> samples,
                                int num_classes, int32_t* out) {
  thread_local std::vector<int32_t> rank;
  rank.assign(static_cast<size_t>(num_classes), 0);
  for (size_t i = 0; i < samples.size(); ++i) {
    const int32_t label = labels[samples[i]];
    out[i] = label;
    rank[static_cast<size_t>(label)] = 1;
  }
  int32_t present = 0;
  for (int32_t& r : rank) {
    const int32_t here = r;
    r = present;
    present += here;
  }
  for (size_t i = 0; i < samples.size(); ++i) out[i] = rank[static_cast<size_t>(out[i])];
  return present;
}

}  // namespace posebench::forest::internal
