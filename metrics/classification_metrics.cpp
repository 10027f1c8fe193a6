#include "metrics/classification_metrics.h"

#include <cmath>
#include <limits>

#include "core/error.h"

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

}  // namespace posebench::metrics
