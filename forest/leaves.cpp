#include "forest/leaves.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace posebench::forest {

std::vector<uint32_t> ReservoirSample(std::span<const uint32_t> items, int capacity,
                                      core::Rng& rng) {
  const size_t k = static_cast<size_t>(std::max(capacity, 0));
  std::vector<uint32_t> reservoir(items.begin(), items.begin() + std::min(k, items.size()));
  for (size_t i = k; i < items.size(); ++i) {
    // Item i replaces a random slot with probability k / (i + 1).
    const uint64_t j = rng.UniformInt(static_cast<uint32_t>(i + 1));
    if (j < k) reservoir[j] = items[i];
  }
  return reservoir;
}

void ClassHistogramLeaf::Fit(std::span<const uint32_t> samples, core::Rng& /*rng*/,
                             float* out) const {
  std::vector<double> count(static_cast<size_t>(num_classes_), 0.0);
  for (uint32_t s : samples) count[static_cast<size_t>(labels_[s])] += 1.0;
  const double n = static_cast<double>(samples.size());
  for (int c = 0; c < num_classes_; ++c)
    out[c] = n > 0 ? static_cast<float>(count[static_cast<size_t>(c)] / n) : 0.0f;
}

void MeanVectorLeaf::Fit(std::span<const uint32_t> samples, core::Rng& /*rng*/, float* out) const {
  std::vector<double> sum(static_cast<size_t>(dim_), 0.0);
  for (uint32_t s : samples)
    for (int d = 0; d < dim_; ++d)
      sum[static_cast<size_t>(d)] += targets_[static_cast<size_t>(s) * dim_ + d];
  for (int d = 0; d < dim_; ++d)
    out[d] =
        samples.empty()
            ? 0.0f
            : static_cast<float>(sum[static_cast<size_t>(d)] / static_cast<double>(samples.size()));
}

ModesLeaf::ModesLeaf(std::span<const float> targets, int dim, Options options)
    : targets_(targets), dim_(dim), options_(options) {
  if (dim < 1) throw core::Error::BadInput("forest.modes.dim", "must be >= 1");
  if (options.top_k < 1) throw core::Error::BadInput("forest.modes.top_k", "must be >= 1");
  if (!(options.bandwidth > 0.0))
    throw core::Error::BadInput("forest.modes.bandwidth", "must be positive");
  if (options.reservoir_capacity < 1)
    throw core::Error::BadInput("forest.modes.reservoir_capacity", "must be >= 1");
}

void ModesLeaf::Fit(std::span<const uint32_t> samples, core::Rng& rng, float* out) const {
  const int size = leaf_size();
  std::fill(out, out + size, 0.0f);
  std::vector<uint32_t> valid;
  valid.reserve(samples.size());
  for (uint32_t s : samples)
    if (std::isfinite(targets_[static_cast<size_t>(s) * dim_])) valid.push_back(s);
  const std::vector<uint32_t> reservoir = ReservoirSample(valid, options_.reservoir_capacity, rng);
  if (reservoir.empty()) return;
  const size_t n = reservoir.size();
  const auto d = static_cast<size_t>(dim_);
  std::vector<double> points(n * d);
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < d; ++k) points[i * d + k] = targets_[reservoir[i] * d + k];
  const double inv_2h2 = 1.0 / (2.0 * options_.bandwidth * options_.bandwidth);
  const double tolerance2 = 1e-6 * options_.bandwidth * options_.bandwidth;
  std::vector<double> modes;  // Converged positions, merged.
  std::vector<double> weights;
  std::vector<double> x(d), next(d);
  for (size_t start = 0; start < n; ++start) {
    for (size_t k = 0; k < d; ++k) x[k] = points[start * d + k];
    for (int it = 0; it < options_.max_iterations; ++it) {
      double total = 0.0;
      std::fill(next.begin(), next.end(), 0.0);
      for (size_t i = 0; i < n; ++i) {
        double d2 = 0.0;
        for (size_t k = 0; k < d; ++k)
          d2 += (points[i * d + k] - x[k]) * (points[i * d + k] - x[k]);
        const double w = std::exp(-d2 * inv_2h2);
        total += w;
        for (size_t k = 0; k < d; ++k) next[k] += w * points[i * d + k];
      }
      double shift2 = 0.0;
      for (size_t k = 0; k < d; ++k) {
        next[k] /= total;
        shift2 += (next[k] - x[k]) * (next[k] - x[k]);
        x[k] = next[k];
      }
      if (shift2 < tolerance2) break;
    }
    size_t m = 0;
    const double merge2 = 0.25 * options_.bandwidth * options_.bandwidth;
    for (; m < weights.size(); ++m) {
      double d2 = 0.0;
      for (size_t k = 0; k < d; ++k) d2 += (modes[m * d + k] - x[k]) * (modes[m * d + k] - x[k]);
      if (d2 < merge2) break;
    }
    if (m == weights.size()) {
      modes.insert(modes.end(), x.begin(), x.end());
      weights.push_back(0.0);
    }
    weights[m] += 1.0;
  }
  std::vector<size_t> order(weights.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return weights[a] > weights[b]; });
  const size_t keep = std::min(order.size(), static_cast<size_t>(options_.top_k));
  for (size_t r = 0; r < keep; ++r) {
    float* o = out + r * (1 + d);
    o[0] = static_cast<float>(weights[order[r]] / static_cast<double>(n));
    for (size_t k = 0; k < d; ++k) o[1 + k] = static_cast<float>(modes[order[r] * d + k]);
  }
}

}  // namespace posebench::forest
