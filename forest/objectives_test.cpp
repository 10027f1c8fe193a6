#include "forest/objectives.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/rng.h"
#include "forest/internal/evaluate_thresholds.h"
#include "forest/msig.h"

namespace posebench::forest {
namespace {

std::vector<uint32_t> Iota(size_t n) {
  std::vector<uint32_t> v(n);
  std::iota(v.begin(), v.end(), 0u);
  return v;
}

// Gains from the prefix-sum evaluator for the given responses and thresholds.
template <typename Objective>
std::vector<double> FastGains(const Objective& objective, const std::vector<float>& responses,
                              const std::vector<float>& thresholds, int mode = 0,
                              int min_leaf = 1) {
  const auto samples = Iota(responses.size());
  std::vector<double> bins, gains(thresholds.size());
  std::vector<int64_t> counts;
  internal::EvaluateThresholds(objective, samples, responses, thresholds, mode, min_leaf, bins,
                               counts, gains);
  return gains;
}

// Brute force: gain = H(parent) - sum |side| / n H(side) with H computed from scratch by `h`.
template <typename EntropyOfSet>
std::vector<double> BruteGains(const std::vector<float>& responses,
                               const std::vector<float>& thresholds, const EntropyOfSet& h) {
  std::vector<double> gains;
  const auto all = Iota(responses.size());
  const double n = static_cast<double>(responses.size());
  for (float t : thresholds) {
    std::vector<uint32_t> left, right;
    for (uint32_t s : all) (responses[s] < t ? left : right).push_back(s);
    gains.push_back(h(all) - static_cast<double>(left.size()) / n * h(left) -
                    static_cast<double>(right.size()) / n * h(right));
  }
  return gains;
}

struct Problem {
  std::vector<float> responses;
  std::vector<float> thresholds;
};

Problem RandomProblem(uint64_t item, int n = 10) {
  core::Rng rng = core::Rng::ForItem(7, core::RngStream::kTest, item);
  Problem p;
  for (int i = 0; i < n; ++i) p.responses.push_back(static_cast<float>(rng.Uniform()));
  std::vector<float> sorted = p.responses;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 1; i < n; ++i) p.thresholds.push_back(sorted[static_cast<size_t>(i)]);
  return p;
}

double ShannonOf(const std::vector<int32_t>& labels, const std::vector<uint32_t>& set, int classes,
                 const std::vector<double>& weights = {}) {
  std::vector<double> count(static_cast<size_t>(classes), 0.0);
  double total = 0.0;
  for (uint32_t s : set) {
    const double w = weights.empty() ? 1.0 : weights[static_cast<size_t>(labels[s])];
    count[static_cast<size_t>(labels[s])] += w;
    total += w;
  }
  double h = 0.0;
  for (double c : count)
    if (c > 0) h -= c / total * std::log(c / total);
  return h;
}

TEST(ShannonObjective, GainMatchesBruteForceOnTenSamples) {
  for (uint64_t trial = 0; trial < 20; ++trial) {
    const Problem p = RandomProblem(trial);
    core::Rng rng = core::Rng::ForItem(8, core::RngStream::kTest, trial);
    std::vector<int32_t> labels;
    for (int i = 0; i < 10; ++i) labels.push_back(static_cast<int32_t>(rng.UniformInt(3)));
    const ShannonObjective objective(labels, 3);
    const auto fast = FastGains(objective, p.responses, p.thresholds);
    const auto brute = BruteGains(p.responses, p.thresholds,
                                  [&](const auto& set) { return ShannonOf(labels, set, 3); });
    for (size_t k = 0; k < fast.size(); ++k) EXPECT_NEAR(fast[k], brute[k], 1e-12) << k;
  }
}

TEST(ReweightedShannonObjective, WeightsAreTotalOverClassCountAndGainMatchesBruteForce) {
  const std::vector<int32_t> labels = {0, 0, 0, 0, 0, 0, 0, 1, 1, 2};
  const ReweightedShannonObjective objective(labels, 3);
  ASSERT_EQ(objective.class_weights().size(), 3u);
  EXPECT_DOUBLE_EQ(objective.class_weights()[0], 10.0 / 7.0);
  EXPECT_DOUBLE_EQ(objective.class_weights()[1], 5.0);
  EXPECT_DOUBLE_EQ(objective.class_weights()[2], 10.0);
  const std::vector<double> w(objective.class_weights().begin(), objective.class_weights().end());
  const Problem p = RandomProblem(3);
  const auto fast = FastGains(objective, p.responses, p.thresholds);
  // Weighted sets: the brute force weighs each side by its share of the total weight.
  for (size_t k = 0; k < fast.size(); ++k) {
    std::vector<uint32_t> all = Iota(10), left, right;
    for (uint32_t s : all) (p.responses[s] < p.thresholds[k] ? left : right).push_back(s);
    auto weight = [&](const std::vector<uint32_t>& set) {
      double sum = 0;
      for (uint32_t s : set) sum += w[static_cast<size_t>(labels[s])];
      return sum;
    };
    const double total = weight(all);
    const double expected =
        (total * ShannonOf(labels, all, 3, w) - weight(left) * ShannonOf(labels, left, 3, w) -
         weight(right) * ShannonOf(labels, right, 3, w)) /
        10.0;
    EXPECT_NEAR(fast[k], expected, 1e-12) << k;
  }
}

TEST(VarianceObjective, GainMatchesBruteForceOnTenSamples) {
  const Problem p = RandomProblem(11);
  core::Rng rng = core::Rng::ForItem(9, core::RngStream::kTest, 0);
  std::vector<float> targets;
  for (int i = 0; i < 20; ++i) targets.push_back(static_cast<float>(rng.Normal()));
  const VarianceObjective objective(targets, 2);
  auto h = [&](const std::vector<uint32_t>& set) {  // Mean squared deviation, summed over dims.
    double total = 0;
    for (int d = 0; d < 2; ++d) {
      double mean = 0;
      for (uint32_t s : set) mean += targets[s * 2 + static_cast<uint32_t>(d)];
      mean /= static_cast<double>(set.size());
      for (uint32_t s : set) total += std::pow(targets[s * 2 + static_cast<uint32_t>(d)] - mean, 2);
    }
    return total / static_cast<double>(set.size());
  };
  const auto fast = FastGains(objective, p.responses, p.thresholds);
  const auto brute = BruteGains(p.responses, p.thresholds, h);
  for (size_t k = 0; k < fast.size(); ++k) EXPECT_NEAR(fast[k], brute[k], 1e-9) << k;
}

TEST(GaussianEntropy, MatchesClosedFormForKnownCovariance) {
  // Four points (+-a, +-b) have covariance diag(a^2, b^2) exactly.
  const double a = 0.5, b = 2.0;
  const std::vector<float> targets = {0.5f, 2.0f, -0.5f, 2.0f, 0.5f, -2.0f, -0.5f, -2.0f};
  const double closed =
      0.5 * (2 * std::log(2 * std::numbers::pi * std::numbers::e) + std::log(a * a * b * b));
  for (Covariance c : {Covariance::kDiagonal, Covariance::kFull}) {
    GaussianEntropyOptions options;
    options.covariance = c;
    options.min_variance = 1e-12;
    const GaussianEntropyObjective objective(targets, 2, options);
    std::vector<double> stats(static_cast<size_t>(objective.stat_size()), 0.0);
    for (uint32_t s = 0; s < 4; ++s) objective.Add(s, stats.data());
    EXPECT_NEAR(objective.WeightedImpurity(stats.data(), 0) / 4.0, closed, 1e-9);
  }
}

TEST(GaussianEntropy, FullAndBlockCovarianceMatchBruteForceDeterminants) {
  core::Rng rng = core::Rng::ForItem(10, core::RngStream::kTest, 0);
  const int n = 40, dim = 5;
  std::vector<float> targets;
  for (int i = 0; i < n; ++i) {
    const double z = rng.Normal();
    for (int d = 0; d < dim; ++d) targets.push_back(static_cast<float>(rng.Normal() + d * z));
  }
  Eigen::MatrixXd y(n, dim);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d) y(i, d) = targets[static_cast<size_t>(i * dim + d)];
  const Eigen::MatrixXd centred = y.rowwise() - y.colwise().mean();
  const double floor = 1e-6;
  const Eigen::MatrixXd cov =
      centred.transpose() * centred / n + floor * Eigen::MatrixXd::Identity(dim, dim);
  const double log_2pie = std::log(2 * std::numbers::pi * std::numbers::e);
  const double full = 0.5 * (dim * log_2pie + std::log(cov.determinant()));
  const double block = 0.5 * (dim * log_2pie + std::log(cov.topLeftCorner(3, 3).determinant()) +
                              std::log(cov.bottomRightCorner(2, 2).determinant()));
  const double summed =
      0.5 * (dim * log_2pie + std::log(cov.topLeftCorner(3, 3).determinant() +
                                       cov.bottomRightCorner(2, 2).determinant()));
  struct Case {
    GaussianEntropyOptions options;
    double expected;
  };
  const std::vector<Case> cases = {{{Covariance::kFull, {}, floor, false}, full},
                                   {{Covariance::kBlockDiagonal, {3, 2}, floor, false}, block},
                                   {{Covariance::kBlockDiagonal, {3, 2}, floor, true}, summed}};
  for (const Case& c : cases) {
    const GaussianEntropyObjective objective(targets, dim, c.options);
    std::vector<double> stats(static_cast<size_t>(objective.stat_size()), 0.0);
    for (uint32_t s = 0; s < static_cast<uint32_t>(n); ++s) objective.Add(s, stats.data());
    EXPECT_NEAR(objective.WeightedImpurity(stats.data(), 0) / n, c.expected, 1e-8);
  }
}

