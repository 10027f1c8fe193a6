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
