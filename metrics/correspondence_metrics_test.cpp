#include "metrics/correspondence_metrics.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/error.h"

namespace posebench::metrics {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Three points on a line, 0.1 m apart: D = |i - j| * 0.1.
GeodesicTable LineTable() {
  GeodesicTable t;
  t.num_points = 3;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t.distances_m.push_back(0.1f * static_cast<float>(std::abs(i - j)));
  return t;
}

TEST(CorrespondenceErrors, LookUpTheTableAndMissingIsInfinite) {
  const GeodesicTable t = LineTable();
  const std::vector<uint32_t> truth = {0, 1, 2, 2};
  const std::vector<uint32_t> predicted = {0, 2, 0, kNoCorrespondencePoint};
  const std::vector<float> e = CorrespondenceErrors(truth, predicted, t);
  EXPECT_FLOAT_EQ(e[0], 0.0f);
  EXPECT_FLOAT_EQ(e[1], 0.1f);
  EXPECT_FLOAT_EQ(e[2], 0.2f);
  EXPECT_TRUE(std::isinf(e[3]));
  EXPECT_THROW(CorrespondenceErrors(truth, std::vector<uint32_t>{0, 1, 2, 3}, t), core::Error);
  EXPECT_THROW(CorrespondenceErrors(truth, std::vector<uint32_t>{0}, t), core::Error);
}

TEST(CorrespondenceCurve, PoolsPixelsOverFrames) {
  // Frame 0: errors 0, 0.09, 0.2; frame 1: 0.04 and one pixel without a prediction. (Errors are
  // floats compared with double thresholds: values are kept off the thresholds.)
  const std::vector<std::vector<float>> per_frame = {{0.0f, 0.09f, 0.2f}, {0.04f, kInf}};
  const std::vector<double> d = {0.0, 0.05, 0.1, 0.3};
  // Pooled over 5 pixels: <=0: 1, <=0.05: 2, <=0.1: 3, <=0.3: 4.
  EXPECT_EQ(CorrespondenceCurve(per_frame, d), (std::vector<double>{0.2, 0.4, 0.6, 0.8}));
  EXPECT_DOUBLE_EQ(CorrespondenceAccuracy(per_frame, 0.1).value, 0.6);
  EXPECT_NEAR(CorrespondenceCurveMean(per_frame, d).value, (0.2 + 0.4 + 0.6 + 0.8) / 4.0, 1e-12);
  // Mean over the 4 predicted pixels: (0 + 0.09 + 0.2 + 0.04) / 4.
  EXPECT_NEAR(MeanCorrespondenceError(per_frame).value, 0.0825, 1e-7);
}

TEST(CorrespondenceAccuracy, BootstrapIntervalContainsTheValueAndIsDeterministic) {
  std::vector<std::vector<float>> per_frame;
  for (int f = 0; f < 30; ++f)
    per_frame.push_back({0.01f * static_cast<float>(f % 7), 0.3f, 0.02f * static_cast<float>(f)});
  BootstrapOptions b;
  b.num_resamples = 200;
  b.seed = 3;
  const Estimate a = CorrespondenceAccuracy(per_frame, 0.15, b);
  const Estimate again = CorrespondenceAccuracy(per_frame, 0.15, b);
  EXPECT_LE(a.ci_low, a.value);
  EXPECT_GE(a.ci_high, a.value);
  EXPECT_LT(a.ci_low, a.ci_high);
  EXPECT_EQ(a.ci_low, again.ci_low);
  EXPECT_EQ(a.ci_high, again.ci_high);
}

}  // namespace
}  // namespace posebench::metrics