TEST(GaussianEntropy, LargeSampleApproachesTheDistributionsEntropy) {
  core::Rng rng = core::Rng::ForItem(12, core::RngStream::kTest, 0);
  const double sigma = 0.3;
  std::vector<float> targets;
  for (int i = 0; i < 200000; ++i) targets.push_back(static_cast<float>(rng.Normal(1.0, sigma)));
  const GaussianEntropyObjective objective(targets, 1);
  std::vector<double> stats(3, 0.0);
  for (uint32_t s = 0; s < targets.size(); ++s) objective.Add(s, stats.data());
  const double h =
      objective.WeightedImpurity(stats.data(), 0) / static_cast<double>(targets.size());
  EXPECT_NEAR(h, 0.5 * std::log(2 * std::numbers::pi * std::numbers::e * sigma * sigma), 5e-3);
}

TEST(GaussianEntropy, GainMatchesBruteForce) {
  const Problem p = RandomProblem(13);
  core::Rng rng = core::Rng::ForItem(13, core::RngStream::kTest, 1);
  std::vector<float> targets;
  for (int i = 0; i < 30; ++i) targets.push_back(static_cast<float>(rng.Normal()));
  GaussianEntropyOptions options;
  options.covariance = Covariance::kFull;
  const GaussianEntropyObjective objective(targets, 3, options);
  auto h = [&](const std::vector<uint32_t>& set) {
    Eigen::MatrixXd y(static_cast<int>(set.size()), 3);
    for (size_t i = 0; i < set.size(); ++i)
      for (int d = 0; d < 3; ++d)
        y(static_cast<int>(i), d) = targets[set[i] * 3 + static_cast<uint32_t>(d)];
    const Eigen::MatrixXd c = y.rowwise() - y.colwise().mean();
    const Eigen::MatrixXd cov = c.transpose() * c / static_cast<double>(set.size()) +
                                1e-6 * Eigen::MatrixXd::Identity(3, 3);
    return 0.5 *
           (3 * std::log(2 * std::numbers::pi * std::numbers::e) + std::log(cov.determinant()));
  };
  const auto fast = FastGains(objective, p.responses, p.thresholds);
  const auto brute = BruteGains(p.responses, p.thresholds, h);
  for (size_t k = 0; k < fast.size(); ++k) EXPECT_NEAR(fast[k], brute[k], 1e-7) << k;
}

