#include "fitting/normalized_cut.h"

#include <algorithm>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/rng.h"

namespace posebench::fitting {
namespace {

// Gaussian-kernel affinity exp(-|p_i - p_j|² / σ²) of 2-D points.
Eigen::MatrixXd KernelAffinity(const std::vector<Eigen::Vector2d>& points, double sigma) {
  const auto n = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd w(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      w(i, j) = std::exp(
          -(points[static_cast<size_t>(i)] - points[static_cast<size_t>(j)]).squaredNorm() /
          (sigma * sigma));
  return w;
}

// Points of two blobs, interleaved in node order so that no split by index separates them;
// blob[i] tells which blob point i belongs to.
std::vector<Eigen::Vector2d> TwoBlobs(int n0, int n1, std::vector<int>& blob) {
  core::Rng rng(11);
  std::vector<Eigen::Vector2d> points;
  blob.clear();
  int left0 = n0, left1 = n1;
  while (left0 + left1 > 0) {
    const bool first = left1 == 0 || (left0 > 0 && rng.Bernoulli(0.5));
    const Eigen::Vector2d centre = first ? Eigen::Vector2d(0, 0) : Eigen::Vector2d(10, 3);
    points.push_back(centre + Eigen::Vector2d(rng.Normal(), rng.Normal()));
    blob.push_back(first ? 0 : 1);
    --(first ? left0 : left1);
  }
  return points;
}

void ExpectSeparatesTheBlobs(int n0, int n1) {
  std::vector<int> blob;
  const Eigen::MatrixXd w = KernelAffinity(TwoBlobs(n0, n1, blob), 2.0);
  NormalizedCutOptions options;
  options.clusters = 2;
  const NormalizedCutSummary summary = NormalizedCut(w, options);
  ASSERT_EQ(summary.clusters, 2);
  // Labels are numbered by each cluster's first node; node 0's blob is cluster 0.
  for (size_t i = 0; i < blob.size(); ++i)
    EXPECT_EQ(summary.labels[i], blob[i] == blob[0] ? 0 : 1) << i;
  ASSERT_EQ(summary.cut_values.size(), 1u);
  EXPECT_LT(summary.cut_values[0], 1e-3);
  EXPECT_EQ(summary.fallback_splits, 0);
}

TEST(NormalizedCut, SeparatesTwoBlobsWithSpectra) {
  ExpectSeparatesTheBlobs(60, 45);
}

TEST(NormalizedCut, SeparatesTwoBlobsWithTheDenseSolver) {
  ExpectSeparatesTheBlobs(6, 7);
}

TEST(NormalizedCut, SpectraAndTheDenseSolverAgree) {
  core::Rng rng(12);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 150; ++i) points.emplace_back(rng.Uniform(0, 10), rng.Uniform(0, 4));
  const Eigen::MatrixXd w = KernelAffinity(points, 1.5);
  NormalizedCutOptions options;
  options.clusters = 6;
  const NormalizedCutSummary lanczos = NormalizedCut(w, options);
  options.dense_solver_below = 1000;
  const NormalizedCutSummary dense = NormalizedCut(w, options);
  EXPECT_GT(lanczos.spectra_solves, 0);
  EXPECT_EQ(lanczos.dense_solves + lanczos.spectra_solves, 9);
  EXPECT_EQ(dense.spectra_solves, 0);
  EXPECT_EQ(lanczos.labels, dense.labels);
}

TEST(NormalizedCut, ReturnsKNonEmptyClustersDeterministically) {
  core::Rng rng(13);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 300; ++i) points.emplace_back(rng.Uniform(0, 10), rng.Uniform(0, 10));
  const Eigen::MatrixXd w = KernelAffinity(points, 2.0);
  for (const int k : {1, 7, 100}) {
    NormalizedCutOptions options;
    options.clusters = k;
    const NormalizedCutSummary a = NormalizedCut(w, options);
    const NormalizedCutSummary b = NormalizedCut(w, options);
    ASSERT_EQ(a.clusters, k);
    ASSERT_EQ(a.labels.size(), points.size());
    ASSERT_EQ(a.cluster_sizes.size(), static_cast<size_t>(k));
    EXPECT_EQ(a.cut_values.size(), static_cast<size_t>(k - 1));
    std::vector<int> counted(static_cast<size_t>(k), 0);
    for (const int label : a.labels) {
      ASSERT_GE(label, 0);
      ASSERT_LT(label, k);
      ++counted[static_cast<size_t>(label)];
    }
    EXPECT_EQ(counted, a.cluster_sizes);
    EXPECT_EQ(*std::min_element(counted.begin(), counted.end()) > 0, true) << k;
    EXPECT_EQ(a.labels, b.labels);
    EXPECT_EQ(a.cut_values, b.cut_values);
    // Numbered by first node: the first node of cluster c comes before that of cluster c + 1.
    std::vector<int> seen;
    for (const int label : a.labels)
      if (std::find(seen.begin(), seen.end(), label) == seen.end()) seen.push_back(label);
    for (int c = 0; c < k; ++c) EXPECT_EQ(seen[static_cast<size_t>(c)], c);
  }
}

TEST(NormalizedCut, AsManyClustersAsNodesGivesSingletons) {
  core::Rng rng(14);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 9; ++i) points.emplace_back(rng.Uniform(0, 3), rng.Uniform(0, 3));
  NormalizedCutOptions options;
  options.clusters = 9;
  const NormalizedCutSummary summary = NormalizedCut(KernelAffinity(points, 1.0), options);
  EXPECT_EQ(summary.labels, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(NormalizedCut, HalvesNodesTheEigenvectorCannotSeparate) {
  // All affinities equal: every split is as good; the cut still yields K clusters.
  NormalizedCutOptions options;
  options.clusters = 4;
  const NormalizedCutSummary summary = NormalizedCut(Eigen::MatrixXd::Ones(30, 30), options);
  EXPECT_EQ(summary.clusters, 4);
  for (const int size : summary.cluster_sizes) EXPECT_GT(size, 0);
}

TEST(NormalizedCut, RejectsBadInput) {
  using ::testing::HasSubstr;
  const auto message = [](const Eigen::MatrixXd& w, int k) {
    NormalizedCutOptions options;
    options.clusters = k;
    try {
      NormalizedCut(w, options);
    } catch (const core::Error& e) {
      EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message(Eigen::MatrixXd::Ones(3, 4), 2), HasSubstr("must be square"));
  EXPECT_THAT(message(Eigen::MatrixXd::Ones(3, 3), 4), HasSubstr("fewer than the 4 clusters"));
  EXPECT_THAT(message(Eigen::MatrixXd::Ones(3, 3), 0), HasSubstr("clusters"));
  Eigen::MatrixXd w = Eigen::MatrixXd::Ones(4, 4);
  w(1, 2) = -1.0;
  w(2, 1) = -1.0;
  EXPECT_THAT(message(w, 2), HasSubstr("non-negative"));
  w(1, 2) = 0.5;
  w(2, 1) = 0.25;
  EXPECT_THAT(message(w, 2), HasSubstr("not symmetric"));
  w(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message(w, 2), HasSubstr("finite"));
}

}  // namespace
}  // namespace posebench::fitting
