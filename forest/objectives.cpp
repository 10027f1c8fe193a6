#include "forest/objectives.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "forest/internal/x_log_x.h"

namespace posebench::forest {
namespace {

constexpr int kMaxFullDim = 16;

// ln det of the dim x dim symmetric positive-definite matrix a (row-major, overwritten) by
// Cholesky; a non-positive pivot (round-off on a degenerate set) is clamped to `floor`.
double LogDetSpd(double* a, int dim, int stride, double floor) {
  double log_det = 0.0;
  for (int j = 0; j < dim; ++j) {
    double d = a[j * stride + j];
    for (int k = 0; k < j; ++k) d -= a[j * stride + k] * a[j * stride + k];
    d = std::max(d, floor);
    const double l = std::sqrt(d);
    a[j * stride + j] = l;
    log_det += std::log(d);
    for (int i = j + 1; i < dim; ++i) {
      double v = a[i * stride + j];
      for (int k = 0; k < j; ++k) v -= a[i * stride + k] * a[j * stride + k];
      a[i * stride + j] = v / l;
    }
  }
  return log_det;
}

int UpperIndex(int i, int j, int dim) {  // i <= j, row-major upper triangle.
  return i * dim - i * (i - 1) / 2 + (j - i);
}

}  // namespace

double WeightedClassEntropy(const double* class_weights, int num_classes) {
  const double* table = internal::XLogXTable();
  double n = 0.0, sum = 0.0;
  for (int c = 0; c < num_classes; ++c) {
    const double w = class_weights[c];
    if (w == 0.0) continue;
    n += w;
    sum += internal::XLogXOfWeight(w, table);
  }
  return internal::XLogXOfWeight(n, table) - sum;
}

ShannonObjective::ShannonObjective(std::span<const int32_t> labels, int num_classes)
    : labels_(labels), num_classes_(num_classes) {
  if (num_classes < 1) throw core::Error::BadInput("forest.num_classes", "must be >= 1");
  for (int32_t c : labels)
    if (c < 0 || c >= num_classes)
      throw core::Error::BadInput("forest.labels", "label outside [0, num_classes)");
}

ReweightedShannonObjective::ReweightedShannonObjective(std::span<const int32_t> labels,
                                                       int num_classes)
    : ShannonObjective(labels, num_classes) {
  std::vector<double> count(static_cast<size_t>(num_classes), 0.0);
  for (int32_t c : labels) count[static_cast<size_t>(c)] += 1.0;
  const double total = static_cast<double>(labels.size());
  weights_.resize(static_cast<size_t>(num_classes));
  for (size_t c = 0; c < count.size(); ++c) weights_[c] = count[c] > 0.0 ? total / count[c] : 0.0;
}

VarianceObjective::VarianceObjective(std::span<const float> targets, int dim)
    : targets_(targets), dim_(dim) {
  if (dim < 1) throw core::Error::BadInput("forest.target_dim", "must be >= 1");
}

double VarianceObjective::WeightedImpurity(const double* stats, int /*mode*/) const {
  const double n = stats[0];
  if (n <= 0.0) return 0.0;
  double sse = 0.0;
  for (int d = 0; d < dim_; ++d) sse += stats[1 + dim_ + d] - stats[1 + d] * stats[1 + d] / n;
  return std::max(sse, 0.0);
}

int GaussianStatSize(int dim, const GaussianEntropyOptions& options) {
  return options.covariance == Covariance::kDiagonal ? 1 + 2 * dim : 1 + dim + dim * (dim + 1) / 2;
}

void AddGaussian(const float* y, int dim, Covariance covariance, double* stats) {
  stats[0] += 1.0;
  for (int d = 0; d < dim; ++d) stats[1 + d] += y[d];
  double* second = stats + 1 + dim;
  if (covariance == Covariance::kDiagonal) {
    for (int d = 0; d < dim; ++d) second[d] += static_cast<double>(y[d]) * y[d];
    return;
  }
  int k = 0;
  for (int i = 0; i < dim; ++i)
    for (int j = i; j < dim; ++j) second[k++] += static_cast<double>(y[i]) * y[j];
}

double GaussianWeightedEntropy(const double* stats, int dim,
                               const GaussianEntropyOptions& options) {
  const double n = stats[0];
  if (n <= 0.0) return 0.0;
  const double* sum = stats + 1;
  const double* second = stats + 1 + dim;
  const double log_2pie = std::log(2.0 * std::numbers::pi * std::numbers::e);
  const double floor = options.min_variance;
  if (options.covariance == Covariance::kDiagonal) {
    double log_det = 0.0;
    for (int d = 0; d < dim; ++d) {
      const double var = std::max((second[d] - sum[d] * sum[d] / n) / n, 0.0) + floor;
      log_det += std::log(var);
    }
    return n * 0.5 * (dim * log_2pie + log_det);
  }
  std::array<double, kMaxFullDim * kMaxFullDim> a{};
  auto cov = [&](int i, int j) {
    const int lo = std::min(i, j), hi = std::max(i, j);
    return (second[UpperIndex(lo, hi, dim)] - sum[lo] * sum[hi] / n) / n + (i == j ? floor : 0.0);
  };
  double log_det = 0.0;
  if (options.covariance == Covariance::kFull) {
    for (int i = 0; i < dim; ++i)
      for (int j = 0; j < dim; ++j) a[static_cast<size_t>(i * kMaxFullDim + j)] = cov(i, j);
    log_det = LogDetSpd(a.data(), dim, kMaxFullDim, floor * 1e-3);
  } else {
    int offset = 0;
    double det_sum = 0.0;
    for (int size : options.blocks) {
      for (int i = 0; i < size; ++i)
        for (int j = 0; j < size; ++j)
          a[static_cast<size_t>(i * kMaxFullDim + j)] = cov(offset + i, offset + j);
      const double block = LogDetSpd(a.data(), size, kMaxFullDim, floor * 1e-3);
      log_det += block;
      det_sum += std::exp(block);
      offset += size;
    }
    // Hough Eq. 4 as printed; the entropy term then is ln of a sum, not of a product.
    if (options.sum_block_determinants) log_det = std::log(det_sum);
  }
  return n * 0.5 * (dim * log_2pie + log_det);
}

GaussianEntropyObjective::GaussianEntropyObjective(std::span<const float> targets, int dim,
                                                   GaussianEntropyOptions options)
    : targets_(targets), dim_(dim), options_(std::move(options)) {
  if (dim < 1) throw core::Error::BadInput("forest.target_dim", "must be >= 1");
  if (options_.covariance != Covariance::kDiagonal && dim > kMaxFullDim)
    throw core::Error::BadInput("forest.target_dim", "full covariance supports at most 16 dims");
  if (options_.covariance == Covariance::kBlockDiagonal) {
    int total = 0;
    for (int b : options_.blocks) {
      if (b < 1) throw core::Error::BadInput("forest.covariance_blocks", "sizes must be >= 1");
      total += b;
    }
    if (total != dim)
      throw core::Error::BadInput("forest.covariance_blocks", "sizes must sum to target_dim");
  }
  if (!(options_.min_variance > 0.0))
    throw core::Error::BadInput("forest.min_variance", "must be positive");
  stat_size_ = GaussianStatSize(dim, options_);
}

HoughObjective::HoughObjective(std::span<const int32_t> labels, int num_classes,
                               std::span<const float> offsets, int dim, Options options)
    : labels_(labels),
      num_classes_(num_classes),
      offsets_(offsets),
      dim_(dim),
      options_(std::move(options)) {
  if (num_classes < 1) throw core::Error::BadInput("forest.num_classes", "must be >= 1");
  if (dim < 1 || offsets.size() != labels.size() * static_cast<size_t>(dim))
    throw core::Error::BadInput("forest.offsets", "must hold num_samples x dim values");
  if (options_.gaussian.covariance != Covariance::kDiagonal && dim > kMaxFullDim)
    throw core::Error::BadInput("forest.target_dim", "full covariance supports at most 16 dims");
  for (int32_t c : labels)
    if (c < 0 || c >= num_classes)
      throw core::Error::BadInput("forest.labels", "label outside [0, num_classes)");
  gaussian_size_ = GaussianStatSize(dim, options_.gaussian);
}

int HoughObjective::DrawMode(core::Rng& rng, const double* node_stats) const {
  const bool regression = rng.Bernoulli(options_.regression_probability);
  if (options_.mix == Mix::kWeightedSum) return 2;
  double total = 0.0, largest = 0.0;
  for (int c = 0; c < num_classes_; ++c) {
    total += node_stats[c];
    largest = std::max(largest, node_stats[c]);
  }
  const double foreground = node_stats[num_classes_];  // The Gaussian statistics' count.
  if (foreground <= 0.0) return 0;
  if (total > 0.0 && largest >= options_.pure_fraction * total) return 1;
  return regression ? 1 : 0;
}

double HoughObjective::WeightedImpurity(const double* stats, int mode) const {
  const double classes = mode == 1 ? 0.0 : WeightedClassEntropy(stats, num_classes_);
  if (mode == 0) return classes;
  const double offsets = GaussianWeightedEntropy(stats + num_classes_, dim_, options_.gaussian);
  return mode == 1 ? offsets : classes + options_.regression_weight * offsets;
}

}  // namespace posebench::forest
