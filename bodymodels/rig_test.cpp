#include "bodymodels/rig.h"

#include <cmath>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bodymodels/base_mesh.h"
#include "bodymodels/body_model.h"
#include "bodymodels/cache.h"
#include "bodymodels/internal/geometry.h"
#include "bodymodels/internal/test_bodies.h"
#include "bodymodels/skeleton.h"
#include "core/error.h"
#include "core/temp_dir.h"

namespace posebench::bodymodels {
namespace {

using internal::TestCapsuleBody;
using internal::TestMakeHumanBody;

TEST(BaseMesh, MakeHumanMainComponentHasTheIssuesVertexAndTriangleCounts) {
  BaseMeshSummary summary;
  const core::TriangleMesh mesh = LoadMakeHumanMesh(&summary);
  EXPECT_EQ(mesh.num_vertices(), 13380u);
  EXPECT_EQ(mesh.num_triangles(), 26756u);
  EXPECT_EQ(summary.file_vertices, 53512u);  // Split at every face corner in the Collada file.
  EXPECT_EQ(summary.dropped_meshes, 1u);     // The eyes.
  EXPECT_EQ(summary.dropped_components, 0u);
  const Eigen::AlignedBox3f box = mesh.Bounds();
  EXPECT_NEAR(box.sizes().y(), 1.66f, 0.005f);
  EXPECT_NEAR(box.min().y(), 0.0f, 0.005f);
  EXPECT_NEAR(box.center().x(), 0.0f, 1e-4f);
}

TEST(BaseMesh, MissingFileGivesBadInputNamingTheFile) {
  try {
    LoadBodyMesh("/nonexistent/human.zae");
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_THAT(e.what(), testing::HasSubstr("/nonexistent/human.zae"));
  }
}

TEST(BaseMesh, KeepLargestComponentDropsDetachedPieces) {
  core::TriangleMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {5, 5, 5}, {6, 5, 5}, {5, 6, 5}};
  mesh.triangles = {{0, 1, 2}, {1, 3, 2}, {4, 5, 6}};
  EXPECT_EQ(KeepLargestComponent(mesh), 1u);
  EXPECT_EQ(mesh.num_vertices(), 4u);
  EXPECT_EQ(mesh.num_triangles(), 2u);
}

TEST(Skeleton, IsATreeRootedAtHipCenterWithParentsFirst) {
  EXPECT_EQ(JointParent(Index(Joint::kHipCenter)), -1);
  for (int j = 1; j < kNumJoints; ++j) {
    EXPECT_GE(JointParent(j), 0);
    EXPECT_LT(JointParent(j), j);
    EXPECT_EQ(MirrorJoint(MirrorJoint(j)), j);
  }
  EXPECT_EQ(JointName(Index(Joint::kFootRight)), "FootRight");
  EXPECT_EQ(MirrorJoint(Index(Joint::kElbowLeft)), Index(Joint::kElbowRight));
}

TEST(Skeleton, EvaluationSubsetsHaveThePapersJoints) {
  const JointSubset& msig = MsigEvaluationJoints();
  EXPECT_EQ(msig.joints.size(), 19u);
  EXPECT_EQ(msig.paper_names.size(), 19u);
  const std::set<int> msig_set(msig.joints.begin(), msig.joints.end());
  EXPECT_EQ(msig_set.size(), 19u);
  EXPECT_EQ(msig_set.count(Index(Joint::kSpine)), 0u);
  const JointSubset& stereo = StereoEvaluationJoints();
  EXPECT_EQ(stereo.joints.size(), stereo.paper_names.size());
  EXPECT_EQ(stereo.joints[0], Index(Joint::kShoulderCenter));  // "Neck".
}

void ExpectValidWeights(const BodyModel& body) {
  ASSERT_EQ(body.rig.weights.size(), body.rest_mesh.num_vertices());
  for (const VertexWeights& w : body.rig.weights) {
    float sum = 0.0f;
    int used = 0;
    for (int k = 0; k < kMaxInfluences; ++k) {
      const int j = w.joints[static_cast<size_t>(k)];
      if (j < 0) {
        EXPECT_EQ(w.weights[static_cast<size_t>(k)], 0.0f);
        continue;
      }
      EXPECT_LT(j, kNumJoints);
      EXPECT_GE(w.weights[static_cast<size_t>(k)], 0.0f);
      sum += w.weights[static_cast<size_t>(k)];
      ++used;
    }
    ASSERT_GE(used, 1);
    ASSERT_LE(used, kMaxInfluences);
    ASSERT_NEAR(sum, 1.0f, 1e-6f);
  }
}

TEST(Rig, MakeHumanWeightsSumToOneWithAtMostFourInfluences) {
  ExpectValidWeights(TestMakeHumanBody());
}
TEST(Rig, CapsuleWeightsSumToOneWithAtMostFourInfluences) {
  ExpectValidWeights(TestCapsuleBody());
}

void ExpectJointsInside(const BodyModel& body) {
  for (int j = 0; j < kNumJoints; ++j)
    EXPECT_TRUE(internal::PointInsideMesh(body.rest_mesh,
                                          body.rig.joints_m[static_cast<size_t>(j)].cast<double>()))
        << JointName(j);
}

TEST(Rig, EveryMakeHumanJointLiesInsideTheMesh) {
  ExpectJointsInside(TestMakeHumanBody());
}
TEST(Rig, EveryCapsuleJointLiesInsideTheMesh) {
  ExpectJointsInside(TestCapsuleBody());
}

TEST(Rig, PointInsideMeshAgreesWithAnAnalyticBox) {
  const BodyModel& body = TestCapsuleBody();
  EXPECT_FALSE(internal::PointInsideMesh(body.rest_mesh, Eigen::Vector3d(0, 2.0, 0)));
  EXPECT_FALSE(internal::PointInsideMesh(body.rest_mesh, Eigen::Vector3d(0.3, 0.5, 0)));
  EXPECT_TRUE(internal::PointInsideMesh(body.rest_mesh, Eigen::Vector3d(0, 1.2, 0.1)));
}

TEST(Rig, WeightsAreSmoothAcrossEdges) {
  // Bone-heat weights vary smoothly: along any mesh edge no joint's weight jumps by more than 0.75
  // (a nearest-bone rigid assignment would jump by 1 at every boundary). Measured: see the log.
  const BodyModel& body = TestMakeHumanBody();
  auto weight = [&](uint32_t v, int joint) {
    for (int k = 0; k < kMaxInfluences; ++k)
      if (body.rig.weights[v].joints[static_cast<size_t>(k)] == joint)
        return body.rig.weights[v].weights[static_cast<size_t>(k)];
    return 0.0f;
  };
  float worst = 0.0f;
  for (const auto& t : body.rest_mesh.triangles)
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < kNumJoints; ++j)
        worst = std::max(worst, std::abs(weight(t[static_cast<size_t>(k)], j) -
                                         weight(t[static_cast<size_t>((k + 1) % 3)], j)));
  std::printf("largest weight change along an edge: %.3f\n", static_cast<double>(worst));
  EXPECT_LT(worst, 0.75f);
}

