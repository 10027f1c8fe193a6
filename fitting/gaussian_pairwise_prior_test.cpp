#include "fitting/gaussian_pairwise_prior.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/rng.h"
#include "fitting/internal/test_skeletons.h"

namespace posebench::fitting {
namespace {

using internal::BadInputMessage;
using ::testing::HasSubstr;

std::vector<JointPositions> TrainingSkeletons(int n, uint64_t seed) {
  return internal::RandomTestSkeletons(n, seed, 0.3, 0);
}

TEST(GaussianPairwisePrior, MeansAreTheScaleNormalisedOffsets) {
  // Identical skeletons: each mean is the bone offset over the total bone length, the covariance
  // exactly the ridge.
  const JointPositions s =
      internal::SkeletonFromOffsets(internal::TestBoneOffsets(true), Eigen::Vector3d(0, 0, 3));
  const std::vector<JointPositions> skeletons(5, s);
  const GaussianPairwisePrior prior = GaussianPairwisePrior::Learn(skeletons, {.ridge = 1e-4});
  const double scale = SkeletonScale(s);
  for (int b = 0; b < kNumBones; ++b) {
    const int j = BoneChild(b);
    const Eigen::Vector3d offset = (s.row(j) - s.row(bodymodels::JointParent(j))).transpose();
    EXPECT_NEAR((prior.mean(b) - offset / scale).norm(), 0.0, 1e-15) << b;
    EXPECT_NEAR((prior.covariance(b) - 1e-4 * Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  }
  // At the mean only the normaliser remains: 19 × ½ log det(2π 1e-4 I).
  EXPECT_NEAR(prior.Energy(s), 19 * 1.5 * std::log(2.0 * std::numbers::pi * 1e-4), 1e-9);
}

TEST(GaussianPairwisePrior, EnergyIgnoresTheIndividualsSizeAndPosition) {
  const GaussianPairwisePrior prior = GaussianPairwisePrior::Learn(TrainingSkeletons(200, 41));
  core::Rng rng(42);
  const JointPositions s = internal::RandomTestSkeleton(false, 0.3, 1.0, rng);
  JointPositions bigger = 1.3 * s;
  bigger.rowwise() += Eigen::RowVector3d(1.0, 0.0, 2.0);
  EXPECT_NEAR(prior.Energy(bigger), prior.Energy(s), 1e-9 * std::abs(prior.Energy(s)));
  EXPECT_EQ(prior.Energy(s), prior.Energy(s, SkeletonScale(s)));
}

TEST(GaussianPairwisePrior, TrainingLikeSkeletonsHaveLowerEnergyThanOnesWithAFlippedBone) {
  const GaussianPairwisePrior prior = GaussianPairwisePrior::Learn(TrainingSkeletons(200, 43));
  core::Rng rng(44);
  for (int t = 0; t < 10; ++t) {
    const JointPositions s = internal::RandomTestSkeleton(false, 0.3, 1.0, rng);
    JointPositions flipped = s;
    const int knee = bodymodels::Index(bodymodels::Joint::kKneeRight);
    for (const auto joint : {bodymodels::Joint::kAnkleRight, bodymodels::Joint::kFootRight}) {
      const int j = bodymodels::Index(joint);
      flipped.row(j) = 2.0 * s.row(knee) - s.row(j);
    }
    EXPECT_LT(prior.Energy(s) + 10.0, prior.Energy(flipped)) << t;
  }
}

TEST(GaussianPairwisePrior, JsonRoundTripGivesIdenticalEnergies) {
  const GaussianPairwisePrior prior = GaussianPairwisePrior::Learn(TrainingSkeletons(50, 45));
  const core::Json json = prior.ToJson();
  const GaussianPairwisePrior loaded =
      GaussianPairwisePrior::FromJson(core::Json::parse(json.dump()), "gdpm.json");
  EXPECT_EQ(loaded.ToJson(), json);
  core::Rng rng(46);
  for (int t = 0; t < 5; ++t) {
    const JointPositions s = internal::RandomTestSkeleton(t % 2 == 0, 0.8, 1.0, rng);
    EXPECT_EQ(loaded.Energy(s), prior.Energy(s));
  }
}

TEST(GaussianPairwisePrior, RejectsBadInput) {
  std::vector<JointPositions> skeletons = TrainingSkeletons(5, 47);
  EXPECT_THAT(BadInputMessage([] { GaussianPairwisePrior::Learn({}); }),
              HasSubstr("no ground-truth"));
  EXPECT_THAT(BadInputMessage([&] { GaussianPairwisePrior::Learn(skeletons, {.ridge = 0.0}); }),
              HasSubstr("ridge"));
  std::vector<JointPositions> collapsed = skeletons;
  collapsed[1].setZero();
  EXPECT_THAT(BadInputMessage([&] { GaussianPairwisePrior::Learn(collapsed); }),
              HasSubstr("ground_truth[1]: has zero scale"));
  skeletons[3](0, 0) = std::nan("");
  EXPECT_THAT(BadInputMessage([&] { GaussianPairwisePrior::Learn(skeletons); }),
              HasSubstr("ground_truth[3]"));

  const core::Json good = GaussianPairwisePrior::Learn(TrainingSkeletons(5, 48)).ToJson();
  const auto message = [](const core::Json& json) {
    return BadInputMessage([&] { GaussianPairwisePrior::FromJson(json, "gdpm.json"); });
  };
  core::Json j = good;
  j["version"] = 2;
  EXPECT_THAT(message(j), HasSubstr("gdpm.json: version"));
  j = good;
  j["covariances"][4][0][1] = 0.5;
  EXPECT_THAT(message(j), HasSubstr("gdpm.json: covariances[4]: is not symmetric"));
  j = good;
  j["covariances"][4][2][2] = -1.0;
  EXPECT_THAT(message(j), HasSubstr("gdpm.json: covariances[4]: is not positive definite"));
  j = good;
  j["means"][0] = {0.0, "x", 0.0};
  EXPECT_THAT(message(j), HasSubstr("gdpm.json: means[0][1]: must be a number"));
}

}  // namespace
}  // namespace posebench::fitting