// V points evenly on a circle of radius 1: a metric space with an obvious neighbourhood.
std::vector<float> CirclePoints(int v) {
  std::vector<float> points;
  for (int i = 0; i < v; ++i) {
    const double a = 2 * std::numbers::pi * i / v;
    points.push_back(static_cast<float>(std::cos(a)));
    points.push_back(static_cast<float>(std::sin(a)));
  }
  return points;
}

TEST(Msig, SparseEntropyMatchesDenseEquations12And14) {
  const int v = 60;
  const auto kernel = MetricSpaceKernel::FromEuclideanPoints(CirclePoints(v), 2, 0.2);
  core::Rng rng = core::Rng::ForItem(14, core::RngStream::kTest, 0);
  std::vector<double> histogram(v, 0.0);
  for (int i = 0; i < 25; ++i) histogram[rng.UniformInt(20)] += 1.0;
  const double n = 25.0;
  double dense = 0.0;
  for (int i = 0; i < v; ++i) {
    double g = 0.0;  // Eq. 12.
    for (int32_t m = kernel.row_begin[static_cast<size_t>(i)];
         m < kernel.row_begin[static_cast<size_t>(i) + 1]; ++m)
      g += histogram[static_cast<size_t>(kernel.neighbour[static_cast<size_t>(m)])] *
           kernel.weight[static_cast<size_t>(m)] / n;
    if (g > 0) dense -= g * std::log(g);  // Eq. 14.
  }
  std::vector<double> g(v, 0.0);
  std::vector<int32_t> touched;
  EXPECT_NEAR(MsigWeightedEntropy(histogram.data(), kernel, g, touched), n * dense, 1e-10);
  for (double x : g) EXPECT_EQ(x, 0.0);  // Scratch is left clean.
}