TEST(Rig, SameMeshGivesIdenticalRigBytes) {
  const BodyModel& body = TestMakeHumanBody();
  const Rig again = AutoRig(body.rest_mesh);
  const uint64_t key = RigCacheKey(body.rest_mesh);
  EXPECT_EQ(EncodeRig(again, key), EncodeRig(body.rig, key));
}

TEST(Rig, CacheRoundTripsAndRejectsAStaleKey) {
  const BodyModel& body = TestCapsuleBody();
  const std::string bytes = EncodeRig(body.rig, 42);
  Rig decoded;
  ASSERT_TRUE(DecodeRig(bytes, 42, body.rest_mesh.num_vertices(), decoded));
  EXPECT_EQ(EncodeRig(decoded, 42), bytes);
  EXPECT_FALSE(DecodeRig(bytes, 43, body.rest_mesh.num_vertices(), decoded));
  EXPECT_FALSE(
      DecodeRig(bytes.substr(0, bytes.size() - 1), 42, body.rest_mesh.num_vertices(), decoded));
}

TEST(Rig, LoadMakeHumanBodyWritesAndThenReadsItsCache) {
  core::ScopedTempDir dir("bodymodels-cache");
  setenv("POSEBENCH_CACHE_DIR", dir.path().c_str(), 1);
  BodyLoadSummary first, second;
  const BodyModel built = LoadMakeHumanBody({}, &first);
  const BodyModel cached = LoadMakeHumanBody({}, &second);
  unsetenv("POSEBENCH_CACHE_DIR");
  EXPECT_FALSE(first.rig_from_cache);
  EXPECT_TRUE(second.rig_from_cache);
  EXPECT_EQ(first.rig_cache_file.parent_path(), dir.path());
  const uint64_t key = RigCacheKey(built.rest_mesh);
  EXPECT_EQ(EncodeRig(cached.rig, key), EncodeRig(TestMakeHumanBody().rig, key));
}

}  // namespace
}  // namespace posebench::bodymodels
