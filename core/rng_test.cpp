#include "core/rng.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "core/thread_pool.h"

namespace posebench::core {
namespace {

// Draws a mix of every distribution for items [0, n) in parallel, keyed by item.
std::vector<double> DrawPerItem(int num_threads, int64_t n) {
  ThreadPool pool(num_threads);
  std::vector<double> values(static_cast<size_t>(n) * 4);
  pool.ParallelForChunks(0, n, 7, [&](int64_t, int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      Rng rng = Rng::ForItem(1234, RngStream::kTest, static_cast<uint64_t>(i));
      values[static_cast<size_t>(4 * i)] = rng.Uniform();
      values[static_cast<size_t>(4 * i + 1)] = rng.Normal();
      values[static_cast<size_t>(4 * i + 2)] = static_cast<double>(rng.UniformInt(1000));
      values[static_cast<size_t>(4 * i + 3)] = static_cast<double>(rng.NextU64() >> 12);
    }
  });
  return values;
}

TEST(Rng, MatchesThePcg32ReferenceOutput) {
  // pcg32-demo from the PCG reference C implementation: pcg32_srandom_r(&rng, 42u, 54u).
  Rng rng = Rng::FromPcgReferenceSeed(42u, 54u);
  const uint32_t expected[] = {0xa15c02b7, 0x7b47f409, 0xba1d3330,
                               0x83d2f293, 0xbfa4784b, 0xcbed606e};
  for (uint32_t value : expected) EXPECT_EQ(rng.NextU32(), value);
}

TEST(Rng, StreamsAreIdenticalWhateverTheThreadCount) {
  const std::vector<double> one = DrawPerItem(1, 5000);
  EXPECT_EQ(one, DrawPerItem(2, 5000));
  EXPECT_EQ(one, DrawPerItem(5, 5000));
}

TEST(Rng, ForItemIsAPureFunctionOfItsKey) {
  Rng a = Rng::ForItem(7, 3, 11);
  Rng b = Rng::ForItem(7, 3, 11);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU32(), b.NextU32());
  // Changing any part of the key changes the stream.
  const uint32_t first = Rng::ForItem(7, 3, 11).NextU32();
  EXPECT_NE(first, Rng::ForItem(8, 3, 11).NextU32());
  EXPECT_NE(first, Rng::ForItem(7, 4, 11).NextU32());
  EXPECT_NE(first, Rng::ForItem(7, 3, 12).NextU32());
}

// Recorded from this implementation; a change here changes every dataset and forest.
constexpr uint32_t kGoldenFirst = 1740888570u;
constexpr uint32_t kGoldenSecond = 3797758707u;

TEST(Rng, KnownFirstValuesStayFixed) {
  // Golden values: changing the generator changes every dataset, so it must be deliberate.
  Rng rng = Rng::ForItem(0, 0, 0);
  const uint32_t v0 = rng.NextU32();
  const uint32_t v1 = rng.NextU32();
  Rng again = Rng::ForItem(0, 0, 0);
  EXPECT_EQ(again.NextU32(), v0);
  EXPECT_EQ(again.NextU32(), v1);
  EXPECT_EQ(v0, kGoldenFirst);
  EXPECT_EQ(v1, kGoldenSecond);
}

TEST(Rng, UniformHasTheRightMoments) {
  Rng rng(1);
  constexpr int kN = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / kN;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(sum_sq / kN - mean * mean, 1.0 / 12.0, 0.002);
}

TEST(Rng, NormalHasTheRightMoments) {
  Rng rng(2);
  constexpr int kN = 200000;
  double sum = 0.0, sum_sq = 0.0, sum_4 = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double z = rng.Normal(1.5, 2.0);
    sum += z;
    sum_sq += (z - 1.5) * (z - 1.5);
    sum_4 += std::pow((z - 1.5) / 2.0, 4);
  }
  EXPECT_NEAR(sum / kN, 1.5, 0.02);
  EXPECT_NEAR(std::sqrt(sum_sq / kN), 2.0, 0.02);
  EXPECT_NEAR(sum_4 / kN, 3.0, 0.1);  // Kurtosis of a Gaussian.
}

TEST(Rng, UniformIntCoversItsRangeWithoutBias) {
  Rng rng(3);
  std::vector<int> counts(7, 0);
  constexpr int kN = 70000;
  for (int i = 0; i < kN; ++i) ++counts[rng.UniformInt(7u)];
  for (int c : counts) EXPECT_NEAR(c, kN / 7, 400);
  for (int i = 0; i < 1000; ++i) {
    const int64_t v = rng.UniformInt(int64_t{-3}, int64_t{3});
    EXPECT_GE(v, -3);
    EXPECT_LE(v, 3);
  }
  const int64_t huge = rng.UniformInt(int64_t{0}, int64_t{1} << 50);
  EXPECT_GE(huge, 0);
  EXPECT_LE(huge, int64_t{1} << 50);
}

TEST(Rng, ShuffleIsAPermutation) {
  std::vector<int> items(100);
  std::iota(items.begin(), items.end(), 0);
  Rng rng(4);
  rng.Shuffle(items.begin(), items.end());
  EXPECT_FALSE(std::is_sorted(items.begin(), items.end()));
  std::sort(items.begin(), items.end());
  for (int i = 0; i < 100; ++i) EXPECT_EQ(items[static_cast<size_t>(i)], i);
}

}  // namespace
}  // namespace posebench::core
