// Scoring one candidate feature: the gains of all its thresholds from the node's samples, their
// responses and the objective, through the objective's fast path where it has one (objectives.h).
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "forest/internal/class_counts.h"
#include "forest/internal/threshold_bins.h"
#include "forest/internal/x_log_x.h"
#include "forest/objectives.h"

namespace posebench::forest::internal {

// Scores every threshold of one candidate feature in one pass: each sample's statistics go into
// the bin of thresholds <= its response (O(n log T)), then prefix sums over the T + 1 bins give
// every left/right split (O(T * stat)). gains[k] is the impurity reduction per sample for "left if
// response < thresholds[k]" (paper eqs: MSIG Eq. 5, stereo Eq. 2), or -inf when one side has fewer
// than min_samples_leaf samples. node_labels / node_classes: for plain Shannon, the samples'
// labels as GatherPresentClasses gives them and its count, when the caller has them already.
// prune_below: the best gain the caller already has; an objective that can bound a candidate's
// gains (MSIG) may then give every threshold -inf instead of scoring a candidate that cannot
// reach it, which changes no choice.
template <typename Objective>
void EvaluateThresholds(const Objective& objective, std::span<const uint32_t> samples,
                        std::span<const float> responses, std::span<const float> thresholds,
                        int mode, int min_samples_leaf, std::vector<double>& bins,
                        std::vector<int64_t>& counts, std::span<double> gains,
                        const int32_t* node_labels = nullptr, int node_classes = 0,
                        double prune_below = -std::numeric_limits<double>::infinity()) {
  const size_t num_bins = thresholds.size() + 1;
  const size_t t = thresholds.size();
  thread_local ThresholdBins search;
  search.Build(thresholds, samples.size());
  // Unweighted class counts (Shannon, PARTS) in integers: the same gains as the double path
  // below, bit for bit (WeightedCountEntropy), at a fraction of the cost.
  if constexpr (UnitWeightLabelObjective<Objective>) {
    if (const int32_t* labels = objective.UnitWeightLabels()) {
      // The node's labels over its present classes, gathered once per node when the caller
      // passes them.
      thread_local std::vector<int32_t> own_labels;
      if (node_labels == nullptr) {
        own_labels.resize(samples.size());
        node_classes =
            GatherPresentClasses(labels, samples, objective.num_classes(), own_labels.data());
        node_labels = own_labels.data();
      }
      const auto c = static_cast<size_t>(node_classes);
      thread_local std::vector<int32_t> hist;
      thread_local std::vector<int32_t> right;
      hist.assign(num_bins * c, 0);
      right.resize(c);
      int32_t* h = hist.data();
      size_t i = 0;
      for (; i + 4 <= samples.size(); i += 4) {
        size_t bin[4];
        search.Bin4(responses.data() + i, bin);
        for (size_t q = 0; q < 4; ++q) ++h[bin[q] * c + static_cast<size_t>(node_labels[i + q])];
      }
      for (; i < samples.size(); ++i)
        ++h[search.Bin(responses[i]) * c + static_cast<size_t>(node_labels[i])];
      for (size_t b = 1; b < num_bins; ++b)
        for (size_t k = 0; k < c; ++k) h[b * c + k] += h[(b - 1) * c + k];
      const double* table = XLogXTable();
      const int32_t* total = h + t * c;
      const auto n = static_cast<int64_t>(samples.size());
      const double parent = WeightedCountEntropy(total, static_cast<int>(c), table);
      int64_t n_left = 0;
      for (size_t k = 0; k < t; ++k) {
        const int32_t* left = h + k * c;
        n_left = 0;
        for (size_t j = 0; j < c; ++j) {
          n_left += left[j];
          right[j] = total[j] - left[j];
        }
        if (n_left < min_samples_leaf || n - n_left < min_samples_leaf) {
          gains[k] = -std::numeric_limits<double>::infinity();
          continue;
        }
        gains[k] = (parent - WeightedCountEntropy(left, static_cast<int>(c), table) -
                    WeightedCountEntropy(right.data(), static_cast<int>(c), table)) /
                   static_cast<double>(n);
      }
      return;
    }
  }
  // Sweep objectives over a point set (MSIG): the objective scores every threshold from the
  // samples' threshold bins (MsigObjective::SweepSamples, O(n + occupied cells * M)).
  if constexpr (SweepObjective<Objective>) {
    thread_local std::vector<uint32_t> sample_bins;
    sample_bins.resize(samples.size());
    counts.assign(num_bins, 0);
    size_t i = 0;
    for (; i + 4 <= samples.size(); i += 4) {
      size_t bin[4];
      search.Bin4(responses.data() + i, bin);
      for (size_t q = 0; q < 4; ++q) {
        sample_bins[i + q] = static_cast<uint32_t>(bin[q]);
        ++counts[bin[q]];
      }
    }
    for (; i < samples.size(); ++i) {
      const size_t lo = search.Bin(responses[i]);
      sample_bins[i] = static_cast<uint32_t>(lo);
      ++counts[lo];
    }
    for (size_t b = 1; b < num_bins; ++b) counts[b] += counts[b - 1];
    const int64_t n_total = counts[t];
    thread_local std::vector<double> left_wi, right_wi;
    left_wi.resize(t + 1);
    right_wi.resize(t + 1);
    if (!objective.SweepSamples(samples, sample_bins, num_bins, left_wi, right_wi, prune_below)) {
      std::fill(gains.begin(), gains.end(), -std::numeric_limits<double>::infinity());
      return;
    }
    const double parent_wi = right_wi[t];  // Everything on one side: the node itself.
    for (size_t k = 0; k < t; ++k) {
      const int64_t n_left = counts[k];
      gains[k] = n_left < min_samples_leaf || n_total - n_left < min_samples_leaf
                     ? -std::numeric_limits<double>::infinity()
                     : (parent_wi - left_wi[k] - right_wi[k]) / static_cast<double>(n_total);
    }
    return;
  }
  const int s = objective.stat_size();
  bins.assign(num_bins * static_cast<size_t>(s), 0.0);
  counts.assign(num_bins, 0);
  for (size_t i = 0; i < samples.size(); ++i) {
    const size_t lo = search.Bin(responses[i]);
    objective.Add(samples[i], bins.data() + lo * static_cast<size_t>(s));
    ++counts[lo];
  }
  // Prefix sums: bin k becomes the statistics of all samples with response < thresholds[k].
  for (size_t b = 1; b < num_bins; ++b) {
    double* cur = bins.data() + b * static_cast<size_t>(s);
    const double* prev = cur - s;
    for (int k = 0; k < s; ++k) cur[k] += prev[k];
    counts[b] += counts[b - 1];
  }
  const double* total = bins.data() + t * static_cast<size_t>(s);
  const int64_t n = counts[t];
  const double parent = objective.WeightedImpurity(total, mode);
  thread_local std::vector<double> right;
  right.resize(static_cast<size_t>(s));
  for (size_t k = 0; k < t; ++k) {
    const int64_t n_left = counts[k];
    if (n_left < min_samples_leaf || n - n_left < min_samples_leaf) {
      gains[k] = -std::numeric_limits<double>::infinity();
      continue;
    }
    const double* left = bins.data() + k * static_cast<size_t>(s);
    for (int j = 0; j < s; ++j) right[static_cast<size_t>(j)] = total[j] - left[j];
    gains[k] = (parent - objective.WeightedImpurity(left, mode) -
                objective.WeightedImpurity(right.data(), mode)) /
               static_cast<double>(n);
  }
}

}  // namespace posebench::forest::internal
