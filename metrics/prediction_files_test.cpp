#include "metrics/prediction_files.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/temp_dir.h"

namespace posebench::metrics {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

std::string TwentyJoints(const std::string& row) {
  std::string joints = "[";
  for (int j = 0; j < 20; ++j) joints += (j ? "," : "") + row;
  return joints + "]";
}

TEST(JointPredictions, RoundTripWithMissingJointsAndProposals) {
  core::ScopedTempDir dir;
  std::map<int64_t, JointPredictionFrame> frames;
  for (int64_t f : {3, 0, 7}) {
    JointPredictionFrame entry;
    entry.joints = JointSet::Random(20, 3);
    entry.joints.row(5).setConstant(std::numeric_limits<double>::quiet_NaN());
    if (f == 7) entry.proposals.push_back({7, 2, Eigen::Vector3d(0.1, 0.2, 2.5), 0.75});
    frames.emplace(f, std::move(entry));
  }
  WriteJointPredictions(dir / "p.jsonl", frames);
  const auto read = ReadJointPredictions(dir / "p.jsonl");
  ASSERT_EQ(read.size(), 3u);
  for (const auto& [f, entry] : frames) {
    const JointSet& got = read.at(f).joints;
    for (int j = 0; j < 20; ++j) {
      if (j == 5) {
        EXPECT_TRUE(got.row(j).array().isNaN().all());
      } else {
        EXPECT_EQ(got.row(j), entry.joints.row(j))
            << "frame " << f << " joint " << j;  // Exact: JSON keeps 17 digits.
      }
    }
  }
  ASSERT_EQ(read.at(7).proposals.size(), 1u);
  EXPECT_EQ(read.at(7).proposals[0].joint, 2);
  EXPECT_DOUBLE_EQ(read.at(7).proposals[0].confidence, 0.75);
  // The file holds the contract's line format.
  const std::string text = core::ReadFileToString(dir / "p.jsonl");
  EXPECT_EQ(text.rfind("{\"frame\":0,\"joints\":[[", 0), 0u) << text.substr(0, 80);
}

TEST(JointPredictions, BadLinesAreRefusedNamingFileAndLine) {
  core::ScopedTempDir dir;
  const std::string good = "{\"frame\": 0, \"joints\": " + TwentyJoints("[0,0,1]") + "}\n";
  const struct {
    std::string text;
    std::string message;
  } cases[] = {
      {good + "not json\n", "p.jsonl:2"},
      {good + good, "frame 0 appears twice"},
      {"{\"frame\": 1, \"joints\": [[0,0,1]]}\n", "1 rows, expected 20"},
      {"{\"frame\": -1, \"joints\": []}\n", "non-negative integer"},
      {"{\"frame\": 1, \"joints\": " + TwentyJoints("[0,0]") + "}\n", "must be [x, y, z]"},
      {"{\"frame\": 1, \"joints\": " + TwentyJoints("[0,0,\"a\"]") + "}\n", "must hold numbers"},
      {"{\"frame\": 1, \"joint\": []}\n", "unknown key 'joint'"},
      {"{\"format\": \"posebench.joints\", \"version\": 2}\n", "unsupported format"},
      // Fuzz finding 20: a header whose format or version has the wrong type.
      {"{\"format\": [[0, 0, 2]]}\n", "unsupported format"},
      {"{\"format\": \"posebench.joints\", \"version\": \"1\"}\n", "unsupported format"},
  };
  for (const auto& c : cases) {
    core::WriteFileAtomically(dir / "p.jsonl", c.text);
    const std::string message = ErrorOf([&] { ReadJointPredictions(dir / "p.jsonl"); });
    EXPECT_THAT(message, HasSubstr(c.message)) << c.text;
    EXPECT_THAT(message, HasSubstr("p.jsonl:")) << c.text;
  }
  core::WriteFileAtomically(dir / "p.jsonl",
                            "{\"format\": \"posebench.joints\", \"version\": 1}\n" + good);
  EXPECT_EQ(ReadJointPredictions(dir / "p.jsonl").size(), 1u);
}

TEST(BopResults, RoundTripConvertsMillimetresToMetres) {
  core::ScopedTempDir dir;
  BopResult r;
  r.scene_id = 1;
  r.im_id = 42;
  r.obj_id = 5;
  r.score = 0.875;
  r.pose.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  r.pose.t_m = Eigen::Vector3d(0.1, -0.05, 0.9);
  r.time_s = 0.25;
  WriteBopResults(dir / "r.csv", {r, r});
  const std::string text = core::ReadFileToString(dir / "r.csv");
  EXPECT_THAT(text, HasSubstr(",100 -50 900,"));  // Millimetres in the file.
  const std::vector<BopResult> read = ReadBopResults(dir / "r.csv");
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].im_id, 42);
  EXPECT_TRUE(read[0].pose.R.isApprox(r.pose.R, 1e-15));
  EXPECT_TRUE(read[0].pose.t_m.isApprox(r.pose.t_m, 1e-15));
}

TEST(BopResults, BadRowsAreRefusedNamingTheColumn) {
  core::ScopedTempDir dir;
  const std::string header = "scene_id,im_id,obj_id,score,R,t,time\n";
  const std::string identity = "1 0 0 0 1 0 0 0 1";
  const struct {
    std::string text;
    std::string message;
  } cases[] = {
      {"", "empty results file"},
      {"scene,im\n", "expected the header"},
      {header + "1,2,3,0.5," + identity + ",0 0 1\n", "6 columns"},
      {header + "1,2,x,0.5," + identity + ",0 0 1,-1\n", "column obj_id"},
      {header + "1,2,3,0.5,1 0 0,0 0 1,-1\n", "column R has 3 numbers"},
      {header + "1,2,3,0.5,2 0 0 0 1 0 0 0 1,0 0 1,-1\n", "not a rotation"},
      {header + "1,2,3,nan," + identity + ",0 0 1,-1\n", "column score"},
  };
  for (const auto& c : cases) {
    core::WriteFileAtomically(dir / "r.csv", c.text);
    EXPECT_THAT(ErrorOf([&] { ReadBopResults(dir / "r.csv"); }), HasSubstr(c.message)) << c.text;
  }
}

}  // namespace
}  // namespace posebench::metrics