// Spearman rank correlation.
double RankCorrelation(const std::vector<double>& a, const std::vector<double>& b) {
  auto ranks = [](const std::vector<double>& x) {
    std::vector<size_t> order(x.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](size_t i, size_t j) { return x[i] < x[j]; });
    std::vector<double> r(x.size());
    for (size_t k = 0; k < order.size(); ++k) r[order[k]] = static_cast<double>(k);
    return r;
  };
  const auto ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size());
  double d2 = 0;
  for (size_t i = 0; i < a.size(); ++i) d2 += (ra[i] - rb[i]) * (ra[i] - rb[i]);
  return 1.0 - 6.0 * d2 / (n * (n * n - 1.0));
}

TEST(Msig, LinearTimeGainRanksSplitsLikeNaiveKdeEntropyOfEquation8) {
  const int v = 200;
  const double sigma = 0.15;
  const auto points = CirclePoints(v);
  const auto kernel = MetricSpaceKernel::FromEuclideanPoints(points, 2, sigma);
  core::Rng rng = core::Rng::ForItem(15, core::RngStream::kTest, 0);
  // 60 samples in three clusters of target positions on the circle.
  std::vector<int32_t> bins;
  for (int i = 0; i < 60; ++i) {
    const int centre = (i % 3) * 60;
    bins.push_back((centre + static_cast<int>(rng.UniformInt(15)) + v) % v);
  }
  const MsigObjective objective(bins, kernel);
  // Naive Eq. 8 with the continuous kernel of Eq. 9 on the samples' positions.
  auto kde = [&](const std::vector<uint32_t>& set) {
    double h = 0.0;
    const double n = static_cast<double>(set.size());
    for (uint32_t i : set) {
      double f = 0.0;
      for (uint32_t j : set) {
        const double dx =
            points[static_cast<size_t>(bins[i]) * 2] - points[static_cast<size_t>(bins[j]) * 2];
        const double dy = points[static_cast<size_t>(bins[i]) * 2 + 1] -
                          points[static_cast<size_t>(bins[j]) * 2 + 1];
        f += std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma));
      }
      h -= std::log(f / n) / n;
    }
    return h;
  };
  // Candidate splits: random features whose responses mix the cluster identity with noise.
  std::vector<double> msig, naive;
  const auto all = Iota(bins.size());
  for (int candidate = 0; candidate < 40; ++candidate) {
    const double signal = rng.Uniform();
    std::vector<float> responses;
    for (size_t i = 0; i < bins.size(); ++i)
      responses.push_back(static_cast<float>(signal * static_cast<double>(i % 3 == 0) +
                                             (1 - signal) * rng.Uniform()));
    const std::vector<float> threshold = {0.5f * static_cast<float>(signal) + 0.25f};
    const auto fast = FastGains(objective, responses, threshold);
    const auto brute = BruteGains(responses, threshold, kde);
    if (!std::isfinite(fast[0])) continue;
    msig.push_back(fast[0]);
    naive.push_back(brute[0]);
  }
  ASSERT_GE(msig.size(), 30u);
  EXPECT_GT(RankCorrelation(msig, naive), 0.9);
}

