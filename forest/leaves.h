// Leaf models: what a leaf stores, built from the training samples that reach it. Each writes
// leaf_size() floats; they hold spans onto the caller's targets, which must outlive them.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/rng.h"

namespace posebench::forest {

enum LeafTag : uint32_t {
  kClassHistogramTag = 1,
  kMeanVectorTag = 2,
  kModesTag = 3,
};

// Vitter's Algorithm R: a uniform random subset of `capacity` items of `items` (all of them when
// there are fewer), in stream order of arrival into the reservoir.
std::vector<uint32_t> ReservoirSample(std::span<const uint32_t> items, int capacity,
                                      core::Rng& rng);

// Normalised class histogram P(c | leaf) (Shotton 2011).
class ClassHistogramLeaf {
 public:
  static constexpr uint32_t kTag = kClassHistogramTag;
  ClassHistogramLeaf(std::span<const int32_t> labels, int num_classes)
      : labels_(labels), num_classes_(num_classes) {}
  int leaf_size() const { return num_classes_; }
  void Fit(std::span<const uint32_t> samples, core::Rng& rng, float* out) const;

 private:
  std::span<const int32_t> labels_;
  int num_classes_;
};

// Mean of vector targets (num_samples x dim, row-major).
class MeanVectorLeaf {
 public:
  static constexpr uint32_t kTag = kMeanVectorTag;
  MeanVectorLeaf(std::span<const float> targets, int dim) : targets_(targets), dim_(dim) {}
  int leaf_size() const { return dim_; }
  void Fit(std::span<const uint32_t> samples, core::Rng& rng, float* out) const;

 private:
  std::span<const float> targets_;
  int dim_;
};

// Weighted mean-shift modes of vector targets (Girshick 2011 offsets, correspondence embeddings,
// Hough votes): a reservoir of at most reservoir_capacity samples (Vitter) bounds the work, mean
// shift with a Gaussian kernel of `bandwidth` runs from every reservoir point, converged points
// within bandwidth / 2 merge, and the top_k modes by weight are kept. Layout per mode:
// weight (fraction of the reservoir), then dim coordinates; unused modes have weight 0. Samples
// with a non-finite first coordinate (no target, e.g. background) are ignored.
class ModesLeaf {
 public:
  static constexpr uint32_t kTag = kModesTag;
  struct Options {
    int top_k = 2;
    double bandwidth = 0.05;  // Same units as the targets.
    int reservoir_capacity = 100;
    int max_iterations = 50;
  };
  ModesLeaf(std::span<const float> targets, int dim, Options options);
  int leaf_size() const { return options_.top_k * (1 + dim_); }
  void Fit(std::span<const uint32_t> samples, core::Rng& rng, float* out) const;

 private:
  std::span<const float> targets_;
  int dim_;
  Options options_;
};

}  // namespace posebench::forest
