// Split objectives: each aggregates per-sample statistics into a flat array of doubles (so the
// trainer can prefix-sum them over threshold bins) and scores a set by its count-weighted impurity
// n * H. The gain of a split is (W(parent) - W(left) - W(right)) / n. Objectives hold spans onto
// the caller's targets, which must outlive them; sample s indexes those targets.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "core/rng.h"

namespace posebench::forest {

// Type tags stored in model files; values are stable.
enum ObjectiveTag : uint32_t {
  kShannonTag = 1,
  kReweightedShannonTag = 2,
  kVarianceTag = 3,
  kGaussianEntropyTag = 4,
  kMsigTag = 5,
  kHoughTag = 6,
};

// n log n - sum_c c log c = n * H for class weights c summing to n (Shannon entropy in nats).
double WeightedClassEntropy(const double* class_weights, int num_classes);

namespace internal {
// x ln x for the integers 0..kXLogXTableSize-1 (the values WeightedClassEntropy uses for integer
// weights), so that integer class counts score bit-identically without converting to double.
constexpr int kXLogXTableSize = 1 << 16;
const double* XLogXIntegerTable();
// x ln x for any integer count, equal to the table where it has the value.
inline double XLogXOfCount(int64_t c, const double* table) {
  if (c < kXLogXTableSize) return table[c];
  const auto x = static_cast<double>(c);
  return x * std::log(x);
}
// WeightedClassEntropy of integer counts, bit-identical to it on the same counts (zero classes
// add exactly 0, so they need no branch).
inline double WeightedCountEntropy(const int32_t* counts, int num_classes, const double* table) {
  int64_t n = 0;
  double sum = 0.0;
  for (int c = 0; c < num_classes; ++c) {
    n += counts[c];
    sum += XLogXOfCount(counts[c], table);
  }
  return XLogXOfCount(n, table) - sum;
}
}  // namespace internal

// Shannon entropy of class histograms (Shotton 2011 PARTS; Hough paper Eq. 2: U1 = -|A| sum P ln
// P).
class ShannonObjective {
 public:
  static constexpr uint32_t kTag = kShannonTag;
  // labels[s] in [0, num_classes).
  ShannonObjective(std::span<const int32_t> labels, int num_classes);
  int stat_size() const { return num_classes_; }
  int DrawMode(core::Rng& /*rng*/, const double* /*node_stats*/) const { return 0; }
  void Add(uint32_t sample, double* stats) const {
    const int32_t c = labels_[sample];
    stats[c] += weights_.empty() ? 1.0 : weights_[static_cast<size_t>(c)];
  }
  double WeightedImpurity(const double* stats, int /*mode*/) const {
    return WeightedClassEntropy(stats, num_classes_);
  }
  int num_classes() const { return num_classes_; }
  // The labels when every sample weighs 1 (plain Shannon), else nullptr: the trainer then counts
  // classes in integers, which scores exactly as the double statistics do.
  const int32_t* UnitWeightLabels() const { return weights_.empty() ? labels_.data() : nullptr; }

 protected:
  std::span<const int32_t> labels_;
  int num_classes_;
  std::vector<double> weights_;  // Per class; empty means 1.
};

// Class-reweighted Shannon entropy (stereo paper Eq. 3, after Kontschieder et al.): every sample of
// class c counts w_c = N / N_c, so rare classes weigh as much as common ones.
class ReweightedShannonObjective : public ShannonObjective {
 public:
  static constexpr uint32_t kTag = kReweightedShannonTag;
  // Weights from the class frequencies of `labels` (all samples, before bagging).
  ReweightedShannonObjective(std::span<const int32_t> labels, int num_classes);
  std::span<const double> class_weights() const { return weights_; }
};

// Variance reduction (sum of per-dimension squared deviations) of vector targets.
class VarianceObjective {
 public:
  static constexpr uint32_t kTag = kVarianceTag;
  // targets: num_samples x dim, row-major.
  VarianceObjective(std::span<const float> targets, int dim);
  int stat_size() const { return 1 + 2 * dim_; }
  int DrawMode(core::Rng& /*rng*/, const double* /*node_stats*/) const { return 0; }
  void Add(uint32_t sample, double* stats) const {
    const float* y = targets_.data() + static_cast<size_t>(sample) * static_cast<size_t>(dim_);
    stats[0] += 1.0;
    for (int d = 0; d < dim_; ++d) {
      stats[1 + d] += y[d];
      stats[1 + dim_ + d] += static_cast<double>(y[d]) * y[d];
    }
  }
  double WeightedImpurity(const double* stats, int mode) const;

