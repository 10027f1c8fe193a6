#include "metrics/classification_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/strings.h"

namespace posebench::metrics {

ConfusionMatrix::ConfusionMatrix(int num_classes) {
  if (num_classes <= 0)
    throw core::Error::Internal("ConfusionMatrix: num_classes must be positive");
  counts_.setZero(num_classes, num_classes);
}

void ConfusionMatrix::Add(int truth, int predicted, int64_t count) {
  if (truth < 0 || truth >= num_classes() || predicted < 0 || predicted >= num_classes()) {
    throw core::Error::BadInput("labels", core::StrCat("label pair (", truth, ", ", predicted,
                                                       ") outside [0, ", num_classes(), ")"));
  }
  counts_(truth, predicted) += count;
}

void ConfusionMatrix::Merge(const ConfusionMatrix& other) {
  if (other.num_classes() != num_classes())
    throw core::Error::Internal("ConfusionMatrix::Merge: sizes differ");
  counts_ += other.counts_;
}

double ConfusionMatrix::Accuracy() const {
  const int64_t n = total();
  return n > 0 ? static_cast<double>(counts_.trace()) / static_cast<double>(n) : 0.0;
}

std::vector<double> ConfusionMatrix::PerClassAccuracy() const {
  std::vector<double> accuracy;
  for (int c = 0; c < num_classes(); ++c) {
    const int64_t row = counts_.row(c).sum();
    accuracy.push_back(row > 0 ? static_cast<double>(counts_(c, c)) / static_cast<double>(row)
                               : std::numeric_limits<double>::quiet_NaN());
  }
  return accuracy;
}

double ConfusionMatrix::MeanClassAccuracy() const {
  double sum = 0.0;
  int n = 0;
  for (double a : PerClassAccuracy()) {
    if (std::isnan(a)) continue;
    sum += a;
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

LabelScores ScoreLabels(std::span<const ConfusionMatrix> per_frame,
                        const BootstrapOptions& bootstrap) {
  if (per_frame.empty()) throw core::Error::BadInput("metrics", "no frames to score");
  const int classes = per_frame[0].num_classes();
  LabelScores scores;
  scores.pooled = ConfusionMatrix(classes);
  for (const ConfusionMatrix& m : per_frame) scores.pooled.Merge(m);
  const auto pooled = [&](std::span<const int64_t> frames) {
    ConfusionMatrix sum(classes);
    for (int64_t f : frames) sum.Merge(per_frame[static_cast<size_t>(f)]);
    return sum;
  };
  const auto n = static_cast<int64_t>(per_frame.size());
  scores.accuracy = Bootstrap(
      n, [&](std::span<const int64_t> frames) { return pooled(frames).Accuracy(); }, bootstrap);
  scores.mean_class_accuracy = Bootstrap(
      n, [&](std::span<const int64_t> frames) { return pooled(frames).MeanClassAccuracy(); },
      bootstrap);
  return scores;
}

Estimate OrientationAccuracy(std::span<const int> truth_clusters,
                             std::span<const int> predicted_clusters,
                             const BootstrapOptions& bootstrap) {
  if (truth_clusters.size() != predicted_clusters.size())
    throw core::Error::BadInput("predictions",
                                core::StrCat(predicted_clusters.size(), " frames predicted, ",
                                             truth_clusters.size(), " in the ground truth"));
  std::vector<double> correct(truth_clusters.size());
  for (size_t f = 0; f < truth_clusters.size(); ++f) {
    if (truth_clusters[f] < 0)
      throw core::Error::BadInput("ground truth",
                                  core::StrCat("frame ", f, " has no orientation cluster"));
    correct[f] = predicted_clusters[f] >= 0 && predicted_clusters[f] == truth_clusters[f];
  }
  return BootstrapMean(correct, bootstrap);
}

}  // namespace posebench::metrics
