#include "methods/skeleton_simulator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "methods/internal/correction_test_data.h"
#include "metrics/prediction_files.h"
#include "scenes/skeleton_pairs.h"

namespace posebench::methods {
namespace {

using ::testing::HasSubstr;

TEST(SkeletonSimulator, PredictsTheStoredEstimatesOfEveryFrame) {
  const internal::CorrectionTestData& data = internal::CorrectionTestData::Get();
  const auto predicted = metrics::ReadJointPredictions(data.test_estimates(), 20);
  const scenes::SkeletonPairsDataset pairs = scenes::SkeletonPairsDataset::Open(data.test());
  ASSERT_EQ(static_cast<int64_t>(predicted.size()), pairs.frames());
  for (int64_t f = 0; f < pairs.frames(); ++f) {
    const scenes::SkeletonPair pair = pairs.Read(f);
    for (int j = 0; j < 20; ++j)
      EXPECT_EQ(predicted.at(f).joints.row(j).transpose(),
                pair.estimate_camera_m[static_cast<size_t>(j)])
          << f << " " << j;
  }
  // The task skeleton_correction writes the same file.
  const Method& simulator = FindMethod("skeleton_simulator");
  simulator.Predict(data.dir() / "simulator.model", data.test(), data.dir() / "sim_sc.jsonl",
                    "skeleton_correction", {});
  EXPECT_EQ(core::ReadFileToString(data.dir() / "sim_sc.jsonl"),
            core::ReadFileToString(data.test_estimates()));
}

TEST(SkeletonSimulator, RefusesOtherModelsAndNonPairDatasets) {
  const internal::CorrectionTestData& data = internal::CorrectionTestData::Get();
  const Method& simulator = FindMethod("skeleton_simulator");
  core::WriteJsonFile(data.dir() / "other.model",
                      {{"format", "posebench.identity"}, {"version", 1}});
  try {
    simulator.Predict(data.dir() / "other.model", data.test(), data.dir() / "x.jsonl",
                      "human_joints", {});
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_THAT(e.what(), HasSubstr("other.model: not a skeleton_simulator model"));
  }
  // A folder of another kind: its manifest says so.
  const std::filesystem::path fake = data.dir() / "fake_depth";
  std::filesystem::create_directories(fake);
  std::string manifest = core::ReadFileToString(data.test() / "manifest.json");
  const size_t kind = manifest.find("\"skeleton_pairs\"");
  ASSERT_NE(kind, std::string::npos);
  manifest.replace(kind, 16, "\"human_depth\"");
  core::WriteFileAtomically(fake / "manifest.json", manifest);
  try {
    simulator.Train(fake, core::Json::object(), data.dir() / "y.model", {});
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_THAT(e.what(), HasSubstr("reads skeleton_pairs datasets, not human_depth"));
  }
}

}  // namespace
}  // namespace posebench::methods
