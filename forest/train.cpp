#include "forest/train.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/strings.h"

namespace posebench::forest {
namespace internal {
namespace {

// Order-preserving integer keys of floats, as signed 32-bit integers: the sign bit stays, and
// for negative floats the other bits flip, so larger magnitudes compare lower. The map is its own
// inverse; -0 < +0, and NaNs sort below -inf (negative sign) or above +inf.
inline int32_t SignedKey(uint32_t u) {
  return static_cast<int32_t>(u ^ (static_cast<uint32_t>(static_cast<int32_t>(u) >> 31) >> 1));
}

// LSD radix sort on the unsigned form of the keys (4 passes of 8 bits, passes where every key
// has the same digit skipped).
void RadixSortFloats(std::vector<float>& values) {
  const size_t n = values.size();
  thread_local std::vector<uint32_t> keys, scratch;
  keys.resize(n);
  scratch.resize(n);
  uint32_t histogram[4][256] = {};
  for (size_t i = 0; i < n; ++i) {
    uint32_t u;
    std::memcpy(&u, &values[i], sizeof(u));
    u = static_cast<uint32_t>(SignedKey(u)) ^ 0x80000000u;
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
    const auto u = static_cast<uint32_t>(SignedKey(from[i] ^ 0x80000000u));
    std::memcpy(&values[i], &u, sizeof(u));
  }
}

#if defined(__SSE2__)
// Compare-exchange of four key pairs: a gets the minima, b the maxima.
inline void CompareExchange(__m128i& a, __m128i& b) {
  const __m128i swap = _mm_and_si128(_mm_xor_si128(a, b), _mm_cmpgt_epi32(a, b));
  a = _mm_xor_si128(a, swap);
  b = _mm_xor_si128(b, swap);
}
inline __m128i Reverse(__m128i v) {
  return _mm_shuffle_epi32(v, _MM_SHUFFLE(0, 1, 2, 3));
}
inline void Transpose(__m128i& a, __m128i& b, __m128i& c, __m128i& d) {
  const __m128i ab_lo = _mm_unpacklo_epi32(a, b), ab_hi = _mm_unpackhi_epi32(a, b);
  const __m128i cd_lo = _mm_unpacklo_epi32(c, d), cd_hi = _mm_unpackhi_epi32(c, d);
  a = _mm_unpacklo_epi64(ab_lo, cd_lo);
  b = _mm_unpackhi_epi64(ab_lo, cd_lo);
  c = _mm_unpacklo_epi64(ab_hi, cd_hi);
  d = _mm_unpackhi_epi64(ab_hi, cd_hi);
}
// The last two steps of a bitonic merge inside one vector: lanes (0, 2), (1, 3), then (0, 1),
// (2, 3).
inline __m128i MergeInVector(__m128i v) {
  __m128i a = _mm_unpacklo_epi64(v, v), b = _mm_unpackhi_epi64(v, v);
  CompareExchange(a, b);
  v = _mm_unpacklo_epi64(a, b);
  a = _mm_shuffle_epi32(v, _MM_SHUFFLE(3, 1, 2, 0));
  b = _mm_shuffle_epi32(v, _MM_SHUFFLE(2, 0, 3, 1));
  CompareExchange(a, b);
  return _mm_unpacklo_epi32(a, b);
}

// Ascending bitonic sort of `count` signed keys (a power of two >= 16, 16-byte aligned): columns
// of 4 x 4 blocks by a 4-key network, transposed into sorted runs of 4, then merges of run pairs
// (the first step against the mirrored partner, so every step sorts ascending).
void BitonicSortKeys(__m128i* v, size_t count) {
  const size_t vectors = count / 4;
  for (size_t g = 0; g < vectors; g += 4) {
    __m128i a = v[g], b = v[g + 1], c = v[g + 2], d = v[g + 3];
    CompareExchange(a, b);
    CompareExchange(c, d);
    CompareExchange(a, c);
    CompareExchange(b, d);
    CompareExchange(b, c);
    Transpose(a, b, c, d);
    v[g] = a;
    v[g + 1] = b;
    v[g + 2] = c;
    v[g + 3] = d;
  }
  for (size_t run = 1; run < vectors; run *= 2) {  // Runs of `run` vectors, sorted.
    for (size_t block = 0; block < vectors; block += 2 * run) {
      __m128i* x = v + block;
      for (size_t i = 0; i < run; ++i) {
        __m128i lo = x[i], hi = Reverse(x[2 * run - 1 - i]);
        CompareExchange(lo, hi);
        x[i] = lo;
        x[2 * run - 1 - i] = Reverse(hi);
      }
      for (size_t step = run / 2; step > 0; step /= 2)
        for (size_t sub = 0; sub < 2 * run; sub += 2 * step)
          for (size_t i = sub; i < sub + step; ++i) CompareExchange(x[i], x[i + step]);
      for (size_t i = 0; i < 2 * run; ++i) x[i] = MergeInVector(x[i]);
    }
  }
}
#endif

// std::unique with operator== on floats (so -0 and +0 are one value and every NaN stays),
// without branches: bootstrap samples repeat, so whether two neighbours in a sorted pool are
// equal is a coin flip that mispredicted often. Comparing with the previous element instead of
// the last kept one gives the same result: == is transitive except for NaN, which equals nothing.
size_t UniqueSorted(float* v, size_t n) {
  if (n == 0) return 0;
  size_t kept = 1;
  float previous = v[0];
  for (size_t i = 1; i < n; ++i) {
    const float x = v[i];
    v[kept] = x;  // kept <= i: overwrites nothing still to be read.
    kept += static_cast<size_t>(!(x == previous));
    previous = x;
  }
  return kept;
}

}  // namespace

// Small sets go through an SSE2 bitonic network on the keys (padded with the largest key),
// larger ones through the radix sort; both give the keys' order, so equal keys are equal bits.
void SortFloats(std::vector<float>& values) {
  const size_t n = values.size();
  if (n < 2) return;
#if defined(__SSE2__)
  constexpr size_t kMaxNetwork = 256;
  if (n <= kMaxNetwork) {
    size_t count = 16;
    while (count < n) count *= 2;
    alignas(16) int32_t keys[kMaxNetwork];
    for (size_t i = 0; i < n; ++i) {
      uint32_t u;
      std::memcpy(&u, &values[i], sizeof(u));
      keys[i] = SignedKey(u);
    }
    std::fill(keys + n, keys + count, std::numeric_limits<int32_t>::max());
    BitonicSortKeys(reinterpret_cast<__m128i*>(keys), count);
    for (size_t i = 0; i < n; ++i) {
      const auto u = static_cast<uint32_t>(SignedKey(static_cast<uint32_t>(keys[i])));
      std::memcpy(&values[i], &u, sizeof(u));
    }
    return;
  }
#endif
  RadixSortFloats(values);
}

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
    pool.resize(UniqueSorted(pool.data(), pool.size()));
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
    // Sorted so that memory is walked in order; the multiset is what matters. Many draws are
    // sorted by counting how often each sample was drawn (O(num_samples), the same array).
    if (count < num_samples / 8) {
      samples.resize(static_cast<size_t>(count));
      for (auto& s : samples) s = rng.UniformInt(static_cast<uint32_t>(num_samples));
      std::sort(samples.begin(), samples.end());
      return samples;
    }
    std::vector<uint32_t> draws(static_cast<size_t>(num_samples), 0);
    for (int64_t i = 0; i < count; ++i) ++draws[rng.UniformInt(static_cast<uint32_t>(num_samples))];
    samples.reserve(static_cast<size_t>(count));
    for (size_t s = 0; s < draws.size(); ++s)
      samples.insert(samples.end(), draws[s], static_cast<uint32_t>(s));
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
