#include "forest/msig.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "core/rng.h"
#include "core/sparse_kernel.h"
#include "forest/features.h"
#include "forest/internal/evaluate_thresholds.h"
#include "forest/leaves.h"
#include "forest/train.h"

namespace posebench::forest {
namespace {

// A kernel built the way bodymodels builds the body's (GeodesicKernel::matrix): per U' point the
// neighbours within a cut-off in increasing index, weights exp(-d^2 / (2 sigma^2)) normalised per
// row and rounded to float, here with ring distances on V points standing in for geodesics.
core::SparseKernel BodyStyleKernel(int v, double sigma, double cutoff) {
  std::vector<int32_t> row_begin = {0}, neighbour;
  std::vector<double> weight;
  for (int i = 0; i < v; ++i) {
    std::vector<double> row;
    for (int j = 0; j < v; ++j) {
      const int steps = std::min(std::abs(i - j), v - std::abs(i - j));
      const double d = 0.01 * steps;
      if (d > cutoff) continue;
      neighbour.push_back(j);
      row.push_back(std::exp(-d * d / (2.0 * sigma * sigma)));
    }
    const double z = std::accumulate(row.begin(), row.end(), 0.0);
    for (double k : row) weight.push_back(static_cast<float>(k / z));
    row_begin.push_back(static_cast<int32_t>(neighbour.size()));
  }
  return core::SparseKernel::FromRows(v, std::move(row_begin), std::move(neighbour),
                                      std::move(weight));
}

TEST(Msig, BodyStyleKernelFeedsMsigObjectiveAndTraining) {
  const int v = 120;
  const core::SparseKernel kernel = BodyStyleKernel(v, 0.03, 0.09);
  core::Rng rng = core::Rng::ForItem(21, core::RngStream::kTest, 0);
  // Two features; the target's U' point (alpha of the sample) follows the first one.
  const int64_t n = 400;
  std::vector<float> rows;
  std::vector<int32_t> alpha;
  for (int64_t i = 0; i < n; ++i) {
    const double x = rng.Uniform();
    rows.push_back(static_cast<float>(x));
    rows.push_back(static_cast<float>(rng.Uniform()));
    alpha.push_back(static_cast<int32_t>(x * (v - 1)));
  }
  const MsigObjective objective(alpha, kernel);
  // The sweep's gains equal Eq. 14 computed set by set.
  std::vector<uint32_t> samples(static_cast<size_t>(n));
  std::iota(samples.begin(), samples.end(), 0u);
  std::vector<float> responses(rows.size() / 2);
  for (size_t i = 0; i < responses.size(); ++i) responses[i] = rows[2 * i];
  const std::vector<float> thresholds = {0.2f, 0.5f, 0.8f};
  std::vector<double> bins, gains(thresholds.size());
  std::vector<int64_t> counts;
  internal::EvaluateThresholds(objective, samples, responses, thresholds, 0, 1, bins, counts,
                               gains);
  auto entropy = [&](bool left_of, float t) {
    std::vector<double> histogram(v, 0.0), g(v, 0.0);
    std::vector<int32_t> touched;
    for (size_t i = 0; i < responses.size(); ++i)
      if ((responses[i] < t) == left_of) histogram[static_cast<size_t>(alpha[i])] += 1.0;
    return MsigWeightedEntropy(histogram.data(), kernel, g, touched);
  };
  for (size_t k = 0; k < thresholds.size(); ++k) {
    const double parent = entropy(true, 2.0f);
    const double want = (parent - entropy(true, thresholds[k]) - entropy(false, thresholds[k])) /
                        static_cast<double>(n);
    EXPECT_NEAR(gains[k], want, 1e-9) << k;
  }
  // And a forest trains on it, splitting on the feature the targets follow.
  const std::vector<float> columns = ToColumnMajor(rows, n, 2);
  const AxisAlignedFeature feature(columns, n, 2);
  std::vector<float> targets(alpha.begin(), alpha.end());
  const MeanVectorLeaf leaf(targets, 1);
  TrainOptions options;
  options.num_trees = 1;
  options.max_depth = 3;
  options.candidate_features = 2;
  const auto forest = Train(feature, objective, leaf, n, options);
  ASSERT_FALSE(forest.trees[0].nodes[0].is_leaf());
  EXPECT_EQ(forest.trees[0].nodes[0].params.index, 0u);
}

// The bounds only drop a candidate whose best gain is below the bar, and the exact sweep gives
// the same bits with a bar as without. Two objectives share the samples but not the targets, so
// the per-thread node mass must not carry over from one to the other.
TEST(Msig, PruningDropsOnlyCandidatesBelowTheBar) {
  const int v = 200;
  const core::SparseKernel kernel = BodyStyleKernel(v, 0.03, 0.09);
  core::Rng rng = core::Rng::ForItem(22, core::RngStream::kTest, 0);
  const size_t n = 300;
  std::vector<int32_t> smooth(n), rough(n);
  std::vector<float> base(n);
  for (size_t i = 0; i < n; ++i) {
    base[i] = rng.UniformFloat();
    smooth[i] = static_cast<int32_t>(base[i] * (v - 1));
    rough[i] = static_cast<int32_t>(rng.Uniform() * (v - 1));
  }
  std::vector<uint32_t> samples(n);
  std::iota(samples.begin(), samples.end(), 0u);
  const std::vector<float> thresholds = {0.1f, 0.3f, 0.45f, 0.5f, 0.55f, 0.7f, 0.9f};
  std::vector<double> bins, exact(thresholds.size()), pruned(thresholds.size());
  std::vector<int64_t> counts;
  int dropped = 0, kept = 0;
  for (const std::vector<int32_t>* alpha : {&smooth, &rough, &smooth}) {
    const MsigObjective objective(*alpha, kernel);
    for (int c = 0; c < 20; ++c) {
      // Responses from the target's feature mixed with noise, more noise for later candidates.
      const double mix = c / 19.0;
      std::vector<float> responses(n);
      for (size_t i = 0; i < n; ++i)
        responses[i] = static_cast<float>((1.0 - mix) * base[i] + mix * rng.Uniform());
      internal::EvaluateThresholds(objective, samples, responses, thresholds, 0, 1, bins, counts,
                                   exact);
      const double best = *std::max_element(exact.begin(), exact.end());
      for (double bar : {best * 0.5, best, best * 1.0001, best * 2.0}) {
        internal::EvaluateThresholds(objective, samples, responses, thresholds, 0, 1, bins, counts,
                                     pruned, nullptr, 0, bar);
        if (std::isinf(pruned[0]) && pruned[0] < 0.0 &&
            std::all_of(pruned.begin(), pruned.end(), [](double g) { return std::isinf(g); })) {
          EXPECT_LT(best, bar) << c;
          ++dropped;
        } else {
          for (size_t k = 0; k < thresholds.size(); ++k) EXPECT_EQ(pruned[k], exact[k]) << c;
          ++kept;
        }
      }
    }
  }
  EXPECT_GT(dropped, 0);
  EXPECT_GT(kept, 0);
}

}  // namespace
}  // namespace posebench::forest
