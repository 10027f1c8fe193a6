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
  const CorrectionForest forest =
      TrainCorrectionForest(pairs.estimates, pairs.ground_truth, options);
  ASSERT_EQ(forest.trees.size(), 8u);
  fitting::VmfPriorOptions vmf;
  vmf.clusters = 2;
  const internal::VmfCorrectionPrior prior(fitting::VmfPosePrior::Learn(pairs.ground_truth, vmf));
  for (size_t n = 0; n < pairs.estimates.size(); n += 5) {
    const CorrectionSkeleton& es = pairs.estimates[n];
    for (const double lambda : {0.0, 1.0}) {
      PoseCorrectionOptions o = options;
      o.lambda = lambda;
      const CorrectionResult r = CorrectSkeleton(forest, &prior, o, es);
      const double initial =
          MappingEnergy(forest, o, es, r.initial) + lambda * prior.Energy(r.initial, es);
      EXPECT_LE(r.energy, initial + 1e-9) << n;
      EXPECT_NEAR(
          r.energy,
          MappingEnergy(forest, o, es, r.corrected) + lambda * prior.Energy(r.corrected, es), 1e-12)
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
    const auto evaluator = prior->MakeEvaluator(es);
    for (int step = 0; step < 40; ++step) {
      evaluator->Reset(c);
      const int joint = step % 20;
      const Eigen::Vector3d p =
          c.row(joint).transpose() +
          0.05 * Eigen::Vector3d(rng.Uniform() - 0.5, rng.Uniform() - 0.5, rng.Uniform() - 0.5);
      const double incremental = evaluator->EnergyWithJoint(joint, p);
      c.row(joint) = p.transpose();
      EXPECT_NEAR(incremental, prior->Energy(c, es), 1e-9 * (1.0 + std::abs(incremental))) << step;
    }
  }
}

// With one tree, E_m is a single Gaussian around the tree's vote: the minimiser is the vote.
TEST(PoseCorrection, OneTreeRegressionLandsOnItsVote) {
  const internal::CorrectionTrainingPairs pairs = TrainingPairs();
  PoseCorrectionOptions o = SmallOptions();
  o.num_trees = 1;
  o.lambda = 0.0;
  const CorrectionForest forest = TrainCorrectionForest(pairs.estimates, pairs.ground_truth, o);
  const CorrectionResult r = CorrectSkeleton(forest, nullptr, o, pairs.estimates[3]);
  EXPECT_LT((r.corrected - r.initial).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_TRUE(r.converged);
}

}  // namespace
}  // namespace posebench::methods
