#include "methods/pose_correction.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/json_params.h"
#include "forest/leaves.h"
#include "forest/objectives.h"
#include "forest/train.h"

namespace posebench::methods {
namespace {

constexpr int kJoints = bodymodels::kNumJoints;
// Golden-section ratio 1 / phi.
constexpr double kInversePhi = 0.6180339887498949;

// The one list of keys, defaults and ranges, for either source (core::ConfigNode or
// core::JsonParams).
template <typename Params>
PoseCorrectionOptions ReadOptions(const Params& node, PoseCorrectionParamSet set) {
  PoseCorrectionOptions o;
  o.num_trees = node.template GetInRange<int>("num_trees", o.num_trees, 1, 1000);
  o.max_depth = node.template GetInRange<int>("max_depth", o.max_depth, 1, 30);
  o.min_samples_leaf =
      node.template GetInRange<int>("min_samples_leaf", o.min_samples_leaf, 1, 1 << 20);
  o.candidate_features = node.template GetInRange<int>("candidate_features", o.candidate_features,
                                                       1, kCorrectionFeatureDims);
  o.candidate_thresholds =
      node.template GetInRange<int>("candidate_thresholds", o.candidate_thresholds, 1, 10000);
  o.bootstrap = node.template Get<bool>("bootstrap", o.bootstrap);
  o.seed = node.template Get<uint64_t>("seed", o.seed);
  o.sigma_m = node.template GetInRange<double>("sigma_m", o.sigma_m, 1e-5, 10.0);
  if (set.lambda) o.lambda = node.template GetInRange<double>("lambda", o.lambda, 0.0, 1e6);
  o.xi = node.template GetInRange<double>("xi", o.xi, 0.0, 1e6);
  o.max_outer_iterations =
      node.template GetInRange<int>("max_outer_iterations", o.max_outer_iterations, 1, 1000);
  o.grid_points = node.template GetInRange<int>("grid_points", o.grid_points, 2, 1000);
  o.refine_iterations =
      node.template GetInRange<int>("refine_iterations", o.refine_iterations, 0, 100);
  o.search_margin_sigmas =
      node.template GetInRange<double>("search_margin_sigmas", o.search_margin_sigmas, 0.0, 100.0);
  if (set.clusters) o.clusters = node.template GetInRange<int>("clusters", o.clusters, 1, 10000);
  if (!set.lambda) o.lambda = 0.0;
  return o;
}

// The votes of one ES in metres, v[t * 60 + i] = s(E) f_t(h(E))_i, and their mean.
struct Votes {
  int trees = 0;
  std::vector<double> v;
  std::array<double, kCorrectionTargetDims> mean{};
};

Votes ForestVotes(const CorrectionForest& forest, const CorrectionScale& scales,
                  const CorrectionSkeleton& estimate) {
  std::array<float, kCorrectionFeatureDims> h{};
  CorrectionFeature(estimate, h);
  const forest::AxisAlignedFeature feature(h, 1, kCorrectionFeatureDims);
  const double scale = scales.Of(estimate);
  Votes votes;
  votes.trees = static_cast<int>(forest.trees.size());
  votes.v.resize(static_cast<size_t>(votes.trees) * kCorrectionTargetDims);
  for (int t = 0; t < votes.trees; ++t) {
    const float* leaf = forest.LeafOf(t, feature, 0);
    for (int i = 0; i < kCorrectionTargetDims; ++i) {
      const double vote = scale * static_cast<double>(leaf[i]);
      votes.v[static_cast<size_t>(t) * kCorrectionTargetDims + static_cast<size_t>(i)] = vote;
      votes.mean[static_cast<size_t>(i)] += vote;
    }
  }
  for (double& m : votes.mean) m /= std::max(votes.trees, 1);
  return votes;
}

// E_m of Eq. 5-6 from the per-tree squared residual norms q_t = ||C - E - s f_t||^2, as a
// log-sum-exp: sigma = 0.01 m makes exp(-q_t / sigma^2) underflow for residuals of centimetres.
// Terms below exp(-40) are skipped: the sum is >= 1 (the lowest term is exp(0)), so adding one
// of them cannot change it in double precision, and most trees are that far at sigma = 0.01 m.
// `lowest` is the smallest of `squares`.
double MappingEnergyOfSquares(std::span<const double> squares, double lowest, double inv_sigma2) {
  const double cutoff = lowest + 40.0 / inv_sigma2;
  double sum = 0.0;
  for (const double q : squares)
    if (q < cutoff) sum += std::exp((lowest - q) * inv_sigma2);
  return lowest * inv_sigma2 - std::log(sum / static_cast<double>(squares.size()));
}

// The smallest square (+inf for none), in four running minima so that the loop is not one chain
// of dependent comparisons. The minimum of a set is one value whatever the order: squares are
// never -0 (r * r is +0 or more), and a NaN is passed over by std::min as by the single chain.
double LowestSquare(std::span<const double> squares) {
  std::array<double, 4> lowest;
  lowest.fill(std::numeric_limits<double>::infinity());
  size_t t = 0;
  for (; t + 4 <= squares.size(); t += 4)
    for (size_t l = 0; l < 4; ++l) lowest[l] = std::min(lowest[l], squares[t + l]);
  for (; t < squares.size(); ++t) lowest[0] = std::min(lowest[0], squares[t]);
  return std::min(std::min(lowest[0], lowest[1]), std::min(lowest[2], lowest[3]));
}

double MappingEnergyOfSquares(std::span<const double> squares, double inv_sigma2) {
  return MappingEnergyOfSquares(squares, LowestSquare(squares), inv_sigma2);
}

}  // namespace

PoseCorrectionOptions PoseCorrectionOptionsFromConfig(const core::ConfigNode& node,
                                                      PoseCorrectionParamSet set) {
  return ReadOptions(node, set);
}

PoseCorrectionOptions PoseCorrectionOptionsFromJson(const core::Json& params,
                                                    PoseCorrectionParamSet set,
                                                    std::string_view source_name) {
  const core::JsonParams reader(params, source_name);
  PoseCorrectionOptions options = ReadOptions(reader, set);
  reader.RejectUnknownKeys();
  return options;
}

core::Json PoseCorrectionOptionsToJson(const PoseCorrectionOptions& o, PoseCorrectionParamSet set) {
  core::Json json = {{"num_trees", o.num_trees},
                     {"max_depth", o.max_depth},
                     {"min_samples_leaf", o.min_samples_leaf},
                     {"candidate_features", o.candidate_features},
                     {"candidate_thresholds", o.candidate_thresholds},
                     {"bootstrap", o.bootstrap},
                     {"seed", o.seed},
                     {"sigma_m", o.sigma_m},
                     {"xi", o.xi},
                     {"max_outer_iterations", o.max_outer_iterations},
                     {"grid_points", o.grid_points},
                     {"refine_iterations", o.refine_iterations},
                     {"search_margin_sigmas", o.search_margin_sigmas}};
  if (set.lambda) json["lambda"] = o.lambda;
  if (set.clusters) json["clusters"] = o.clusters;
  return json;
}

void CorrectionFeature(const CorrectionSkeleton& skeleton, std::span<float> out) {
  const fitting::BoneDirections h = fitting::SkeletonFeature(skeleton);
  for (int b = 0; b < fitting::kNumBones; ++b)
    for (int a = 0; a < 3; ++a) out[static_cast<size_t>(3 * b + a)] = static_cast<float>(h(b, a));
}

double CorrectionScale::Of(const CorrectionSkeleton& estimate) const {
  return std::clamp(fitting::SkeletonScale(estimate), min_m, max_m);
}

CorrectionScale CorrectionScale::Learn(std::span<const CorrectionSkeleton> ground_truth) {
  CorrectionScale range{.min_m = std::numeric_limits<double>::infinity(), .max_m = 0.0};
  for (const CorrectionSkeleton& g : ground_truth) {
    const double s = fitting::SkeletonScale(g);
    if (!std::isfinite(s) || s <= 0.0) continue;
    range.min_m = std::min(range.min_m, s);
    range.max_m = std::max(range.max_m, s);
  }
  if (!(range.max_m > 0.0))
    throw core::Error::BadInput("pose correction",
                                "no training ground truth with a finite, positive scale");
  return range;
}

CorrectionForest TrainCorrectionForest(std::span<const CorrectionSkeleton> estimates,
                                       std::span<const CorrectionSkeleton> ground_truth,
                                       const CorrectionScale& scales,
                                       const PoseCorrectionOptions& options,
                                       forest::TrainSummary* summary) {
  const auto n = static_cast<int64_t>(estimates.size());
  if (n == 0 || ground_truth.size() != estimates.size())
    throw core::Error::BadInput("pose correction", "no training pairs with a finite estimate");
  std::vector<float> rows(static_cast<size_t>(n) * kCorrectionFeatureDims);
  std::vector<float> targets(static_cast<size_t>(n) * kCorrectionTargetDims);
  for (int64_t s = 0; s < n; ++s) {
    const CorrectionSkeleton& e = estimates[static_cast<size_t>(s)];
    CorrectionFeature(
        e, std::span<float>(rows).subspan(static_cast<size_t>(s) * kCorrectionFeatureDims,
                                          kCorrectionFeatureDims));
    // Eq. 4's bias, normalised by the individual's scale (the paper's footnote 1).
    const double scale = scales.Of(e);
    const CorrectionSkeleton delta = (ground_truth[static_cast<size_t>(s)] - e) / scale;
    for (int i = 0; i < kCorrectionTargetDims; ++i)
      targets[static_cast<size_t>(s) * kCorrectionTargetDims + static_cast<size_t>(i)] =
          static_cast<float>(delta(i / 3, i % 3));
  }
  const std::vector<float> columns = forest::ToColumnMajor(rows, n, kCorrectionFeatureDims);
  const forest::AxisAlignedFeature feature(columns, n, kCorrectionFeatureDims);
  const forest::VarianceObjective objective(targets, kCorrectionTargetDims);
  const forest::MeanVectorLeaf leaf(targets, kCorrectionTargetDims);
  forest::TrainOptions train;
  train.num_trees = options.num_trees;
  train.max_depth = options.max_depth;
  train.min_samples_leaf = options.min_samples_leaf;
  train.min_samples_split = 2 * options.min_samples_leaf;
  train.candidate_features = options.candidate_features;
  train.candidate_thresholds = options.candidate_thresholds;
  train.bootstrap = options.bootstrap;
  train.seed = options.seed;
  return forest::Train(feature, objective, leaf, n, train, summary);
}

double MappingEnergy(const CorrectionForest& forest, const CorrectionScale& scale,
                     const PoseCorrectionOptions& options, const CorrectionSkeleton& estimate,
                     const CorrectionSkeleton& corrected) {
  const Votes votes = ForestVotes(forest, scale, estimate);
  std::vector<double> squares(static_cast<size_t>(votes.trees), 0.0);
  for (int t = 0; t < votes.trees; ++t)
    for (int i = 0; i < kCorrectionTargetDims; ++i) {
      const double r =
          corrected(i / 3, i % 3) - estimate(i / 3, i % 3) -
          votes.v[static_cast<size_t>(t) * kCorrectionTargetDims + static_cast<size_t>(i)];
      squares[static_cast<size_t>(t)] += r * r;
    }
  return MappingEnergyOfSquares(squares, 1.0 / (options.sigma_m * options.sigma_m));
}

CorrectionResult CorrectSkeleton(const CorrectionForest& forest, const CorrectionScale& scale,
                                 const CorrectionPrior* prior, const PoseCorrectionOptions& options,
                                 const CorrectionSkeleton& estimate) {
  const bool use_prior = options.lambda != 0.0;
  if (use_prior && prior == nullptr)
    throw core::Error::Internal("CorrectSkeleton: lambda > 0 without a prior");
  const Votes votes = ForestVotes(forest, scale, estimate);
  const double scale_m = scale.Of(estimate);
  const int trees = votes.trees;
  const double inv_sigma2 = 1.0 / (options.sigma_m * options.sigma_m);
  CorrectionResult result;
  for (int i = 0; i < kCorrectionTargetDims; ++i)
    result.initial(i / 3, i % 3) = estimate(i / 3, i % 3) + votes.mean[static_cast<size_t>(i)];
  CorrectionSkeleton c = result.initial;
  std::unique_ptr<CorrectionPrior::Evaluator> evaluator;
  if (use_prior) {
    evaluator = prior->MakeEvaluator(scale_m);
    evaluator->Reset(c);
  }

  // Per tree t the squared residual norm q_t, computed exactly at the start of every outer
  // iteration; moving coordinate i changes only dimension i of each tree's residual (Eq. 5), so
  // the search on i needs q_t without dimension i ("rest") and one square per candidate.
  std::vector<double> total(static_cast<size_t>(trees));
  std::vector<double> rest(static_cast<size_t>(trees));
  std::vector<double> squares(static_cast<size_t>(trees));
  // The votes coordinate-major, so that a 1-D search reads its T votes contiguously.
  std::vector<double> votes_of(static_cast<size_t>(trees) * kCorrectionTargetDims);
  for (int t = 0; t < trees; ++t)
    for (int i = 0; i < kCorrectionTargetDims; ++i)
      votes_of[static_cast<size_t>(i) * static_cast<size_t>(trees) + static_cast<size_t>(t)] =
          votes.v[static_cast<size_t>(t) * kCorrectionTargetDims + static_cast<size_t>(i)];
  auto residual = [&](int t, int i, double x) {
    return x - estimate(i / 3, i % 3) -
           votes.v[static_cast<size_t>(t) * kCorrectionTargetDims + static_cast<size_t>(i)];
  };
  auto recompute_totals = [&] {
    for (int t = 0; t < trees; ++t) {
      double sum = 0.0;
      for (int k = 0; k < kCorrectionTargetDims; ++k) {
        const double r = residual(t, k, c(k / 3, k % 3));
        sum += r * r;
      }
      total[static_cast<size_t>(t)] = sum;
    }
  };
  auto prepare = [&](int i) {
    for (int t = 0; t < trees; ++t) {
      const double r = residual(t, i, c(i / 3, i % 3));
      rest[static_cast<size_t>(t)] = total[static_cast<size_t>(t)] - r * r;
    }
  };
  // E(C) with coordinate i at x (Eq. 3).
  auto energy_at = [&](int i, double x) {
    // residual(t, i, x) = (x - E_i) - v_t,i, with x - E_i once per candidate.
    const double offset = x - estimate(i / 3, i % 3);
    const double* v = votes_of.data() + static_cast<size_t>(i) * static_cast<size_t>(trees);
    for (int t = 0; t < trees; ++t) {
      const double r = offset - v[t];
      squares[static_cast<size_t>(t)] = rest[static_cast<size_t>(t)] + r * r;
    }
    double e = MappingEnergyOfSquares(squares, LowestSquare(squares), inv_sigma2);
    if (use_prior) {
      Eigen::Vector3d p = c.row(i / 3).transpose();
      p(i % 3) = x;
      e += options.lambda * evaluator->EnergyWithJoint(i / 3, p);
    }
    return e;
  };

  recompute_totals();
  prepare(0);
  double energy = energy_at(0, c(0, 0));
  const double margin = options.search_margin_sigmas * options.sigma_m;
  for (int outer = 0; outer < options.max_outer_iterations; ++outer) {
    const double previous = energy;
    recompute_totals();
    for (int i = 0; i < kCorrectionTargetDims; ++i) {
      prepare(i);
      // The search space of coordinate i: the range of the trees' votes (§4.2, "Energy Function
      // Optimization"), widened by the margin.
      double lo = std::numeric_limits<double>::infinity();
      double hi = -lo;
      for (int t = 0; t < trees; ++t) {
        const double v =
            estimate(i / 3, i % 3) +
            votes.v[static_cast<size_t>(t) * kCorrectionTargetDims + static_cast<size_t>(i)];
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      lo -= margin;
      hi += margin;
      double best_x = c(i / 3, i % 3);
      double best_e = energy_at(i, best_x);
      const double step = (hi - lo) / (options.grid_points - 1);
      for (int g = 0; g < options.grid_points; ++g) {
        const double x = lo + step * g;
        const double e = energy_at(i, x);
        if (e < best_e) {
          best_e = e;
          best_x = x;
        }
      }
      // Golden-section refinement in the grid cells on either side of the best point.
      double a = std::max(lo, best_x - step);
      double b = std::min(hi, best_x + step);
      double x1 = b - kInversePhi * (b - a);
      double x2 = a + kInversePhi * (b - a);
      double e1 = energy_at(i, x1);
      double e2 = energy_at(i, x2);
      for (int r = 0; r < options.refine_iterations; ++r) {
        if (e1 < e2) {
          b = x2;
          x2 = x1;
          e2 = e1;
          x1 = b - kInversePhi * (b - a);
          e1 = energy_at(i, x1);
        } else {
          a = x1;
          x1 = x2;
          e1 = e2;
          x2 = a + kInversePhi * (b - a);
          e2 = energy_at(i, x2);
        }
      }
      if (e1 < best_e) {
        best_e = e1;
        best_x = x1;
      }
      if (e2 < best_e) {
        best_e = e2;
        best_x = x2;
      }
      if (best_x != c(i / 3, i % 3)) {
        c(i / 3, i % 3) = best_x;
        if (use_prior) evaluator->Reset(c);
      }
      for (int t = 0; t < trees; ++t) {
        const double r = residual(t, i, best_x);
        total[static_cast<size_t>(t)] = rest[static_cast<size_t>(t)] + r * r;
      }
      energy = best_e;
    }
    result.outer_iterations = outer + 1;
    if (std::abs(previous - energy) <= options.xi) {
      result.converged = true;
      break;
    }
  }
  result.corrected = c;
  result.energy = MappingEnergy(forest, scale, options, estimate, c) +
                  (use_prior ? options.lambda * prior->Energy(c, scale_m) : 0.0);
  return result;
}

}  // namespace posebench::methods
