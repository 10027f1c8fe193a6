// Level-wise (breadth-first) training of a decision forest from three compile-time parts: a
// Feature (random parameters, a response per sample), an Objective (per-bin statistics and a
// split score) and a LeafModel (outputs built from a leaf's samples). The caller promises that
// feature, objective and leaf model all index the same samples 0..num_samples-1.
//
// Concepts (checked below, no virtual calls per sample):
//   Feature:   Params; static constexpr uint32_t kTag; Params Draw(core::Rng&) const;
//              float Response(const Params&, uint32_t sample) const.
//   Objective: static constexpr uint32_t kTag; int stat_size() const; void Add(uint32_t sample,
//              double* stats) const; int DrawMode(core::Rng&, const double* node_stats) const
//              (per node, e.g. which term a Hough node optimises); optionally
//              SweepWeightedImpurities(raw_bins, left, right, mode) scoring all thresholds at once.
//              double WeightedImpurity(const double* stats, int mode) const  (= n * H).
//   LeafModel: static constexpr uint32_t kTag; int leaf_size() const;
//              void Fit(std::span<const uint32_t> samples, core::Rng&, float* out) const.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

#include "core/error.h"
#include "core/rng.h"
#include "core/thread_pool.h"
#include "forest/forest.h"
#include "forest/objectives.h"

namespace posebench::forest {

// Stream for leaf-model randomness (reservoir sampling, mean-shift starts); module-local id,
// distinct from core::RngStream values.
constexpr uint64_t kForestLeafStream = 100;
// Stream for candidate c of a node: (tree, node, candidate) hashed as the item.
constexpr uint64_t kForestCandidateStream = 101;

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

template <typename F>
concept ForestFeature = requires(const F f, core::Rng& rng, const typename F::Params& p) {
  { f.Draw(rng) } -> std::same_as<typename F::Params>;
  { f.Response(p, uint32_t{0}) } -> std::convertible_to<float>;
  { F::kTag } -> std::convertible_to<uint32_t>;
};

template <typename O>
concept ForestObjective = requires(const O o, core::Rng& rng, double* stats) {
  { o.stat_size() } -> std::convertible_to<int>;
  { o.DrawMode(rng, static_cast<const double*>(stats)) } -> std::convertible_to<int>;
  o.Add(uint32_t{0}, stats);
  { o.WeightedImpurity(static_cast<const double*>(stats), 0) } -> std::convertible_to<double>;
  { O::kTag } -> std::convertible_to<uint32_t>;
};

template <typename L>
concept ForestLeafModel = requires(const L l, std::span<const uint32_t> samples, core::Rng& rng,
                                   float* out) {
  { l.leaf_size() } -> std::convertible_to<int>;
  l.Fit(samples, rng, out);
  { L::kTag } -> std::convertible_to<uint32_t>;
};

namespace internal {

// The candidate thresholds for one feature, sorted ascending and distinct, from its responses;
// `pool` is scratch.
void ChooseThresholds(std::span<const float> responses, int count, ThresholdMode mode,
                      core::Rng& rng, std::vector<float>& thresholds, std::vector<float>& pool);

// Ascending sort by the floats' order-preserving bit keys (-0 before +0; NaNs below -inf or
// above +inf by their sign bit), so equal keys are equal bits: an SSE2 bitonic network on up to
// 256 values, a radix sort above. ChooseThresholds sorts its pools with it.
void SortFloats(std::vector<float>& values);

struct SplitChoice {
  double gain = -std::numeric_limits<double>::infinity();
  float threshold = 0.0f;
};

// "How many of the sorted thresholds are <= r" for many responses r: the bin of r. Up to
// kMaxBlockedThresholds thresholds (without NaN) use two levels of SIMD comparisons: blocks of 8
// thresholds, first against the last threshold of every block (which full blocks lie <= r), then
// against the 8 thresholds of the block r falls in; sorted thresholds make each comparison mask a
// prefix of ones, so a count is one bit scan. More thresholds use a fixed-depth branch-free search
// over the thresholds padded with +inf to 2^k - 1 entries. Both equal a binary search over the
// thresholds for every r, NaN included (0).
//
// Built for many responses (Build's num_responses >= kMinBucketResponses), 33 to 128 thresholds
// without NaN and with a finite range may instead be bucketed: j(x) = trunc(clamp((x - t_0) * s,
// 0, B - 1)) with s = B / (t_last - t_0), the same SSE2 operations for thresholds and responses,
// is non-decreasing in x, so a threshold in a lower bucket than r is < r and one in a higher
// bucket is > r. The bin of r is then start[j(r)] (the thresholds in lower buckets) plus how many
// of the <= 8 thresholds from there on are <= r, one 8-wide comparison (later thresholds in the
// window are > r; bucketing is used only when no bucket holds more than 8).
class ThresholdBins {
 public:
  static constexpr size_t kBlock = 8;
  static constexpr size_t kMaxBlockedThresholds = 16 * kBlock;

