// Confusion matrices and accuracies of per-pixel labels (body parts) or per-frame classes
// (orientation clusters). Labels are integers in [0, num_classes).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace posebench::metrics {

class ConfusionMatrix {
 public:
  explicit ConfusionMatrix(int num_classes);

  // Counts one sample; throws a bad-input Error for a label outside [0, num_classes).
  void Add(int truth, int predicted, int64_t count = 1);
  void Merge(const ConfusionMatrix& other);

  int num_classes() const { return static_cast<int>(counts_.rows()); }
  int64_t total() const { return counts_.sum(); }
  // counts()(truth, predicted).
  const Eigen::Matrix<int64_t, Eigen::Dynamic, Eigen::Dynamic>& counts() const { return counts_; }

  // Fraction of samples whose prediction equals the truth.
  double Accuracy() const;
  // Recall per class (NaN for a class with no samples).
  std::vector<double> PerClassAccuracy() const;
  // Mean of the per-class accuracies that are not NaN (balanced accuracy).
  double MeanClassAccuracy() const;

 private:
  Eigen::Matrix<int64_t, Eigen::Dynamic, Eigen::Dynamic> counts_;
};

}  // namespace posebench::metrics
