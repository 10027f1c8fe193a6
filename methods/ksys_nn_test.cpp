#include "methods/ksys_nn.h"

#include <gtest/gtest.h>

#include "methods/internal/correction_pairs.h"
#include "methods/internal/correction_test_data.h"

namespace posebench::methods {
namespace {

TEST(KsysNn, MergeKeepsTheEstimatesRootAndBoneLengths) {
  const internal::CorrectionTestData& data = internal::CorrectionTestData::Get();
  const internal::CorrectionTrainingPairs pairs =
      internal::ReadCorrectionTrainingPairs(data.train(), data.train_estimates());
  const fitting::JointPositions& es = pairs.estimates[0];
  const fitting::JointPositions& gs = pairs.ground_truth[5];
  const fitting::JointPositions c = MergeBoneDirections(es, fitting::SkeletonFeature(gs));
  EXPECT_EQ(c.row(0), es.row(0));
  EXPECT_NEAR(fitting::SkeletonScale(c), fitting::SkeletonScale(es), 1e-12);
  EXPECT_GT(fitting::CosineSimilarity(fitting::SkeletonFeature(c), fitting::SkeletonFeature(gs)),
            1.0 - 1e-12);
  // Merging a skeleton's own directions gives it back.
  EXPECT_LT((MergeBoneDirections(gs, fitting::SkeletonFeature(gs)) - gs).cwiseAbs().maxCoeff(),
            1e-12);
}

TEST(KsysNn, NearestFeatureIsTheMostSimilarWithTiesToTheLowestIndex) {
  const internal::CorrectionTestData& data = internal::CorrectionTestData::Get();
  const internal::CorrectionTrainingPairs pairs =
      internal::ReadCorrectionTrainingPairs(data.train(), data.train_estimates());
  std::vector<fitting::BoneDirections> features;
  for (const auto& es : pairs.estimates) features.push_back(fitting::SkeletonFeature(es));
  for (size_t n = 0; n < features.size(); ++n)
    EXPECT_EQ(NearestSkeletonFeature(features, features[n]), n);
  features.push_back(features[4]);
  EXPECT_EQ(NearestSkeletonFeature(features, features[4]), 4u);
}

}  // namespace
}  // namespace posebench::methods