TEST(Msig, IncrementalSweepGainsMatchBruteForceEntropies) {
  const int v = 80;
  const auto kernel = MetricSpaceKernel::FromEuclideanPoints(CirclePoints(v), 2, 0.15);
  for (uint64_t trial = 0; trial < 10; ++trial) {
    core::Rng rng = core::Rng::ForItem(18, core::RngStream::kTest, trial);
    const Problem p = RandomProblem(100 + trial, 40);
    std::vector<int32_t> bins;
    for (int i = 0; i < 40; ++i) bins.push_back(static_cast<int32_t>(rng.UniformInt(v)));
    const MsigObjective objective(bins, kernel);
    auto h = [&](const std::vector<uint32_t>& set) {
      std::vector<double> histogram(v, 0.0), g(v, 0.0);
      std::vector<int32_t> touched;
      for (uint32_t s : set) histogram[static_cast<size_t>(bins[s])] += 1.0;
      return MsigWeightedEntropy(histogram.data(), kernel, g, touched) /
             static_cast<double>(set.size());
    };
    const auto fast = FastGains(objective, p.responses, p.thresholds);
    const auto brute = BruteGains(p.responses, p.thresholds, h);
    for (size_t k = 0; k < fast.size(); ++k) EXPECT_NEAR(fast[k], brute[k], 1e-9) << k;
  }
}

TEST(Msig, PruningSkipsOnlyCandidatesThatCannotWin) {
  // prune_below is the best gain the trainer has so far: a pruned candidate (every gain -inf) must
  // have an exact best gain below it, and an unpruned one must get the exact gains, bit for bit.
  const int v = 80;
  const auto kernel = MetricSpaceKernel::FromEuclideanPoints(CirclePoints(v), 2, 0.15);
  int pruned = 0, kept = 0;
  for (uint64_t trial = 0; trial < 60; ++trial) {
    core::Rng rng = core::Rng::ForItem(19, core::RngStream::kTest, trial);
    const int n = 20 + static_cast<int>(trial % 5) * 30;
    const Problem p = RandomProblem(200 + trial, n);
    // Clustered targets: points near a few centres, as in a deep node.
    std::vector<int32_t> bins;
    const int centre = static_cast<int>(rng.UniformInt(v));
    for (int i = 0; i < n; ++i)
      bins.push_back(static_cast<int32_t>((centre + static_cast<int>(rng.UniformInt(12))) % v));
    const MsigObjective objective(bins, kernel);
    const auto exact = FastGains(objective, p.responses, p.thresholds);
    const double best = *std::max_element(exact.begin(), exact.end());
    const auto samples = Iota(p.responses.size());
    for (const double floor :
         {best - 1e-6, best + 1e-3, best + 0.05, rng.Uniform(0.0, 1.0), 10.0}) {
      std::vector<double> bins_scratch, gains(p.thresholds.size());
      std::vector<int64_t> counts;
      internal::EvaluateThresholds(objective, samples, p.responses, p.thresholds, 0, 1,
                                   bins_scratch, counts, gains, nullptr, 0, floor);
      const bool all_pruned = std::all_of(gains.begin(), gains.end(), [](double g) {
        return g == -std::numeric_limits<double>::infinity();
      });
      if (all_pruned && best > -std::numeric_limits<double>::infinity()) {
        ++pruned;
        EXPECT_LT(best, floor) << trial;
      } else {
        ++kept;
        for (size_t k = 0; k < gains.size(); ++k)
          EXPECT_EQ(gains[k], exact[k]) << trial << " " << k;
      }
    }
  }
  // The bounds must prune something (10 is above any gain), and never a best - 1e-6 floor.
  EXPECT_GE(pruned, 60);
  EXPECT_GE(kept, 60);
}

