#include "methods/stereo_orientation.h"

#include <cmath>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/rng.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"

namespace posebench::methods {
namespace {

using ::testing::HasSubstr;

std::string_view Name(double yaw_deg) {
  return kDirectionNames[static_cast<size_t>(DirectionFromYaw(yaw_deg))];
}

TEST(StereoOrientation, YawsMapToTheEightDirectionsIn45DegreeSectors) {
  EXPECT_EQ(Name(0.0), "front");
  EXPECT_EQ(Name(22.4), "front");
  EXPECT_EQ(Name(-22.4), "front");
  EXPECT_EQ(Name(22.6), "front-right");
  EXPECT_EQ(Name(45.0), "front-right");
  EXPECT_EQ(Name(90.0), "right");
  EXPECT_EQ(Name(135.0), "back-right");
  EXPECT_EQ(Name(180.0), "back");
  EXPECT_EQ(Name(-180.0), "back");
  EXPECT_EQ(Name(-135.0), "back-left");
  EXPECT_EQ(Name(-90.0), "left");
  EXPECT_EQ(Name(-45.0), "front-left");
  EXPECT_EQ(Name(370.0), "front");
  EXPECT_EQ(Name(-300.0), "front-right");
  for (int i = 0; i < kNumDirections; ++i)
    EXPECT_EQ(DirectionIndex(kDirectionNames[static_cast<size_t>(i)]), i);
  EXPECT_EQ(DirectionIndex("up"), -1);
}

// A T-pose-like skeleton in the canonical joint order, hip at `hip`.
std::vector<Eigen::Vector3d> Skeleton(const Eigen::Vector3d& hip, double scale) {
  const double p[20][3] = {
      {0, 0, 0},       {0, 0.2, 0},        {0, 0.45, 0},     {0, 0.65, 0.05},
      {0.2, 0.45, 0},  {0.45, 0.4, 0.1},   {0.7, 0.4, 0.2},  {0.8, 0.4, 0.2},
      {-0.2, 0.45, 0}, {-0.4, 0.2, 0},     {-0.45, 0, 0},    {-0.5, -0.1, 0},
      {0.1, 0, 0},     {0.12, -0.45, 0.1}, {0.12, -0.9, 0},  {0.12, -0.95, 0.1},
      {-0.1, 0, 0},    {-0.12, -0.45, 0},  {-0.12, -0.9, 0}, {-0.12, -0.95, 0.1}};
  std::vector<Eigen::Vector3d> joints;
  for (const auto& q : p) joints.push_back(hip + scale * Eigen::Vector3d(q[0], q[1], q[2]));
  return joints;
}

TEST(StereoOrientation, AngleFeatureIgnoresLimbLengthsButNotTheTurn) {
  core::Camera camera;  // World = camera frame; the body stands 3 m along +z.
  const Eigen::Vector3d hip(0.0, 0.0, 3.0);
  const auto a = JointAngleFeature(Skeleton(hip, 1.0), camera);
  const auto b = JointAngleFeature(Skeleton(hip, 1.3), camera);
  for (int i = 0; i < kAngleFeatureSize; ++i) EXPECT_NEAR(a[i], b[i], 1e-6);
  // Each bone is a unit vector.
  for (int bone = 0; bone < kNumBones; ++bone) {
    const double n = std::hypot(a[3 * bone], a[3 * bone + 1], a[3 * bone + 2]);
    EXPECT_NEAR(n, 1.0, 1e-6);
  }
  // The same skeleton turned by 90 degrees about the vertical through the hip differs.
  std::vector<Eigen::Vector3d> turned = Skeleton(hip, 1.0);
  for (Eigen::Vector3d& j : turned) {
    const Eigen::Vector3d d = j - hip;
    j = hip + Eigen::Vector3d(d.z(), d.y(), -d.x());
  }
  const auto c = JointAngleFeature(turned, camera);
  double diff = 0.0;
  for (int i = 0; i < kAngleFeatureSize; ++i) diff += std::abs(a[i] - c[i]);
  EXPECT_GT(diff, 1.0);
}

// Three well-separated blobs in the angle space, interleaved, with yaws around 0, 90 and -135.
struct Blobs {
  std::vector<float> features;
  std::vector<double> yaw_deg;
};
Blobs MakeBlobs(int per_blob) {
  Blobs b;
  core::Rng rng(7);
  const double yaws[3] = {0.0, 90.0, -135.0};
  for (int i = 0; i < 3 * per_blob; ++i) {
    const int blob = i % 3;
    for (int d = 0; d < kAngleFeatureSize; ++d)
      b.features.push_back(static_cast<float>((d % 3 == blob ? 1.0 : 0.0) + rng.Normal(0.0, 0.02)));
    // One member in ten of each blob faces elsewhere: the majority still names the blob.
    b.yaw_deg.push_back(i % 10 == 0 ? 180.0 : yaws[blob] + rng.Normal(0.0, 5.0));
  }
  return b;
}

TEST(StereoOrientation, KMeansRestartsFindTheBlobsAndNameTheirDirections) {
  const Blobs blobs = MakeBlobs(30);
  std::vector<int> labels;
  core::SetDefaultThreadCount(2);
  const OrientationClusters clusters =
      ClusterOrientations(blobs.features, blobs.yaw_deg, {3, 20, 100, 5}, &labels);
  ASSERT_EQ(labels.size(), 90u);
  // Numbered by first appearance: frame i is in blob i % 3.
  for (size_t i = 0; i < labels.size(); ++i) EXPECT_EQ(labels[i], static_cast<int>(i % 3)) << i;
  EXPECT_GT(clusters.modal_count, 10);
  EXPECT_EQ(clusters.restarts, 20);
  EXPECT_EQ(clusters.sizes, (std::vector<int64_t>{30, 30, 30}));
  EXPECT_EQ(clusters.direction, (std::vector<int>{DirectionIndex("front"), DirectionIndex("right"),
                                                  DirectionIndex("back-left")}));
  // Nearest centres give the k-means labels.
  for (size_t i = 0; i < labels.size(); ++i)
    EXPECT_EQ(NearestCluster(clusters, std::span<const float>(blobs.features)
                                           .subspan(i * kAngleFeatureSize, kAngleFeatureSize)),
              labels[i]);
  // The same for one thread, and through JSON.
  core::SetDefaultThreadCount(1);
  std::vector<int> again;
  const OrientationClusters one =
      ClusterOrientations(blobs.features, blobs.yaw_deg, {3, 20, 100, 5}, &again);
  EXPECT_EQ(again, labels);
  EXPECT_EQ(one.centres, clusters.centres);
  const OrientationClusters read =
      OrientationClustersFromJson(OrientationClustersToJson(clusters), "test");
  EXPECT_EQ(read.centres, clusters.centres);
  EXPECT_EQ(read.direction, clusters.direction);
  EXPECT_EQ(read.modal_count, clusters.modal_count);
}

TEST(StereoOrientation, RunsReachingOnePartitionUnderPermutedLabelsCountTogether) {
  // K = 2 of 3 blobs: three partitions (one blob alone) are possible, so the modal one is
  // reached by at least a third of the runs, whatever labels each run gave.
  const Blobs blobs = MakeBlobs(10);
  std::vector<int> labels;
  const OrientationClusters clusters =
      ClusterOrientations(blobs.features, blobs.yaw_deg, {2, 30, 100, 3}, &labels);
  EXPECT_GE(clusters.modal_count, 10);  // Three partitions are possible; the mode has >= 1/3.
  EXPECT_EQ(labels[0], 0);
  std::set<int> seen(labels.begin(), labels.end());
  EXPECT_EQ(seen.size(), 2u);
}

TEST(StereoOrientation, MoreClustersThanFramesIsRefusedNamingNumClusters) {
  const Blobs blobs = MakeBlobs(2);
  try {
    ClusterOrientations(blobs.features, blobs.yaw_deg, {7, 5, 100, 1});
    ADD_FAILURE() << "accepted 7 clusters of 6 frames";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_THAT(e.what(), HasSubstr("num_clusters"));
  }
}

TEST(StereoOrientation, PredictionFilesRoundTrip) {
  core::ScopedTempDir dir;
  std::map<int64_t, OrientationPrediction> frames;
  frames[0] = {2, DirectionIndex("front-left"), {0.1, 0.2, 0.7}};
  frames[3] = {0, DirectionIndex("back"), {0.5, 0.25, 0.25}};
  const Blobs blobs = MakeBlobs(4);
  const OrientationClusters clusters =
      ClusterOrientations(blobs.features, blobs.yaw_deg, {3, 5, 100, 5});
  WriteOrientationPredictions(dir / "o.jsonl", frames, &clusters);
  OrientationClusters header;
  const auto read = ReadOrientationPredictions(dir / "o.jsonl", &header);
  EXPECT_EQ(header.centres, clusters.centres);
  EXPECT_EQ(header.direction, clusters.direction);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read.at(0).cluster, 2);
  EXPECT_EQ(kDirectionNames[static_cast<size_t>(read.at(0).direction)], "front-left");
  EXPECT_EQ(read.at(3).cluster_probabilities, (std::vector<double>{0.5, 0.25, 0.25}));
  // Frame lines alone (an external method's file) read too; a bad name is refused by line.
  core::WriteFileAtomically(dir / "bare.jsonl",
                            R"({"frame": 1, "cluster": 0, "direction8": "back"})"
                            "\n");
  EXPECT_EQ(ReadOrientationPredictions(dir / "bare.jsonl", &header).at(1).direction,
            DirectionIndex("back"));
  EXPECT_EQ(header.num_clusters, 0);
  core::WriteFileAtomically(dir / "bad.jsonl", R"({"frame": 1, "cluster": 0, "direction8": "up"})"
                                               "\n");
  try {
    ReadOrientationPredictions(dir / "bad.jsonl");
    ADD_FAILURE() << "accepted direction8 up";
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.jsonl:1"));
  }
}

}  // namespace
}  // namespace posebench::methods
