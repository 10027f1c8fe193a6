// Confusion matrices and accuracies of per-pixel labels (body parts) or per-frame classes
// (orientation clusters). Labels are integers in [0, num_classes).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "metrics/statistics.h"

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

// Per-pixel part scores of a set of frames: confusion[f] holds frame f's counts (truth x
// predicted). A method that leaves a foreground pixel unlabelled counts it in an extra class that
// never occurs in the truth, so it lowers both accuracies.
struct LabelScores {
  Estimate accuracy;             // Pooled fraction of correct pixels, bootstrapped over frames.
  Estimate mean_class_accuracy;  // Mean per-class recall of the pooled matrix, bootstrapped.
  ConfusionMatrix pooled{1};     // Sum of the frames' matrices.
};
LabelScores ScoreLabels(std::span<const ConfusionMatrix> per_frame,
                        const BootstrapOptions& bootstrap = {});

// Orientation-cluster accuracy (stereo paper §4.2, Fig. 2b; 89.9% with 30 clusters there): the
// fraction of frames whose predicted orientation cluster equals the true one, bootstrapped over
// frames. A negative prediction means "no prediction" and is wrong. Throws a bad-input Error when
// the lengths differ or a true cluster is negative.
Estimate OrientationAccuracy(std::span<const int> truth_clusters,
                             std::span<const int> predicted_clusters,
                             const BootstrapOptions& bootstrap = {});

}  // namespace posebench::metrics
