#include "metrics/classification_metrics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"

namespace posebench::metrics {
namespace {

TEST(ConfusionMatrix, AccuraciesMatchHandCounts) {
  ConfusionMatrix m(3);
  m.Add(0, 0, 8);
  m.Add(0, 1, 2);
  m.Add(1, 1, 5);
  // Class 2 never occurs in the truth.
  EXPECT_EQ(m.total(), 15);
  EXPECT_DOUBLE_EQ(m.Accuracy(), 13.0 / 15.0);
  const std::vector<double> per_class = m.PerClassAccuracy();
  EXPECT_DOUBLE_EQ(per_class[0], 0.8);
  EXPECT_DOUBLE_EQ(per_class[1], 1.0);
  EXPECT_TRUE(std::isnan(per_class[2]));
  EXPECT_DOUBLE_EQ(m.MeanClassAccuracy(), 0.9);
  ConfusionMatrix other(3);
  other.Add(2, 0);
  m.Merge(other);
  EXPECT_EQ(m.counts()(2, 0), 1);
  EXPECT_THROW(m.Add(3, 0), core::Error);
}

}  // namespace
}  // namespace posebench::metrics

namespace posebench::metrics {
namespace {

TEST(ScoreLabels, PoolsFramesAndCountsUnlabelledPixelsAsWrong) {
  // Classes 0, 1 and the "unlabelled" class 2.
  ConfusionMatrix f0(3), f1(3);
  f0.Add(0, 0, 3);
  f0.Add(1, 2, 1);  // A class-1 pixel left unlabelled.
  f1.Add(1, 1, 2);
  f1.Add(0, 1, 2);
  const std::vector<ConfusionMatrix> frames = {f0, f1};
  const LabelScores s = ScoreLabels(frames);
  EXPECT_DOUBLE_EQ(s.accuracy.value, 5.0 / 8.0);
  // Recall: class 0 3/5, class 1 2/3; class 2 never true.
  EXPECT_DOUBLE_EQ(s.mean_class_accuracy.value, (3.0 / 5.0 + 2.0 / 3.0) / 2.0);
  EXPECT_EQ(s.pooled.counts()(0, 1), 2);
  EXPECT_LE(s.accuracy.ci_low, s.accuracy.value);
  EXPECT_GE(s.accuracy.ci_high, s.accuracy.value);
}

TEST(OrientationAccuracy, IsTheFractionOfFramesInTheRightCluster) {
  const std::vector<int> truth = {0, 3, 3, 7};
  const std::vector<int> predicted = {0, 3, 2, -1};
  EXPECT_DOUBLE_EQ(OrientationAccuracy(truth, predicted).value, 0.5);
  EXPECT_THROW(OrientationAccuracy(truth, std::vector<int>{0}), core::Error);
  EXPECT_THROW(OrientationAccuracy(std::vector<int>{-1}, std::vector<int>{0}), core::Error);
}

}  // namespace
}  // namespace posebench::metrics