  static constexpr size_t kMaxCountedThresholds = 32;
  static constexpr size_t kBuckets = 256;
  static constexpr size_t kMinBucketResponses = 4 * kBuckets;

  // num_responses: how many responses will be binned (bucketing pays for its table only for many).
  void Build(std::span<const float> thresholds, size_t num_responses = 0) {
    t_ = thresholds.size();
    blocked_ = t_ <= kMaxBlockedThresholds && std::none_of(thresholds.begin(), thresholds.end(),
                                                           [](float v) { return std::isnan(v); });
#if defined(__SSE2__)
    bucketed_ = blocked_ && t_ > kMaxCountedThresholds && num_responses >= kMinBucketResponses &&
                BuildBuckets(thresholds);
#endif
#if defined(__SSE2__)
    // Few thresholds: Bin4 counts them directly, four responses per comparison.
    counted_ = blocked_ && t_ <= kMaxCountedThresholds;
    if (counted_) {
      // Padded with NaN (never <= r) to whole groups of four thresholds.
      broadcast_.assign(16 * ((t_ + 3) / 4), std::numeric_limits<float>::quiet_NaN());
      for (size_t k = 0; k < 4 * t_; ++k) broadcast_[k] = thresholds[k / 4];
    }
#endif
    if (blocked_) {
      // Blocks 0..num_blocks-1 hold thresholds; block num_blocks is all +inf, for r above them.
      const size_t num_blocks = (t_ + kBlock - 1) / kBlock;
      coarse_groups_ = (num_blocks + 3) / 4;
      padded_.assign((num_blocks + 1) * kBlock, std::numeric_limits<float>::infinity());
      std::copy(thresholds.begin(), thresholds.end(), padded_.begin());
      // Unused coarse lanes are NaN, which is never <= r.
      coarse_.assign(coarse_groups_ * 4, std::numeric_limits<float>::quiet_NaN());
      for (size_t b = 0; b < num_blocks; ++b) coarse_[b] = padded_[b * kBlock + kBlock - 1];
      return;
    }
    size_t size = 1;
    while (size - 1 < t_) size *= 2;
    top_ = size / 2;
    padded_.assign(size - 1, std::numeric_limits<float>::infinity());
    std::copy(thresholds.begin(), thresholds.end(), padded_.begin());
  }
  bool bucketed() const {
#if defined(__SSE2__)
    return bucketed_;
#else
    return false;
#endif
  }
  size_t Bin(float r) const {
#if defined(__SSE2__)
    if (bucketed_) {
      const float four[4] = {r, r, r, r};
      size_t out[4];
      BucketBin4(four, out);
      return out[0];
    }
#endif
    if (blocked_) return BlockedBin(r);
    const float* p = padded_.data();
    size_t lo = 0;
    for (size_t step = top_; step > 0; step >>= 1)
      lo += step & (size_t{0} - static_cast<size_t>(p[lo + step - 1] <= r));
    return lo < t_ ? lo : t_;  // r = +inf counts the padding too.
  }
  // Bin of four responses at once: four independent search chains keep the loads overlapped.
  void Bin4(const float* r, size_t* out) const {
#if defined(__SSE2__)
    if (bucketed_) {
      BucketBin4(r, out);
      return;
    }
    if (counted_) {
      // bin = the number of thresholds <= r: each all-ones comparison lane subtracts 1. Sorted
      // thresholds without NaN make this the bin of the searches (a NaN r counts 0, +inf all).
      const __m128 v = _mm_loadu_ps(r);
      const float* t = broadcast_.data();
      __m128i m0 = _mm_setzero_si128(), m1 = m0, m2 = m0, m3 = m0;  // Four independent sums.
      for (size_t k = 0; k < broadcast_.size(); k += 16) {
        m0 = _mm_add_epi32(m0, _mm_castps_si128(_mm_cmple_ps(_mm_loadu_ps(t + k), v)));
        m1 = _mm_add_epi32(m1, _mm_castps_si128(_mm_cmple_ps(_mm_loadu_ps(t + k + 4), v)));
        m2 = _mm_add_epi32(m2, _mm_castps_si128(_mm_cmple_ps(_mm_loadu_ps(t + k + 8), v)));
        m3 = _mm_add_epi32(m3, _mm_castps_si128(_mm_cmple_ps(_mm_loadu_ps(t + k + 12), v)));
      }
      const __m128i minus_bin = _mm_add_epi32(_mm_add_epi32(m0, m1), _mm_add_epi32(m2, m3));
      alignas(16) int32_t bins[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(bins),
                      _mm_sub_epi32(_mm_setzero_si128(), minus_bin));
      for (int q = 0; q < 4; ++q) out[q] = static_cast<size_t>(bins[q]);
      return;
    }
#endif
    if (blocked_) {
      for (int q = 0; q < 4; ++q) out[q] = BlockedBin(r[q]);
      return;
    }
    const float* p = padded_.data();
    size_t a = 0, b = 0, c = 0, d = 0;
    for (size_t step = top_; step > 0; step >>= 1) {
      const size_t m = step - 1;
      a += step & (size_t{0} - static_cast<size_t>(p[a + m] <= r[0]));
      b += step & (size_t{0} - static_cast<size_t>(p[b + m] <= r[1]));
      c += step & (size_t{0} - static_cast<size_t>(p[c + m] <= r[2]));
      d += step & (size_t{0} - static_cast<size_t>(p[d + m] <= r[3]));
    }
    out[0] = a < t_ ? a : t_;
    out[1] = b < t_ ? b : t_;
    out[2] = c < t_ ? c : t_;
    out[3] = d < t_ ? d : t_;
  }

