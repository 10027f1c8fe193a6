#include "metrics/statistics.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/rng.h"
#include "core/thread_pool.h"

namespace posebench::metrics {
namespace {

TEST(FractionAtOrBelow, CountsValuesAtOrBelowEachThresholdWithNanAbove) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> values = {0.3, 0.1, nan, 0.2};
  const std::vector<double> thresholds = {0.3, 0.05, 0.15, 1e9};
  EXPECT_EQ(FractionAtOrBelow(values, thresholds), (std::vector<double>{0.75, 0.0, 0.25, 0.75}));
  EXPECT_EQ(FractionAtOrBelow({}, thresholds), (std::vector<double>{0, 0, 0, 0}));
}

TEST(Median, HandlesOddEvenAndEmpty) {
  EXPECT_DOUBLE_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_TRUE(std::isnan(Median({})));
}

TEST(Thresholds, IncludesBothEnds) {
  const std::vector<double> t = Thresholds(0.0, 0.3, 0.1);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t.back(), 0.3, 1e-12);
}

TEST(Bootstrap, ConstantValuesHaveAZeroWidthInterval) {
  const std::vector<double> values(50, 0.7);
  const Estimate e = BootstrapMean(values);
  EXPECT_DOUBLE_EQ(e.value, 0.7);
  EXPECT_DOUBLE_EQ(e.ci_low, 0.7);
  EXPECT_DOUBLE_EQ(e.ci_high, 0.7);
}

TEST(Bootstrap, IntervalCoversTheMeanAndMatchesTheStandardError) {
  core::Rng rng(5);
  std::vector<double> values(400);
  for (double& v : values) v = rng.Normal(1.0, 2.0);
  BootstrapOptions options;
  options.num_resamples = 2000;
  const Estimate e = BootstrapMean(values, options);
  EXPECT_LT(e.ci_low, e.value);
  EXPECT_GT(e.ci_high, e.value);
  // A 95% interval of a mean spans about 2 * 1.96 standard errors: 2 * 1.96 * 2 / sqrt(400) =
  // 0.392.
  EXPECT_NEAR(e.ci_high - e.ci_low, 0.392, 0.06);
}

TEST(Bootstrap, IsIdenticalForAnyThreadCountAndChangesWithTheSeed) {
  core::Rng rng(6);
  std::vector<double> values(100);
  for (double& v : values) v = rng.Uniform();
  core::SetDefaultThreadCount(1);
  const Estimate one = BootstrapMean(values);
  core::SetDefaultThreadCount(2);
  const Estimate two = BootstrapMean(values);
  EXPECT_EQ(one.ci_low, two.ci_low);
  EXPECT_EQ(one.ci_high, two.ci_high);
  BootstrapOptions other_seed;
  other_seed.seed = 99;
  EXPECT_NE(BootstrapMean(values, other_seed).ci_low, one.ci_low);
}

}  // namespace
}  // namespace posebench::metrics
