// Split objectives and their contract. An objective aggregates per-sample statistics into a flat
// array of doubles (so the trainer can prefix-sum them over threshold bins) and scores a set by
// its count-weighted impurity W = n * H; the gain of a split is (W(parent) - W(left) - W(right)) /
// n. Objectives hold spans onto the caller's targets, which must outlive them; sample s indexes
// those targets. Like scikit-learn's Criterion, the contract is one required concept and named
// optional fast paths the trainer uses when an objective has them; every objective of the engine
// is checked against them below (MSIG in msig.h).
#pragma once

#include <concepts>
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

// What every objective provides (the trainer's only calls on it).
//   kTag: its model-file tag. stat_size(): doubles of statistics per set. Add(sample, stats): adds
//   one sample's statistics. WeightedImpurity(stats, mode): n * H of a set. DrawMode(rng,
//   node_stats): per node, which term it optimises (e.g. a Hough node's class or offset entropy);
//   node_stats are the node's statistics when ModeFromNodeStatsObjective holds, else unset.
template <typename O>
concept ForestObjective = requires(const O o, core::Rng& rng, double* stats) {
  { o.stat_size() } -> std::convertible_to<int>;
  { o.DrawMode(rng, static_cast<const double*>(stats)) } -> std::convertible_to<int>;
  o.Add(uint32_t{0}, stats);
  { o.WeightedImpurity(static_cast<const double*>(stats), 0) } -> std::convertible_to<double>;
  { O::kTag } -> std::convertible_to<uint32_t>;
};

// Optional: DrawMode reads the node's statistics, which the trainer then sums for every node.
template <typename O>
concept ModeFromNodeStatsObjective = ForestObjective<O> && requires {
  requires O::kModeFromNodeStats;
};

// Optional fast path: every sample weighs 1 and carries a class label. UnitWeightLabels() gives
// the labels (in [0, num_classes())) or nullptr when the weights are not all 1 after all; the
// trainer then counts classes in integers, which scores bit for bit as the double statistics do.
template <typename O>
concept UnitWeightLabelObjective = ForestObjective<O> && requires(const O o) {
  { o.UnitWeightLabels() } -> std::same_as<const int32_t*>;
  { o.num_classes() } -> std::convertible_to<int>;
};

// Optional fast path: the objective scores all thresholds of one candidate itself, from the
// samples and their threshold bins (bin b: between thresholds b-1 and b, num_bins = T + 1):
// left[k] / right[k] become W of the samples left / right of threshold k, right[T] W of the whole
// node. With prune_below > -inf it may instead return false (left / right unset) when no
// threshold's gain per sample can reach prune_below; otherwise it returns true, with the values
// it gives without prune_below.
template <typename O>
concept SweepObjective = ForestObjective<O> &&
    requires(const O o, std::span<const uint32_t> ids, std::span<double> out) {
  { o.SweepSamples(ids, ids, size_t{0}, out, out, 0.0) } -> std::same_as<bool>;
};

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

static_assert(UnitWeightLabelObjective<ShannonObjective>);
static_assert(UnitWeightLabelObjective<ReweightedShannonObjective>);  // Always nullptr: weighted.
static_assert(ForestObjective<VarianceObjective>);
static_assert(ForestObjective<GaussianEntropyObjective>);
static_assert(ModeFromNodeStatsObjective<HoughObjective>);

}  // namespace posebench::forest

// MSIG, the metric-space objective, has its own file; objectives.h names every objective.
#include "forest/msig.h"  // IWYU pragma: export
