#include "forest/train.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "core/rng.h"
#include "core/thread_pool.h"
#include "forest/features.h"
#include "forest/internal/class_counts.h"
#include "forest/internal/evaluate_thresholds.h"
#include "forest/internal/sort_floats.h"
#include "forest/internal/threshold_bins.h"
#include "forest/leaves.h"
#include "forest/model_file.h"
#include "forest/objectives.h"

namespace posebench::forest {
namespace {

struct Dense {
  std::vector<float> columns;
  std::vector<int32_t> labels;
  int64_t n = 0;
  int dims = 0;
};

// Two features uniform in [-1, 1]; label_of(x0, x1) gives the class.
template <typename LabelOf>
Dense MakeDense(int64_t n, int dims, uint64_t seed, const LabelOf& label_of) {
  Dense d;
  d.n = n;
  d.dims = dims;
  std::vector<float> rows;
  core::Rng rng = core::Rng::ForItem(seed, core::RngStream::kTest, 0);
  for (int64_t i = 0; i < n; ++i) {
    for (int f = 0; f < dims; ++f) rows.push_back(static_cast<float>(rng.Uniform(-1, 1)));
    d.labels.push_back(
        label_of(rows[static_cast<size_t>(i * dims)], rows[static_cast<size_t>(i * dims + 1)]));
  }
  d.columns = ToColumnMajor(rows, n, dims);
  return d;
}

double Accuracy(const Forest<AxisAlignedFeature::Params>& forest, const Dense& test, int classes) {
  const AxisAlignedFeature feature(test.columns, test.n, test.dims);
  std::vector<float> p(static_cast<size_t>(test.n * classes));
  PredictAverage(forest, feature, test.n, p);
  const auto predicted = ArgMaxRows(p, classes);
  int64_t correct = 0;
  for (int64_t i = 0; i < test.n; ++i)
    correct += predicted[static_cast<size_t>(i)] == test.labels[static_cast<size_t>(i)];
  return static_cast<double>(correct) / static_cast<double>(test.n);
}

Forest<AxisAlignedFeature::Params> TrainDense(const Dense& train, int classes,
                                              const TrainOptions& options,
                                              TrainSummary* summary = nullptr) {
  const AxisAlignedFeature feature(train.columns, train.n, train.dims);
  const ShannonObjective objective(train.labels, classes);
  const ClassHistogramLeaf leaf(train.labels, classes);
  return Train(feature, objective, leaf, train.n, options, summary);
}

// SortFloats (network up to 256 values, radix sort above) orders the floats' bit patterns as
// std::sort does their order-preserving keys, for every size around the paths' edges, with
// duplicates, signed zeros, infinities and NaNs of both signs.
TEST(SortFloats, EqualsSortedOrderPreservingKeys) {
  core::Rng rng = core::Rng::ForItem(5, core::RngStream::kTest, 0);
  const float specials[] = {0.0f,
                            -0.0f,
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(),
                            -std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::denorm_min(),
                            1.0f};
  auto key = [](float f) {
    uint32_t u;
    std::memcpy(&u, &f, sizeof(u));
    return (u & 0x80000000u) != 0 ? ~u : u | 0x80000000u;
  };
  for (size_t n : {0,  1,  2,   3,   5,   15,  16,  17,  31,  32,  33, 63,
                   64, 65, 100, 127, 128, 129, 255, 256, 257, 300, 512}) {
    for (int trial = 0; trial < 3; ++trial) {
      std::vector<float> values;
      for (size_t i = 0; i < n; ++i) {
        const double u = rng.Uniform();
        if (u < 0.1)
          values.push_back(specials[rng.UniformInt(8)]);
        else if (u < 0.3 && !values.empty())
          values.push_back(values[rng.UniformInt(static_cast<uint32_t>(values.size()))]);
        else
          values.push_back(static_cast<float>(rng.Uniform(-1e3, 1e3)));
      }
      std::vector<uint32_t> want;
      for (float v : values) want.push_back(key(v));
      std::sort(want.begin(), want.end());
      internal::SortFloats(values);
      ASSERT_EQ(values.size(), n);
      for (size_t i = 0; i < n; ++i) ASSERT_EQ(key(values[i]), want[i]) << n << " " << i;
    }
  }
}

// The bin of r is the number of thresholds <= r (what std::upper_bound counts), for the counted
// (<= 32 thresholds), blocked (<= 128) and bucketed (33-128, many responses) SIMD paths and the
// padded search (more), at block edges, for infinities, signed zeros and NaN responses.
TEST(ThresholdBins, EqualsUpperBoundForEveryThresholdCount) {
  core::Rng rng = core::Rng::ForItem(7, core::RngStream::kTest, 1);
  const float inf = std::numeric_limits<float>::infinity();
  int bucketed = 0, bucketed_expected = 0;
  for (size_t t = 1; t <= 140; ++t) {
    std::vector<float> thresholds;
    while (thresholds.size() < t) thresholds.push_back(static_cast<float>(rng.Uniform(-4, 4)));
    if (t % 5 == 0) thresholds.back() = inf;
    if (t % 7 == 0) thresholds.front() = -inf;
    if (t % 3 == 0) thresholds[t / 2] = 0.0f;
    std::sort(thresholds.begin(), thresholds.end());
    thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());
    std::vector<float> queries = {inf, -inf, 0.0f, -0.0f, std::nanf("")};
    for (float v : thresholds) {
      queries.push_back(v);
      queries.push_back(std::nextafter(v, inf));
      queries.push_back(std::nextafter(v, -inf));
    }
    for (int k = 0; k < 200; ++k) queries.push_back(static_cast<float>(rng.Uniform(-5, 5)));
    while (queries.size() % 4 != 0) queries.push_back(1.0f);
    // Built for few responses (blocked / counted / searched) and for many (bucketed, 33-128
    // finite thresholds).
    for (const size_t responses : {size_t{0}, internal::ThresholdBins::kMinBucketResponses}) {
      internal::ThresholdBins bins;
      bins.Build(thresholds, responses);
      if (responses > 0 && t > 32 && t <= 128 && t % 5 != 0 && t % 7 != 0) ++bucketed_expected;
      bucketed += bins.bucketed();
      for (size_t i = 0; i < queries.size(); i += 4) {
        size_t four[4];
        bins.Bin4(queries.data() + i, four);
        for (size_t q = 0; q < 4; ++q) {
          const float r = queries[i + q];
          const auto expected = static_cast<size_t>(
              std::upper_bound(thresholds.begin(), thresholds.end(), r) - thresholds.begin());
          const size_t want = std::isnan(r) ? 0 : expected;
          ASSERT_EQ(bins.Bin(r), want) << "t=" << thresholds.size() << " r=" << r;
          ASSERT_EQ(four[q], want) << "t=" << thresholds.size() << " r=" << r;
        }
      }
    }
  }
#if defined(__SSE2__)
  // Uniform thresholds rarely put more than 8 in one of 256 buckets: most such builds bucket.
  EXPECT_GT(bucketed, bucketed_expected / 2);
#endif
}

// ShannonObjective seen only through its double statistics (no UnitWeightLabels): the reference
// the integer class counts must equal bit for bit.
struct DoubleShannon {
  static constexpr uint32_t kTag = ShannonObjective::kTag;
  const ShannonObjective& shannon;
  int stat_size() const { return shannon.stat_size(); }
  int DrawMode(core::Rng& rng, const double* stats) const { return shannon.DrawMode(rng, stats); }
  void Add(uint32_t sample, double* stats) const { shannon.Add(sample, stats); }
  double WeightedImpurity(const double* stats, int mode) const {
    return shannon.WeightedImpurity(stats, mode);
  }
};

// Plain Shannon counts classes in integers over the classes present in the node only
// (GatherPresentClasses): the gains equal the double statistics over all classes bit for bit,
// for nodes holding a few of many classes and all of them, and for sample subsets.
TEST(EvaluateThresholds, PresentClassCountsEqualDoubleStatisticsBitForBit) {
  core::Rng rng = core::Rng::ForItem(9, core::RngStream::kTest, 3);
  for (int trial = 0; trial < 40; ++trial) {
    const int classes = 1 + trial % 31;
    const int present = 1 + static_cast<int>(rng.UniformInt(static_cast<uint32_t>(classes)));
    const size_t n = 2 + rng.UniformInt(300);
    std::vector<int32_t> labels(n + 50);
    for (int32_t& l : labels)
      l = static_cast<int32_t>(rng.UniformInt(static_cast<uint32_t>(present)) * classes / present);
    std::vector<uint32_t> samples;
    for (uint32_t s = 0; s < labels.size(); ++s)
      if (samples.size() < n && rng.Uniform() < 0.8) samples.push_back(s);
    std::vector<float> responses;
    for (size_t i = 0; i < samples.size(); ++i)
      responses.push_back(static_cast<float>(rng.UniformInt(40)) * 0.25f);
    std::vector<float> thresholds;
    for (float v = 0.25f; v < 10.0f; v += 0.25f + static_cast<float>(rng.UniformInt(3)) * 0.25f)
      thresholds.push_back(v);
    const ShannonObjective shannon(labels, classes);
    const DoubleShannon reference{shannon};
    std::vector<double> bins, fast(thresholds.size()), slow(thresholds.size());
    std::vector<int64_t> counts;
    const int min_leaf = 1 + trial % 3;
    internal::EvaluateThresholds(shannon, samples, responses, thresholds, 0, min_leaf, bins, counts,
                                 fast);
    internal::EvaluateThresholds(reference, samples, responses, thresholds, 0, min_leaf, bins,
                                 counts, slow);
    std::vector<int32_t> gathered(samples.size());
    const int node_classes =
        internal::GatherPresentClasses(labels.data(), samples, classes, gathered.data());
    EXPECT_LE(node_classes, present);
    std::vector<double> given(thresholds.size());
    internal::EvaluateThresholds(shannon, samples, responses, thresholds, 0, min_leaf, bins, counts,
                                 given, gathered.data(), node_classes);
    for (size_t k = 0; k < thresholds.size(); ++k) {
      ASSERT_EQ(std::memcmp(&fast[k], &slow[k], sizeof(double)), 0) << trial << " " << k;
      ASSERT_EQ(std::memcmp(&given[k], &slow[k], sizeof(double)), 0) << trial << " " << k;
    }
  }
}

TEST(Train, LearnsASeparableProblemToOver99Percent) {
  // Four classes by intervals of x0; the other features are noise.
  auto label = [](float x0, float /*x1*/) { return static_cast<int32_t>((x0 + 1.0f) * 2.0f); };
  const Dense train = MakeDense(4000, 4, 1, label), test = MakeDense(2000, 4, 2, label);
  TrainOptions options;
  options.num_trees = 5;
  options.max_depth = 12;
  options.candidate_features = 4;
  options.bootstrap = true;
  TrainSummary summary;
  const auto forest = TrainDense(train, 4, options, &summary);
  EXPECT_GT(Accuracy(forest, test, 4), 0.99);
  EXPECT_EQ(forest.trees.size(), 5u);
  EXPECT_GT(summary.num_splits, 0);
  EXPECT_LE(summary.max_depth_reached, 12);
  EXPECT_GT(summary.feature_evaluations, 0);
}

TEST(Train, XorNeedsDepthTwo) {
  // XOR of two half-planes. x1's boundary is off-centre so that the root's best split (x0 = 0)
  // has some gain on its own; a balanced XOR gives a greedy root nothing to choose by.
  auto label = [](float x0, float x1) { return static_cast<int32_t>((x0 > 0) != (x1 > 0.3f)); };
  const Dense train = MakeDense(4000, 2, 3, label), test = MakeDense(2000, 2, 4, label);
  TrainOptions options;
  options.num_trees = 1;
  options.candidate_features = 8;  // Drawn with replacement: both features appear almost surely.
  options.candidate_thresholds = 64;
  options.max_depth = 1;
  EXPECT_LT(Accuracy(TrainDense(train, 2, options), test, 2), 0.75);
  options.max_depth = 2;
  EXPECT_GT(Accuracy(TrainDense(train, 2, options), test, 2), 0.97);
}

TEST(Train, StopsOnDepthSampleCountAndGain) {
  auto label = [](float x0, float /*x1*/) { return static_cast<int32_t>(x0 > 0); };
  const Dense train = MakeDense(1000, 2, 5, label);
  TrainOptions options;
  options.num_trees = 1;
  options.max_depth = 0;
  EXPECT_EQ(TrainDense(train, 2, options).trees[0].nodes.size(), 1u);
  // A pure split at x0 = 0 leaves two pure children: nothing more to gain.
  options.max_depth = 10;
  options.candidate_thresholds = 1000;
  options.candidate_features = 8;
  TrainSummary summary;
  TrainDense(train, 2, options, &summary);
  EXPECT_EQ(summary.num_splits, 1);
  options.min_samples_split = 2000;
  EXPECT_EQ(TrainDense(train, 2, options).trees[0].nodes.size(), 1u);
}

TEST(Train, OneAndTwoThreadsGiveBitIdenticalForests) {
  auto label = [](float x0, float x1) { return static_cast<int32_t>((x0 * x0 + x1 * x1) * 3); };
  const Dense train = MakeDense(3000, 6, 6, label);
  TrainOptions options;
  options.num_trees = 3;
  options.max_depth = 10;
  options.candidate_features = 5;
  options.bootstrap = true;
  const int before = core::DefaultThreadCount();
  core::SetDefaultThreadCount(1);
  const std::string one = EncodeModel(ToRawModel(TrainDense(train, 7, options)));
  core::SetDefaultThreadCount(2);  // Two trees side by side, then one with parallel levels.
  const std::string two = EncodeModel(ToRawModel(TrainDense(train, 7, options)));
  core::SetDefaultThreadCount(3);  // All three side by side.
  const std::string three = EncodeModel(ToRawModel(TrainDense(train, 7, options)));
  core::SetDefaultThreadCount(before);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, three);
  options.seed = 2;
  EXPECT_NE(one, EncodeModel(ToRawModel(TrainDense(train, 7, options))));
}