TEST(Msig, RejectsBinsOutsideTheDiscretisation) {
  const auto kernel = MetricSpaceKernel::FromEuclideanPoints(CirclePoints(10), 2, 0.3);
  const std::vector<int32_t> bins = {0, 3, 10};
  EXPECT_THROW(MsigObjective(bins, kernel), core::Error);
}

TEST(HoughObjective, ModesAreClassEntropyOffsetEntropyAndTheirSum) {
  const std::vector<int32_t> labels = {0, 1, 1, 2, 1, 0, 2, 2};
  core::Rng rng = core::Rng::ForItem(16, core::RngStream::kTest, 0);
  std::vector<float> offsets;
  for (int i = 0; i < 16; ++i) offsets.push_back(static_cast<float>(rng.Normal()));
  HoughObjective::Options options;
  options.mix = HoughObjective::Mix::kWeightedSum;
  options.regression_weight = 0.5;
  const HoughObjective hough(labels, 3, offsets, 2, options);
  const ShannonObjective shannon(labels, 3);
  // The regression part sees only foreground (class != 0) samples.
  std::vector<float> fg;
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] != 0) fg.insert(fg.end(), {offsets[2 * i], offsets[2 * i + 1]});
  const GaussianEntropyObjective gaussian(fg, 2, options.gaussian);
  std::vector<double> hs(static_cast<size_t>(hough.stat_size()), 0.0);
  std::vector<double> ss(3, 0.0), gs(static_cast<size_t>(gaussian.stat_size()), 0.0);
  for (uint32_t s = 0; s < 8; ++s) {
    hough.Add(s, hs.data());
    shannon.Add(s, ss.data());
  }
  for (uint32_t s = 0; s < fg.size() / 2; ++s) gaussian.Add(s, gs.data());
  const double u1 = shannon.WeightedImpurity(ss.data(), 0);
  const double u2 = gaussian.WeightedImpurity(gs.data(), 0);
  EXPECT_NEAR(hough.WeightedImpurity(hs.data(), 0), u1, 1e-12);
  EXPECT_NEAR(hough.WeightedImpurity(hs.data(), 1), u2, 1e-12);
  EXPECT_NEAR(hough.WeightedImpurity(hs.data(), 2), u1 + 0.5 * u2, 1e-12);
  core::Rng mode_rng = core::Rng::ForItem(17, core::RngStream::kTest, 0);
  EXPECT_EQ(hough.DrawMode(mode_rng, hs.data()), 2);
  options.mix = HoughObjective::Mix::kRandom;
  const HoughObjective random(labels, 3, offsets, 2, options);
  int regression = 0;
  for (int i = 0; i < 1000; ++i) regression += random.DrawMode(mode_rng, hs.data());
  EXPECT_GT(regression, 400);
  EXPECT_LT(regression, 600);
  // A node with (nearly) one class optimises offsets; one without foreground, classes.
  std::vector<double> pure(hs.size(), 0.0), background(hs.size(), 0.0);
  for (uint32_t s : {1u, 2u, 4u}) random.Add(s, pure.data());
  for (uint32_t s : {0u, 5u}) random.Add(s, background.data());
  EXPECT_EQ(random.DrawMode(mode_rng, pure.data()), 1);
  EXPECT_EQ(random.DrawMode(mode_rng, background.data()), 0);
}

TEST(EvaluateThresholds, RejectsSidesSmallerThanMinSamplesLeaf) {
  const Problem p = RandomProblem(20);
  const std::vector<int32_t> labels = {0, 1, 0, 1, 0, 1, 0, 1, 0, 1};
  const ShannonObjective objective(labels, 2);
  const auto gains = FastGains(objective, p.responses, p.thresholds, 0, 3);
  // Thresholds are the 2nd..10th smallest responses: k + 1 samples go left of threshold k.
  for (size_t k = 0; k < gains.size(); ++k) {
    const size_t left = k + 1;
    EXPECT_EQ(std::isfinite(gains[k]), left >= 3 && 10 - left >= 3) << k;
  }
}

}  // namespace
}  // namespace posebench::forest
