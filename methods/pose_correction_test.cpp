#include "methods/pose_correction.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/rng.h"
#include "methods/internal/correction_pairs.h"
#include "methods/internal/correction_priors.h"
#include "methods/internal/correction_test_data.h"

namespace posebench::methods {
namespace {

using internal::CorrectionTestData;

internal::CorrectionTrainingPairs TrainingPairs() {
  const CorrectionTestData& data = CorrectionTestData::Get();
  return internal::ReadCorrectionTrainingPairs(data.train(), data.train_estimates());
}

PoseCorrectionOptions SmallOptions() {
  PoseCorrectionOptions o;
  o.num_trees = 8;
  o.max_depth = 5;
  o.min_samples_leaf = 2;
  o.candidate_features = 10;
  o.candidate_thresholds = 4;
  return o;
}

TEST(PoseCorrection, OptionsRoundTripThroughJsonAndNameBadKeys) {
  PoseCorrectionOptions o;
  o.num_trees = 7;
  o.lambda = 0.5;
  o.clusters = 3;
  const PoseCorrectionParamSet vmf{.lambda = true, .clusters = true};
  const core::Json json = PoseCorrectionOptionsToJson(o, vmf);
  EXPECT_EQ(PoseCorrectionOptionsToJson(PoseCorrectionOptionsFromJson(json, vmf, "p"), vmf), json);
  const PoseCorrectionParamSet rfr{.lambda = false, .clusters = false};
  EXPECT_FALSE(PoseCorrectionOptionsToJson(o, rfr).contains("lambda"));
  EXPECT_EQ(PoseCorrectionOptionsFromJson(core::Json::object(), rfr, "p").lambda, 0.0);
  EXPECT_THROW(PoseCorrectionOptionsFromJson({{"clusters", 2}}, rfr, "p"), core::Error);
  EXPECT_THROW(PoseCorrectionOptionsFromJson({{"sigma_m", -1.0}}, vmf, "p"), core::Error);
}

// The descent starts at C^0 = E + mean vote and never raises the energy; its tracked energy is the
// energy recomputed from scratch.
TEST(PoseCorrection, DescentLowersTheEnergyFromTheForestMean) {
  const internal::CorrectionTrainingPairs pairs = TrainingPairs();
  ASSERT_EQ(pairs.estimates.size(), 24u);
  const PoseCorrectionOptions options = SmallOptions();
  const CorrectionScale scale = CorrectionScale::Learn(pairs.ground_truth);
  const CorrectionForest forest =
      TrainCorrectionForest(pairs.estimates, pairs.ground_truth, scale, options);
  ASSERT_EQ(forest.trees.size(), 8u);
  fitting::VmfPriorOptions vmf;
  vmf.clusters = 2;
  const internal::VmfCorrectionPrior prior(fitting::VmfPosePrior::Learn(pairs.ground_truth, vmf));
  for (size_t n = 0; n < pairs.estimates.size(); n += 5) {
    const CorrectionSkeleton& es = pairs.estimates[n];
    for (const double lambda : {0.0, 1.0}) {
      PoseCorrectionOptions o = options;
      o.lambda = lambda;
      const CorrectionResult r = CorrectSkeleton(forest, scale, &prior, o, es);
      const double s = scale.Of(es);
      const double initial =
          MappingEnergy(forest, scale, o, es, r.initial) + lambda * prior.Energy(r.initial, s);
      EXPECT_LE(r.energy, initial + 1e-9) << n;
      EXPECT_NEAR(
          r.energy,
          MappingEnergy(forest, scale, o, es, r.corrected) + lambda * prior.Energy(r.corrected, s),
          1e-12)
          << n;
      EXPECT_GE(r.outer_iterations, 1);
      EXPECT_TRUE(r.corrected.allFinite());
    }
  }
}

// The evaluators' incremental energies equal the priors' own energies of the moved skeleton.
TEST(PoseCorrection, IncrementalPriorEnergiesMatchThePriors) {
  const internal::CorrectionTrainingPairs pairs = TrainingPairs();
  fitting::VmfPriorOptions vmf;
  vmf.clusters = 3;
  const internal::VmfCorrectionPrior vmf_prior(
      fitting::VmfPosePrior::Learn(pairs.ground_truth, vmf));
  const internal::GaussianCorrectionPrior gauss_prior(
      fitting::GaussianPairwisePrior::Learn(pairs.ground_truth));
  core::Rng rng = core::Rng::ForItem(1, core::RngStream::kTest, 0);
  for (const CorrectionPrior* prior : {static_cast<const CorrectionPrior*>(&vmf_prior),
                                       static_cast<const CorrectionPrior*>(&gauss_prior)}) {
    const CorrectionSkeleton& es = pairs.estimates[2];
    CorrectionSkeleton c = pairs.ground_truth[2];
    const double scale_m = fitting::SkeletonScale(es);
    const auto evaluator = prior->MakeEvaluator(scale_m);
    for (int step = 0; step < 40; ++step) {
      evaluator->Reset(c);
      const int joint = step % 20;
      const Eigen::Vector3d p =
          c.row(joint).transpose() +
          0.05 * Eigen::Vector3d(rng.Uniform() - 0.5, rng.Uniform() - 0.5, rng.Uniform() - 0.5);
      const double incremental = evaluator->EnergyWithJoint(joint, p);
      c.row(joint) = p.transpose();
      EXPECT_NEAR(incremental, prior->Energy(c, scale_m), 1e-9 * (1.0 + std::abs(incremental)))
          << step;
    }
  }
}

// With one tree, E_m is a single Gaussian around the tree's vote: the minimiser is the vote.
TEST(PoseCorrection, OneTreeRegressionLandsOnItsVote) {
  const internal::CorrectionTrainingPairs pairs = TrainingPairs();
  PoseCorrectionOptions o = SmallOptions();
  o.num_trees = 1;
  o.lambda = 0.0;
  const CorrectionScale scale = CorrectionScale::Learn(pairs.ground_truth);
  const CorrectionForest forest =
      TrainCorrectionForest(pairs.estimates, pairs.ground_truth, scale, o);
  const CorrectionResult r = CorrectSkeleton(forest, scale, nullptr, o, pairs.estimates[3]);
  EXPECT_LT((r.corrected - r.initial).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_TRUE(r.converged);
}

// The scale range is that of the training GS, and an ES far larger than any individual has the
// bias of the largest: scaling a skeleton about the origin keeps h(E), so the forest gives it the
// same normalised votes, multiplied by max_m instead of its own s(E).
TEST(PoseCorrection, OffScaleEstimatesGetTheLargestIndividualsBias) {
  const internal::CorrectionTrainingPairs pairs = TrainingPairs();
  const CorrectionScale scale = CorrectionScale::Learn(pairs.ground_truth);
  ASSERT_GT(scale.min_m, 0.0);
  ASSERT_GE(scale.max_m, scale.min_m);
  for (const CorrectionSkeleton& g : pairs.ground_truth) {
    EXPECT_GE(fitting::SkeletonScale(g), scale.min_m);
    EXPECT_LE(fitting::SkeletonScale(g), scale.max_m);
  }
  PoseCorrectionOptions o = SmallOptions();
  o.lambda = 0.0;
  const CorrectionForest forest =
      TrainCorrectionForest(pairs.estimates, pairs.ground_truth, scale, o);
  const CorrectionSkeleton& es = pairs.ground_truth[5];  // A scale inside the range.
  const CorrectionSkeleton huge = 128.0 * es;            // A power of two keeps h(E) bit-exact.
  const CorrectionResult normal = CorrectSkeleton(forest, scale, nullptr, o, es);
  const CorrectionResult large = CorrectSkeleton(forest, scale, nullptr, o, huge);
  EXPECT_DOUBLE_EQ(scale.Of(huge), scale.max_m);
  const double ratio = scale.max_m / scale.Of(es);
  EXPECT_LT(((large.initial - huge) - ratio * (normal.initial - es)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_THROW(CorrectionScale::Learn({}), core::Error);
}

}  // namespace
}  // namespace posebench::methods