 private:
#if defined(__SSE2__)
  // The buckets j(x) of four values (see the class comment); NaN gives 0 (maxps returns its
  // second operand for NaN).
  __m128i Buckets4(__m128 x) const {
    const __m128 scaled =
        _mm_mul_ps(_mm_sub_ps(x, _mm_set1_ps(bucket_origin_)), _mm_set1_ps(bucket_scale_));
    const __m128 clamped = _mm_min_ps(_mm_max_ps(scaled, _mm_setzero_ps()),
                                      _mm_set1_ps(static_cast<float>(kBuckets - 1)));
    return _mm_cvttps_epi32(clamped);
  }
  bool BuildBuckets(std::span<const float> thresholds) {
    bucket_origin_ = thresholds.front();
    bucket_scale_ = static_cast<float>(kBuckets) / (thresholds.back() - thresholds.front());
    if (!(bucket_scale_ > 0.0f) || !std::isfinite(bucket_scale_)) return false;
    bucket_start_.assign(kBuckets + 1, 0);
    for (size_t k = 0; k < t_; k += 4) {
      alignas(16) float x[4];
      for (size_t q = 0; q < 4; ++q) x[q] = thresholds[std::min(k + q, t_ - 1)];
      alignas(16) int32_t j[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(j), Buckets4(_mm_load_ps(x)));
      for (size_t q = 0; q < 4 && k + q < t_; ++q) ++bucket_start_[static_cast<size_t>(j[q]) + 1];
    }
    for (size_t b = 1; b <= kBuckets; ++b) {
      if (bucket_start_[b] > 8) return false;  // One 8-wide comparison must cover a bucket.
      bucket_start_[b] += bucket_start_[b - 1];
    }
    // The thresholds, then 8 x +inf so every window is readable.
    window_.assign(t_ + 8, std::numeric_limits<float>::infinity());
    std::copy(thresholds.begin(), thresholds.end(), window_.begin());
    return true;
  }
  void BucketBin4(const float* r, size_t* out) const {
    const __m128 v = _mm_loadu_ps(r);
    alignas(16) int32_t j[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(j), Buckets4(v));
    for (int q = 0; q < 4; ++q) {
      const auto start = static_cast<size_t>(bucket_start_[static_cast<size_t>(j[q])]);
      const unsigned in_window = LessEqualMask4(window_.data() + start, r[q]) |
                                 LessEqualMask4(window_.data() + start + 4, r[q]) << 4;
      const size_t bin = start + static_cast<size_t>(__builtin_ctz(~in_window));
      out[q] = bin < t_ ? bin : t_;  // r = +inf counts the padding too.
    }
  }
#endif
  // Bit i set when v[i] <= r, for four floats.
  static unsigned LessEqualMask4(const float* v, float r) {
#if defined(__SSE2__)
    return static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(_mm_loadu_ps(v), _mm_set1_ps(r))));
#else
    return static_cast<unsigned>(v[0] <= r) | static_cast<unsigned>(v[1] <= r) << 1 |
           static_cast<unsigned>(v[2] <= r) << 2 | static_cast<unsigned>(v[3] <= r) << 3;
#endif
  }
  size_t BlockedBin(float r) const {
    unsigned full = 0;  // Bit b: block b lies entirely <= r.
    for (size_t g = 0; g < coarse_groups_; ++g)
      full |= LessEqualMask4(coarse_.data() + 4 * g, r) << (4 * g);
    const auto block = static_cast<size_t>(__builtin_ctz(~full));
    const float* f = padded_.data() + block * kBlock;
    const unsigned in_block = LessEqualMask4(f, r) | LessEqualMask4(f + 4, r) << 4;
    const size_t bin = block * kBlock + static_cast<size_t>(__builtin_ctz(~in_block));
    return bin < t_ ? bin : t_;  // r = +inf counts the padding too.
  }

