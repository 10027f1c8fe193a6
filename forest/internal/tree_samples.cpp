#include "forest/internal/tree_samples.h"

#include <algorithm>
#include <utility>

#include "core/rng.h"

namespace posebench::forest::internal {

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

}  // namespace posebench::forest::internal