 private:
  std::span<const float> targets_;
  int dim_;
};

enum class Covariance {
  kDiagonal,       // Independent dimensions (stereo paper Eq. 4).
  kFull,           // Full covariance (Hough paper Eq. 3).
  kBlockDiagonal,  // Independent blocks, full inside each (Hough paper Eq. 4: location, angles).
};

struct GaussianEntropyOptions {
  Covariance covariance = Covariance::kDiagonal;
  std::vector<int> blocks;     // Block sizes summing to dim, for kBlockDiagonal.
  double min_variance = 1e-6;  // Added to the covariance diagonal, so singular sets stay finite.
  // Hough paper Eq. 4 as printed: ln(|Gamma_l| + |Gamma_a|) instead of the Gaussian's
  // ln|Gamma_l| + ln|Gamma_a|. Off by default; kept so the paper can be reproduced literally.
  bool sum_block_determinants = false;
};

// Number of doubles the Gaussian statistics of `dim`-vectors need: n, sums, second moments.
int GaussianStatSize(int dim, const GaussianEntropyOptions& options);
// Adds y (dim floats) to Gaussian statistics laid out as GaussianStatSize describes.
void AddGaussian(const float* y, int dim, Covariance covariance, double* stats);
// n * H for the Gaussian fitted to the statistics, H = 0.5 * (D ln(2 pi e) + ln|Sigma|)
// (stereo Eq. 4 with diagonal Sigma, Hough Eq. 3-4 with full / block-diagonal Sigma); 0 if n == 0.
double GaussianWeightedEntropy(const double* stats, int dim, const GaussianEntropyOptions& options);

// Gaussian differential entropy of vector targets.
class GaussianEntropyObjective {
 public:
  static constexpr uint32_t kTag = kGaussianEntropyTag;
  GaussianEntropyObjective(std::span<const float> targets, int dim,
                           GaussianEntropyOptions options = {});
  int stat_size() const { return stat_size_; }
  int DrawMode(core::Rng& /*rng*/, const double* /*node_stats*/) const { return 0; }
  void Add(uint32_t sample, double* stats) const {
    AddGaussian(targets_.data() + static_cast<size_t>(sample) * static_cast<size_t>(dim_), dim_,
                options_.covariance, stats);
  }
  double WeightedImpurity(const double* stats, int /*mode*/) const {
    return GaussianWeightedEntropy(stats, dim_, options_);
  }

 private:
  std::span<const float> targets_;
  int dim_;
  GaussianEntropyOptions options_;
  int stat_size_;
};

// A discretised metric space U' = {u'_1..u'_V} with its sparse kernel matrix (MSIG paper Eq. 10):
// row i lists the neighbours J_i,m of u'_i and their weights K_i,m. Any metric works; bodymodels
// provides the body surface with geodesic distances.
struct MetricSpaceKernel {
  int num_points = 0;              // V
  std::vector<int32_t> row_begin;  // V + 1 offsets into neighbour / weight.
  std::vector<int32_t> neighbour;  // J_i,m
  std::vector<double> weight;      // K_i,m
  // The transpose, for scattering one bin's mass to the rows that read it.
  std::vector<int32_t> col_begin;
  std::vector<int32_t> col_row;
  std::vector<double> col_weight;

