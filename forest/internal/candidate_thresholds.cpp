#include "forest/internal/candidate_thresholds.h"

#include <algorithm>
#include <cstdint>

#include "forest/internal/sort_floats.h"

namespace posebench::forest::internal {
namespace {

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

}  // namespace posebench::forest::internal
