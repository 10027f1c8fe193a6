#include "forest/train.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/strings.h"

namespace posebench::forest {
namespace internal {
namespace {

// Ascending sort of floats by an LSD radix sort on their order-preserving bit keys (4 passes of
// 8 bits, passes where every key has the same digit skipped): the same sorted values std::sort
// gives (only -0 / +0 may swap, and they compare equal), several times faster on the few hundred
// responses a node's thresholds come from.
void SortFloats(std::vector<float>& values) {
  const size_t n = values.size();
  if (n < 64) {
    std::sort(values.begin(), values.end());
    return;
  }
  thread_local std::vector<uint32_t> keys, scratch;
  keys.resize(n);
  scratch.resize(n);
  uint32_t histogram[4][256] = {};
  for (size_t i = 0; i < n; ++i) {
    uint32_t u;
    std::memcpy(&u, &values[i], sizeof(u));
    u = (u & 0x80000000u) != 0 ? ~u : u | 0x80000000u;
    keys[i] = u;
    for (int d = 0; d < 4; ++d) ++histogram[d][(u >> (8 * d)) & 0xffu];
  }
  uint32_t* from = keys.data();
  uint32_t* to = scratch.data();
  for (int d = 0; d < 4; ++d) {
    uint32_t* h = histogram[d];
    if (h[(from[0] >> (8 * d)) & 0xffu] == n) continue;  // One digit value: nothing moves.
    uint32_t sum = 0;
    for (int b = 0; b < 256; ++b) {
      const uint32_t c = h[b];
      h[b] = sum;
      sum += c;
    }
    for (size_t i = 0; i < n; ++i) to[h[(from[i] >> (8 * d)) & 0xffu]++] = from[i];
    std::swap(from, to);
  }
  for (size_t i = 0; i < n; ++i) {
    uint32_t u = from[i];
    u = (u & 0x80000000u) != 0 ? u & 0x7fffffffu : ~u;
    std::memcpy(&values[i], &u, sizeof(u));
  }
}

}  // namespace

void ChooseThresholds(std::span<const float> responses, int count, ThresholdMode mode,
                      core::Rng& rng, std::vector<float>& thresholds, std::vector<float>& pool) {
  thresholds.clear();
  if (responses.empty() || count <= 0) return;
  const auto n = static_cast<uint32_t>(responses.size());
  if (mode == ThresholdMode::kUniform) {
    const auto [lo, hi] = std::minmax_element(responses.begin(), responses.end());
    if (!(*lo < *hi)) return;
    thresholds.reserve(static_cast<size_t>(count));
    for (int k = 0; k < count; ++k) {
      // In (lo, hi]: the sample at lo always goes left, so both sides can be non-empty.
      const double u = 1.0 - rng.Uniform();
      thresholds.push_back(static_cast<float>(*lo + u * (static_cast<double>(*hi) - *lo)));
    }
  } else {
    // Order statistics of a subsample of 4 * count responses (all of them when the node is small).
    const uint32_t m = std::min<uint32_t>(n, static_cast<uint32_t>(4 * count));
    if (m == n) {
      pool.assign(responses.begin(), responses.end());
    } else {
      pool.resize(m);
      for (auto& v : pool) v = responses[rng.UniformInt(n)];
    }
    SortFloats(pool);
    pool.erase(std::unique(pool.begin(), pool.end()), pool.end());
    if (pool.size() < 2) return;
    // Threshold v sends responses < v left; the smallest distinct value is never a threshold.
    const size_t distinct = pool.size() - 1;
    // Either way the thresholds come out strictly increasing (distinct > count makes the
    // picked indices strictly increasing), so they need no sort.
    if (distinct <= static_cast<size_t>(count)) {
      thresholds.assign(pool.begin() + 1, pool.end());
    } else {
      thresholds.reserve(static_cast<size_t>(count));
      for (int k = 0; k < count; ++k)
        thresholds.push_back(
            pool[1 + (static_cast<size_t>(k) * distinct) / static_cast<size_t>(count)]);
    }
    return;
  }
  std::sort(thresholds.begin(), thresholds.end());
  thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());
}

std::vector<uint32_t> DrawTreeSamples(int64_t num_samples, const TrainOptions& options, int tree) {
  const int64_t count = options.samples_per_tree > 0 ? options.samples_per_tree : num_samples;
  core::Rng rng =
      core::Rng::ForItem(options.seed, core::RngStream::kBootstrap, static_cast<uint64_t>(tree));
  std::vector<uint32_t> samples;
  if (options.bootstrap) {
    samples.resize(static_cast<size_t>(count));
    for (auto& s : samples) s = rng.UniformInt(static_cast<uint32_t>(num_samples));
    // Sorted so that memory is walked in order; the multiset is what matters.
    std::sort(samples.begin(), samples.end());
    return samples;
  }
  samples.resize(static_cast<size_t>(num_samples));
  for (int64_t i = 0; i < num_samples; ++i)
    samples[static_cast<size_t>(i)] = static_cast<uint32_t>(i);
  if (count < num_samples) {
    // Partial Fisher-Yates: the first `count` entries are a uniform subset.
    for (int64_t i = 0; i < count; ++i) {
      const int64_t j = i + rng.UniformInt(static_cast<uint32_t>(num_samples - i));
      std::swap(samples[static_cast<size_t>(i)], samples[static_cast<size_t>(j)]);
    }
    samples.resize(static_cast<size_t>(count));
    std::sort(samples.begin(), samples.end());
  }
  return samples;
}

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

}  // namespace internal

std::vector<int> ArgMaxRows(std::span<const float> scores, int row_size) {
  std::vector<int> out;
  if (row_size <= 0) return out;
  const size_t rows = scores.size() / static_cast<size_t>(row_size);
  out.assign(rows, 0);
  for (size_t r = 0; r < rows; ++r) {
    const float* row = scores.data() + r * static_cast<size_t>(row_size);
    out[r] = static_cast<int>(std::max_element(row, row + row_size) - row);
  }
  return out;
}

}  // namespace posebench::forest