  // From rows given as (neighbour, weight) lists; builds the transpose. Weights must be >= 0.
  static MetricSpaceKernel FromRows(int num_points, std::vector<int32_t> row_begin,
                                    std::vector<int32_t> neighbour, std::vector<double> weight);
  // Euclidean point set (num_points x dim), kernel of Eq. 9 k = exp(-d^2 / (2 sigma^2)) truncated
  // at cutoff_sigmas * sigma, each row normalised to sum to one.
  static MetricSpaceKernel FromEuclideanPoints(std::span<const float> points, int dim, double sigma,
                                               double cutoff_sigmas = 3.0);
};

// MSIG entropy, paper Eq. 14: H = -sum_i g_i ln g_i over U', where g_i = (1/N) sum_m
// pi_{J_i,m} K_i,m (Eq. 12) smooths the histogram pi of the N samples over U'. Returns N * H;
// costs V + (nonzero bins) * M. `g` is scratch of size V, all zeros on entry and on return.
double MsigWeightedEntropy(const double* histogram, const MetricSpaceKernel& kernel,
                           std::vector<double>& g, std::vector<int32_t>& touched);

// One occupied cell of a candidate's per-threshold-bin histograms: `count` samples in threshold
// bin `bin` whose discretised target is U' point `point`.
struct MsigBinEntry {
  uint32_t bin;
  int32_t point;
  double count;
};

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
  // All thresholds of one candidate at once: raw_bins holds T + 1 histograms (bin b: samples
  // between thresholds b-1 and b); left[k] / right[k] become N * H of the samples left / right of
  // threshold k (right[T] is the whole node). Moving bin k from right to left changes g (Eq. 12)
  // only in the rows its occupied columns reach, so the entropies (Eq. 14) are updated
  // incrementally: O(T V + N M) per candidate instead of O(T (V + N M)).
  void SweepWeightedImpurities(std::span<const double> raw_bins, std::span<double> left,
                               std::span<double> right, int mode) const;
  // The same sweep from the occupied cells only, sorted by (bin, point): what the dense version
  // computes, bit for bit, without touching the (T + 1) x V empty cells of small nodes.
  void SweepEntries(std::span<const MsigBinEntry> entries, size_t num_bins, std::span<double> left,
                    std::span<double> right) const;
  int32_t TargetBin(uint32_t sample) const { return bins_[sample]; }

 private:
  std::span<const int32_t> bins_;
  const MetricSpaceKernel* kernel_;
};

// Hough forest objective (Gall & Lempitsky; Hough paper Eq. 2-4): class entropy U1 and the
// Gaussian entropy of the offsets / poses of foreground samples U2. Each node draws which one it
// optimises (kRandom), or every node uses U1 + weight * U2 (kWeightedSum).
class HoughObjective {
 public:
  static constexpr uint32_t kTag = kHoughTag;
  static constexpr bool kModeFromNodeStats = true;  // The trainer passes DrawMode real statistics.
  enum class Mix { kRandom, kWeightedSum };
  struct Options {
    Mix mix = Mix::kRandom;
    double regression_probability = 0.5;  // kRandom: chance a node optimises U2.
    double regression_weight = 1.0;       // kWeightedSum: weight of U2.
    int background_class = 0;             // Its samples carry no offset; -1 if none.
    double pure_fraction = 0.95;
    GaussianEntropyOptions gaussian{Covariance::kFull, {}, 1e-6, false};
  };
  // labels: num_samples; offsets: num_samples x dim (ignored for background samples).
  HoughObjective(std::span<const int32_t> labels, int num_classes, std::span<const float> offsets,
                 int dim, Options options);
  int stat_size() const { return num_classes_ + gaussian_size_; }
  // 0: class entropy, 1: offset entropy, 2: weighted sum. As in Gall & Lempitsky, a node whose
  // classes are nearly pure (largest class >= pure_fraction) optimises the offsets, and one
  // without foreground samples the classes, whatever the draw.
  int DrawMode(core::Rng& rng, const double* node_stats) const;
  void Add(uint32_t sample, double* stats) const {
    const int32_t c = labels_[sample];
    stats[c] += 1.0;
    if (c != options_.background_class)
      AddGaussian(offsets_.data() + static_cast<size_t>(sample) * static_cast<size_t>(dim_), dim_,
                  options_.gaussian.covariance, stats + num_classes_);
  }
  double WeightedImpurity(const double* stats, int mode) const;

 private:
  std::span<const int32_t> labels_;
  int num_classes_;
  std::span<const float> offsets_;
  int dim_;
  Options options_;
  int gaussian_size_;
};

}  // namespace posebench::forest
