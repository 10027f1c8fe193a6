// Metric Space Information Gain (MSIG paper): the split objective for targets on a discretised
// metric space U' (the body surface, or any point set), scored through a sparse kernel that
// smooths each set's histogram over U' (core::SparseKernel, Eq. 9-10).
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/rng.h"
#include "core/sparse_kernel.h"
#include "forest/objectives.h"

namespace posebench::forest {

// U' with its kernel matrix K (Eq. 10). bodymodels' GeodesicKernel::matrix is one, with geodesic
// distances; SparseKernel::FromEuclideanPoints builds one on a Euclidean point set.
using MetricSpaceKernel = core::SparseKernel;

// MSIG entropy, paper Eq. 14: H = -sum_i g_i ln g_i over U', where g_i = (1/N) sum_m
// pi_{J_i,m} K_i,m (Eq. 12) smooths the histogram pi of the N samples over U'. Returns N * H;
// costs V + (nonzero bins) * M. `g` is scratch of size V, all zeros on entry and on return.
double MsigWeightedEntropy(const double* histogram, const MetricSpaceKernel& kernel,
                           std::vector<double>& g, std::vector<int32_t>& touched);

// Metric Space Information Gain (MSIG paper Eq. 5 with Eq. 14): the statistics are the histogram
// over U' of the samples' discretised targets alpha(u) (Eq. 13).
class MsigObjective {
 public:
  static constexpr uint32_t kTag = kMsigTag;
  // bins[s] = alpha(u_s) in [0, V); the kernel must outlive the objective.
  MsigObjective(std::span<const int32_t> bins, const MetricSpaceKernel& kernel);
  int stat_size() const { return kernel_->num_points; }
  int DrawMode(core::Rng& /*rng*/, const double* /*node_stats*/) const { return 0; }
  void Add(uint32_t sample, double* stats) const { stats[bins_[sample]] += 1.0; }
  double WeightedImpurity(const double* stats, int mode) const;
  // SweepObjective's fast path: all thresholds of one candidate at once. Each side is built up
  // bin by bin: a bin changes g (Eq. 12) only in the rows its occupied (bin, U' point) cells
  // reach through the kernel, so the entropies (Eq. 14) are updated incrementally, O(n + cells *
  // M) per candidate, with no O(V) or O(T V) term. With prune_below > -inf, an upper bound on
  // every threshold's gain per sample below prune_below (the best gain the caller has already)
  // returns false: the candidate cannot win, and the bound skips the exact sweep (its scatter and
  // logarithms).
  bool SweepSamples(std::span<const uint32_t> samples, std::span<const uint32_t> sample_bins,
                    size_t num_bins, std::span<double> left, std::span<double> right,
                    double prune_below = -std::numeric_limits<double>::infinity()) const;

 private:
  std::span<const int32_t> bins_;
  const MetricSpaceKernel* kernel_;
  bool distinct_columns_ = true;  // No kernel column lists a row twice.
  uint64_t id_;                   // Keys the per-thread node cache of SweepSamples.
};

static_assert(SweepObjective<MsigObjective>);

}  // namespace posebench::forest