TEST(Train, UniformThresholdsAndSubsamplingAlsoLearn) {
  auto label = [](float x0, float x1) { return static_cast<int32_t>(x0 > x1); };
  const Dense train = MakeDense(3000, 2, 7, label), test = MakeDense(1000, 2, 8, label);
  TrainOptions options;
  options.num_trees = 5;
  options.max_depth = 14;
  options.candidate_features = 2;
  options.threshold_mode = ThresholdMode::kUniform;
  options.samples_per_tree = 2000;
  EXPECT_GT(Accuracy(TrainDense(train, 2, options), test, 2), 0.95);
}

TEST(Train, RegressionWithGaussianEntropyAndMeanLeaves) {
  // y = (step(x0), 2 * step(x1)) in 2D: the forest must recover the four corner means.
  const Dense data = MakeDense(2000, 2, 9, [](float, float) { return 0; });
  std::vector<float> targets;
  for (int64_t i = 0; i < data.n; ++i) {
    const float x0 = data.columns[static_cast<size_t>(i)];
    const float x1 = data.columns[static_cast<size_t>(data.n + i)];
    targets.push_back(x0 > 0 ? 1.0f : 0.0f);
    targets.push_back(x1 > 0 ? 2.0f : 0.0f);
  }
  const AxisAlignedFeature feature(data.columns, data.n, data.dims);
  GaussianEntropyOptions g;
  g.covariance = Covariance::kFull;
  const GaussianEntropyObjective objective(targets, 2, g);
  const MeanVectorLeaf leaf(targets, 2);
  TrainOptions options;
  options.num_trees = 1;
  options.max_depth = 4;
  options.candidate_features = 2;
  options.candidate_thresholds = 4000;  // Every distinct response: exact split positions.
  options.min_samples_leaf = 20;
  const auto forest = Train(feature, objective, leaf, data.n, options);
  std::vector<float> out(static_cast<size_t>(data.n * 2));
  PredictAverage(forest, feature, data.n, out);
  double error = 0.0;
  for (size_t i = 0; i < out.size(); ++i)
    error = std::max(error, std::abs(double{out[i]} - targets[i]));
  EXPECT_LT(error, 1e-5);
}

