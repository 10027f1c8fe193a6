// Split objectives: each aggregates per-sample statistics into a flat array of doubles (so the
// trainer can prefix-sum them over threshold bins) and scores a set by its count-weighted impurity
// n * H. The gain of a split is (W(parent) - W(left) - W(right)) / n. Objectives hold spans onto
// the caller's targets, which must outlive them; sample s indexes those targets.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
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
  std::vector<double>
      col_sum;  // Per column j: sum_i K_i,j, the smoothed mass one sample at j adds.

  // From rows given as (neighbour, weight) lists; builds the transpose. Weights must be >= 0.
  static MetricSpaceKernel FromRows(int num_points, std::vector<int32_t> row_begin,
                                    std::vector<int32_t> neighbour, std::vector<double> weight);
  // Euclidean point set (num_points x dim), kernel of Eq. 9 k = exp(-d^2 / (2 sigma^2)) truncated
  // at cutoff_sigmas * sigma, each row normalised to sum to one.
  static MetricSpaceKernel FromEuclideanPoints(std::span<const float> points, int dim, double sigma,
                                               double cutoff_sigmas = 3.0);
};

namespace internal {
// ln x for normal x > 0, from IEEE double operations only (no libm, no table),
// so that MSIG gains are the same on every x86-64 machine and whatever vector width the compiler
// gives the loops that call it: x = 2^e m with m in [sqrt(1/2), sqrt(2)), and ln m = 2 atanh(s),
// s = (m - 1) / (m + 1), |s| < 0.1716, summed to s^19 (truncation < 1e-16 relative).
inline double MsigLog(double x) {
  // With t = bits(x) + 2^63 - bits(sqrt(1/2)), the top 12 bits of t are e + 2048, where e is the
  // exponent of x plus one where its mantissa is >= sqrt(2) (the carry); only 64-bit adds, masks
  // and logical shifts, which SSE2 has for every lane.
  constexpr uint64_t kBias = 0x8000000000000000ULL - 0x3fe6a09e667f3bcdULL;
  constexpr uint64_t kTop12 = 0xfff0000000000000ULL;
  const auto bits = std::bit_cast<uint64_t>(x);
  const uint64_t t = bits + kBias;
  const double m = std::bit_cast<double>(bits - (t & kTop12) + 0x8000000000000000ULL);
  // e as a double, exactly: 2^52 + (e + 2048) has those integer bits as its mantissa.
  const double e = std::bit_cast<double>((t >> 52) | 0x4330000000000000ULL) - (0x1p52 + 2048.0);
  const double f = m - 1.0;  // Exact (Sterbenz).
  const double s = f / (2.0 + f);
  const double z = s * s;
  // 2 atanh(s) = 2 s (1 + z / 3 + z^2 / 5 + ...), z = s^2 < 0.0295: to z^9 (Horner).
  double series = 1.0 / 19.0;
  for (double c :
       {1.0 / 17.0, 1.0 / 15.0, 1.0 / 13.0, 1.0 / 11.0, 1.0 / 9.0, 1.0 / 7.0, 1.0 / 5.0, 1.0 / 3.0})
    series = c + z * series;
  const double log_m = 2.0 * s + 2.0 * s * (z * series);
  constexpr double kLn2 = 0.6931471805599453094;
  return e * kLn2 + log_m;
}
// x ln x (Eq. 14's terms) for x >= 0 with MsigLog, which is finite for 0 and subnormals (it
// reads them as numbers in [1, 2) times 2^-1023), so 0 gives exactly 0 without a branch and loops
// over it vectorise.
inline double MsigXLogX(double x) {
  return x * MsigLog(x);
}
}  // namespace internal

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
  // All thresholds of one candidate at once: sample_bins[i] in [0, num_bins) is the threshold bin
  // of samples[i] (bin b: between thresholds b-1 and b); left[k] / right[k] become N * H of the
  // samples left / right of threshold k (right[T], T = num_bins - 1, is the whole node). Each
  // side is built up bin by bin: a bin changes g (Eq. 12) only in the rows its occupied (bin,
  // U' point) cells reach through the kernel, so the entropies (Eq. 14) are updated
  // incrementally, O(n + cells * M) per candidate, with no O(V) or O(T V) term.
  // With prune_below > -inf, returns false (left / right unset) when an upper bound on every
  // threshold's gain per sample is below prune_below (the best gain the caller has already):
  // the candidate cannot win, and the bound skips the logarithms of the exact sweep. Otherwise
  // fills left / right, the same values as without prune_below, and returns true.
  bool SweepSamples(std::span<const uint32_t> samples, std::span<const uint32_t> sample_bins,
                    size_t num_bins, std::span<double> left, std::span<double> right,
                    double prune_below = -std::numeric_limits<double>::infinity()) const;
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