  std::vector<float> padded_;
  std::vector<float> coarse_;
#if defined(__SSE2__)
  std::vector<float> broadcast_;  // Each threshold four times (counted_).
  bool counted_ = false;
  std::vector<int32_t> bucket_start_;  // Thresholds in lower buckets, per bucket (bucketed_).
  std::vector<float> window_;          // The thresholds padded with 8 x +inf (bucketed_).
  float bucket_origin_ = 0.0f, bucket_scale_ = 0.0f;
  bool bucketed_ = false;
#endif
  size_t top_ = 0, t_ = 0, coarse_groups_ = 0;
  bool blocked_ = false;
};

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
  if constexpr (requires { objective.UnitWeightLabels(); }) {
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
      const double* table = XLogXIntegerTable();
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
  if constexpr (requires(std::span<const uint32_t> in, std::span<double> out) {
                  objective.SweepSamples(in, in, num_bins, out, out);
                }) {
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

inline core::Rng NodeRng(uint64_t seed, int tree, int64_t node) {
  return core::Rng::ForItem(
      seed, core::RngStream::kForestNode,
      core::HashCombine(static_cast<uint64_t>(tree), static_cast<uint64_t>(node)));
}

inline core::Rng CandidateRng(uint64_t seed, int tree, int64_t node, int candidate) {
  return core::Rng::ForItem(
      seed, kForestCandidateStream,
      core::HashCombine(core::HashCombine(static_cast<uint64_t>(tree), static_cast<uint64_t>(node)),
                        static_cast<uint64_t>(candidate)));
}

inline core::Rng LeafRng(uint64_t seed, int tree, int64_t node) {
  return core::Rng::ForItem(
      seed, kForestLeafStream,
      core::HashCombine(static_cast<uint64_t>(tree), static_cast<uint64_t>(node)));
}

// The samples of tree `tree`: all of them, a subset without replacement, or a bootstrap.
std::vector<uint32_t> DrawTreeSamples(int64_t num_samples, const TrainOptions& options, int tree);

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
  const auto start = std::chrono::steady_clock::now();
  Forest<Params> forest;
  forest.tags = {Feature::kTag, Objective::kTag, LeafModel::kTag};
  forest.leaf_size = leaf_model.leaf_size();
  TrainSummary sum;
  double gain_total = 0.0;
  sum.min_gain = std::numeric_limits<double>::infinity();
  const int leaf_size = forest.leaf_size;
  const int num_candidates = options.candidate_features;

  // What one tree's training adds to the summary, merged in tree order.
  struct TreeStats {
    int64_t feature_evaluations = 0, num_leaves = 0;
    int max_depth_reached = 0;
    std::vector<double> gains;  // Of the accepted splits, in the order they were made.
  };
  std::vector<Tree<Params>> trees(static_cast<size_t>(options.num_trees));
  std::vector<TreeStats> tree_stats(static_cast<size_t>(options.num_trees));
  // Trains tree t with `threads` threads for its levels (1 when trees run side by side).
  auto train_tree = [&](int t, int threads) {
    Tree<Params>& tree = trees[static_cast<size_t>(t)];
    TreeStats& tally = tree_stats[static_cast<size_t>(t)];
    std::vector<uint32_t> samples = internal::DrawTreeSamples(num_samples, options, t);
    std::vector<uint32_t> scratch(samples.size());
    struct Open {
      int32_t node;
      int64_t begin, end;
      int depth;
    };
    std::vector<Open> level = {{0, 0, static_cast<int64_t>(samples.size()), 0}};
    tree.nodes.emplace_back();
    std::vector<Open> leaves_to_fit;  // In leaf-index order.
    // Reused across levels: the tasks (blocks of candidates), each node's first block, results.
    struct Block {
      int32_t node;  // Index into splittable.
      int32_t first, count;
    };
    struct BlockResult {
      Params params{};
      internal::SplitChoice choice;
    };
    std::vector<Block> blocks;
    std::vector<int32_t> node_first_block;
    std::vector<BlockResult> block_results;

    while (!level.empty()) {
      // Nodes that may split get candidate_features tasks each.
      std::vector<int32_t> splittable;
      for (int32_t i = 0; i < static_cast<int32_t>(level.size()); ++i) {
        const Open& o = level[static_cast<size_t>(i)];
        const int64_t n = o.end - o.begin;
        if (o.depth < options.max_depth && n >= options.min_samples_split &&
            n >= 2 * int64_t{options.min_samples_leaf})
          splittable.push_back(i);
      }
      // Each node's mode (which objective term it optimises) from its own statistics and stream.
      std::vector<int> modes(splittable.size());
      core::ParallelFor(0, static_cast<int64_t>(splittable.size()), 16, [&](int64_t b, int64_t e) {
        std::vector<double> stats(static_cast<size_t>(objective.stat_size()));
        for (int64_t j = b; j < e; ++j) {
          const Open& o = level[static_cast<size_t>(splittable[static_cast<size_t>(j)])];
          // Only objectives that choose their mode from the node's statistics pay for them.
          if constexpr (requires { requires Objective::kModeFromNodeStats; }) {
            std::fill(stats.begin(), stats.end(), 0.0);
            for (int64_t i = o.begin; i < o.end; ++i)
              objective.Add(samples[static_cast<size_t>(i)], stats.data());
          }
          core::Rng rng = internal::NodeRng(options.seed, t, o.node);
          modes[static_cast<size_t>(j)] = objective.DrawMode(rng, stats.data());
        }
      });
      const int64_t num_results = static_cast<int64_t>(splittable.size()) * num_candidates;
      // Tasks: blocks of consecutive candidates of one node, up to kBlockResponses responses. A
      // feature with a block response pass (ResponsesBlock) computes a whole block sample by
      // sample, so each sample's probes of all the block's candidates share its cache lines;
      // plain Shannon gathers the node's labels once per block. The blocks only group work:
      // every candidate's parameters, thresholds and gains are what they would be alone, so the
      // forest depends neither on them nor on the thread count.
      constexpr bool kBlockFeature =
          requires(std::span<const Params> ps, std::span<const uint32_t> ss, float* out) {
        feature.ResponsesBlock(ps, ss, out);
      };
      constexpr int64_t kBlockResponses = int64_t{1} << 20;
      blocks.clear();
      node_first_block.clear();
      // Enough blocks for every thread, several each, where a level has few nodes.
      const int64_t parallel_block =
          std::max<int64_t>(1, num_results / (4 * static_cast<int64_t>(threads)));
      for (size_t j = 0; j < splittable.size(); ++j) {
        const Open& o = level[static_cast<size_t>(splittable[j])];
        const int64_t per_block =
            std::min(parallel_block,
                     std::clamp<int64_t>(kBlockResponses / (o.end - o.begin), 1, num_candidates));
        node_first_block.push_back(static_cast<int32_t>(blocks.size()));
        for (int c = 0; c < num_candidates; c += static_cast<int>(per_block))
          blocks.push_back(
              {static_cast<int32_t>(j), c,
               static_cast<int32_t>(std::min<int64_t>(per_block, num_candidates - c))});
      }
      node_first_block.push_back(static_cast<int32_t>(blocks.size()));
      // Each block's best candidate (the first of its highest gain) only: a level's results per
      // candidate took tens of MB, zeroed every level.
      block_results.assign(blocks.size(), BlockResult{});
      core::ParallelFor(0, static_cast<int64_t>(blocks.size()), 1, [&](int64_t b, int64_t e) {
        thread_local std::vector<float> responses;
        thread_local std::vector<double> bins;
        thread_local std::vector<int64_t> counts;
        thread_local std::vector<double> gains;
        thread_local std::vector<float> thresholds, pool;
        thread_local std::vector<core::Rng> rngs;
        thread_local std::vector<Params> params;
        for (int64_t k = b; k < e; ++k) {
          const Block& block = blocks[static_cast<size_t>(k)];
          const auto j = static_cast<size_t>(block.node);
          const Open& o = level[static_cast<size_t>(splittable[j])];
          const std::span<const uint32_t> node_samples(samples.data() + o.begin,
                                                       static_cast<size_t>(o.end - o.begin));
          const size_t n = node_samples.size();
          rngs.clear();
          params.clear();
          for (int q = 0; q < block.count; ++q) {
            rngs.push_back(internal::CandidateRng(options.seed, t, o.node, block.first + q));
            params.push_back(feature.Draw(rngs.back()));
          }
          responses.resize(n * static_cast<size_t>(block.count));
          const int32_t* node_labels = nullptr;
          int node_classes = 0;
          if constexpr (requires { objective.UnitWeightLabels(); }) {
            if (const int32_t* labels = objective.UnitWeightLabels()) {
              thread_local std::vector<int32_t> gathered;
              gathered.resize(n);
              node_classes = internal::GatherPresentClasses(
                  labels, node_samples, objective.num_classes(), gathered.data());
              node_labels = gathered.data();
            }
          }
          if constexpr (kBlockFeature) {
            feature.ResponsesBlock(params, node_samples, responses.data());
          } else if constexpr (requires {
                                 feature.Responses(params[0], node_samples, responses.data());
                               }) {
            for (int q = 0; q < block.count; ++q)
              feature.Responses(params[static_cast<size_t>(q)], node_samples,
                                responses.data() + static_cast<size_t>(q) * n);
          } else {
            for (int q = 0; q < block.count; ++q)
              for (size_t i = 0; i < n; ++i)
                responses[static_cast<size_t>(q) * n + i] =
                    feature.Response(params[static_cast<size_t>(q)], node_samples[i]);
          }
          BlockResult& best = block_results[static_cast<size_t>(k)];
          for (int q = 0; q < block.count; ++q) {
            internal::SplitChoice choice;
            const std::span<const float> candidate(responses.data() + static_cast<size_t>(q) * n,
                                                   n);
            internal::ChooseThresholds(candidate, options.candidate_thresholds,
                                       options.threshold_mode, rngs[static_cast<size_t>(q)],
                                       thresholds, pool);
            if (thresholds.empty()) continue;
            gains.resize(thresholds.size());
            // The block's best gain so far: an objective with a bound on a candidate's gains
            // (MSIG) skips the exact scoring of a candidate that cannot beat it.
            internal::EvaluateThresholds(objective, node_samples, candidate, thresholds, modes[j],
                                         options.min_samples_leaf, bins, counts, gains, node_labels,
                                         node_classes, best.choice.gain);
            for (size_t i = 0; i < thresholds.size(); ++i) {
              if (gains[i] > choice.gain) choice = {gains[i], thresholds[i]};
            }
            if (choice.gain > best.choice.gain) best = {params[static_cast<size_t>(q)], choice};
          }
        }
      });
      for (int32_t i : splittable) {
        const Open& o = level[static_cast<size_t>(i)];
        tally.feature_evaluations += (o.end - o.begin) * num_candidates;
      }

      // Best candidate per node (ties to the lowest candidate: blocks hold consecutive
      // candidates, and each block's best is its first of the highest gain), then children in
      // level order.
      std::vector<Open> next;
      std::vector<int> best_of(level.size(), -1);
      for (size_t j = 0; j < splittable.size(); ++j) {
        int best = -1;
        double best_gain = options.min_gain;
        for (int32_t k = node_first_block[j]; k < node_first_block[j + 1]; ++k) {
          const double g = block_results[static_cast<size_t>(k)].choice.gain;
          if (g > best_gain) {
            best_gain = g;
            best = k;
          }
        }
        best_of[static_cast<size_t>(splittable[j])] = best;
      }
      struct SplitJob {
        int64_t begin, end;
        Params params;
        float threshold;
        int64_t mid = 0;
      };
      std::vector<SplitJob> jobs;
      std::vector<size_t> job_of_next;
      for (size_t i = 0; i < level.size(); ++i) {
        const Open& o = level[i];
        if (best_of[i] < 0) {
          tree.nodes[static_cast<size_t>(o.node)].child =
              -1 - static_cast<int32_t>(leaves_to_fit.size());
          leaves_to_fit.push_back(o);
          continue;
        }
        const BlockResult& r = block_results[static_cast<size_t>(best_of[i])];
        Node<Params>& node = tree.nodes[static_cast<size_t>(o.node)];
        node.params = r.params;
        node.threshold = r.choice.threshold;
        node.child = static_cast<int32_t>(tree.nodes.size());
        tree.nodes.emplace_back();
        tree.nodes.emplace_back();
        jobs.push_back({o.begin, o.end, r.params, r.choice.threshold});
        tally.gains.push_back(r.choice.gain);
        tally.max_depth_reached = std::max(tally.max_depth_reached, o.depth + 1);
      }
      // Stable partition of each split node's samples into left then right.
      core::ParallelFor(0, static_cast<int64_t>(jobs.size()), 1, [&](int64_t b, int64_t e) {
        for (int64_t k = b; k < e; ++k) {
          SplitJob& job = jobs[static_cast<size_t>(k)];
          int64_t l = job.begin;
          int64_t rr = job.begin;
          for (int64_t i = job.begin; i < job.end; ++i) {
            const uint32_t s = samples[static_cast<size_t>(i)];
            if (feature.Response(job.params, s) < job.threshold)
              samples[static_cast<size_t>(l++)] = s;
            else
              scratch[static_cast<size_t>(rr++)] = s;
          }
          std::copy(scratch.begin() + job.begin, scratch.begin() + rr, samples.begin() + l);
          job.mid = l;
        }
      });
      size_t job_index = 0;
      for (size_t i = 0; i < level.size(); ++i) {
        if (best_of[i] < 0) continue;
        const Open& o = level[i];
        const SplitJob& job = jobs[job_index++];
        const int32_t left = tree.nodes[static_cast<size_t>(o.node)].child;
        next.push_back({left, o.begin, job.mid, o.depth + 1});
        next.push_back({left + 1, job.mid, o.end, o.depth + 1});
      }
      level = std::move(next);
    }

    tree.leaf_data.assign(leaves_to_fit.size() * static_cast<size_t>(leaf_size), 0.0f);
    core::ParallelFor(0, static_cast<int64_t>(leaves_to_fit.size()), 1, [&](int64_t b, int64_t e) {
      for (int64_t k = b; k < e; ++k) {
        const Open& o = leaves_to_fit[static_cast<size_t>(k)];
        core::Rng rng = internal::LeafRng(options.seed, t, o.node);
        leaf_model.Fit(std::span<const uint32_t>(samples.data() + o.begin,
                                                 static_cast<size_t>(o.end - o.begin)),
                       rng, tree.leaf_data.data() + k * leaf_size);
      }
    });
    tally.num_leaves = static_cast<int64_t>(leaves_to_fit.size());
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
    const TreeStats& tally = tree_stats[static_cast<size_t>(t)];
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
  sum.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (summary != nullptr) *summary = sum;
  return forest;
}

}  // namespace posebench::forest