TEST(Train, HoughForestWithModeLeavesPoolsModesPerTree) {
  const Dense data =
      MakeDense(2000, 3, 10, [](float x0, float) { return static_cast<int32_t>(x0 > -0.2f); });
  std::vector<float> offsets;
  for (int64_t i = 0; i < data.n; ++i) {
    const float x1 = data.columns[static_cast<size_t>(data.n + i)];
    const bool background = data.labels[static_cast<size_t>(i)] == 0;
    offsets.push_back(background ? NAN : x1 > 0 ? 0.5f : -0.5f);  // Mode leaves skip NaN.
    offsets.push_back(0.1f);
  }
  const AxisAlignedFeature feature(data.columns, data.n, data.dims);
  const HoughObjective objective(data.labels, 2, offsets, 2, HoughObjective::Options{});
  const ModesLeaf leaf(offsets, 2, ModesLeaf::Options{2, 0.1, 50, 30});
  TrainOptions options;
  options.num_trees = 2;
  options.max_depth = 6;
  options.candidate_features = 3;
  options.candidate_thresholds = 4000;
  options.min_samples_leaf = 10;
  const auto forest = Train(feature, objective, leaf, data.n, options);
  std::vector<float> pooled(static_cast<size_t>(data.n) * 2 * 6);
  PredictPooled(forest, feature, data.n, pooled);
  // Sample 0's top mode in each tree is (+-0.5, 0.1) matching its own offset.
  int64_t matches = 0, fg = 0;
  for (int64_t i = 0; i < data.n; ++i) {
    if (data.labels[static_cast<size_t>(i)] == 0) continue;
    ++fg;
    const float* m = pooled.data() + i * 12;
    matches += std::abs(m[1] - offsets[static_cast<size_t>(2 * i)]) < 0.05f &&
               std::abs(m[2] - 0.1f) < 0.05f && m[0] > 0.5f;
  }
  EXPECT_GT(static_cast<double>(matches) / static_cast<double>(fg), 0.95);
}

TEST(Train, BadOptionsAreRefusedWithTheKey) {
  const Dense train = MakeDense(10, 2, 11, [](float, float) { return 0; });
  TrainOptions options;
  options.num_trees = 0;
  try {
    TrainDense(train, 1, options);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("forest.num_trees"), std::string::npos);
  }
}

}  // namespace
}  // namespace posebench::forest
