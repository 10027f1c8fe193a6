#include "bodymodels/gltf_body.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/temp_dir.h"

namespace posebench::bodymodels {
namespace {

const char* kSimpleSkin = "/usr/share/assimp/models/glTF2/simple_skin/simple_skin.gltf";

// simple_skin has two unnamed joint nodes (node1 at y = 1, node2 below it): the root and the
// spine chain map to node1, every other joint to node2.
GltfBodyOptions SimpleSkinMap() {
  GltfBodyOptions options;
  for (int j = 0; j < kNumJoints; ++j)
    options.joint_nodes[static_cast<size_t>(j)] = j == 0 ? "node1" : "node2";
  return options;
}

TEST(GltfBody, ReadsTheSkinnedMeshAndFoldsWeightsOntoCanonicalJoints) {
  if (!std::filesystem::exists(kSimpleSkin)) GTEST_SKIP() << "assimp-testmodels not installed";
  const BodyModel body = LoadGltfBody(kSimpleSkin, SimpleSkinMap());
  EXPECT_EQ(body.rest_mesh.num_vertices(), 10u);
  EXPECT_EQ(body.rest_mesh.num_triangles(), 8u);
  ASSERT_EQ(body.rig.weights.size(), 10u);
  for (const VertexWeights& w : body.rig.weights) {
    float sum = 0.0f;
    for (int k = 0; k < kMaxInfluences; ++k) {
      const int j = w.joints[static_cast<size_t>(k)];
      if (j >= 0) {
        EXPECT_TRUE(j == 0 || j == 1) << j;  // node1 -> HipCenter, node2 -> Spine (lowest index).
        sum += w.weights[static_cast<size_t>(k)];
      }
    }
    EXPECT_NEAR(sum, 1.0f, 1e-6f);
  }
  // The bottom row is bound to the first joint only, the top row to the second only.
  EXPECT_EQ(body.rig.weights[0].joints[0], 0);
  EXPECT_FLOAT_EQ(body.rig.weights[0].weights[0], 1.0f);
  EXPECT_EQ(body.rig.weights[9].joints[0], 1);
  // Joint positions from the inverse bind matrices (the file's are translations by (-0.5, -1, 0)).
  EXPECT_NEAR(body.rig.joints_m[0].x(), 0.5f, 1e-6f) << body.rig.joints_m[0].transpose();
  EXPECT_NEAR(body.rig.joints_m[0].y(), 1.0f, 1e-6f) << body.rig.joints_m[0].transpose();
  EXPECT_NEAR(body.rig.joints_m[1].y(), 1.0f, 1e-6f) << body.rig.joints_m[1].transpose();
}

TEST(GltfBody, UnknownNodeNamesTheJointMapKey) {
  if (!std::filesystem::exists(kSimpleSkin)) GTEST_SKIP() << "assimp-testmodels not installed";
  GltfBodyOptions options = SimpleSkinMap();
  options.joint_nodes[5] = "elbow";
  try {
    LoadGltfBody(kSimpleSkin, options);
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_THAT(e.what(), testing::StartsWith("joint_map.ElbowLeft: no node named 'elbow'"));
  }
}

TEST(GltfBody, BadFileAndConfigErrorsNameTheirSource) {
  core::ScopedTempDir dir("gltf");
  core::WriteFileAtomically(dir / "bad.gltf", "{ not json");
  EXPECT_THROW(LoadGltfBody(dir / "bad.gltf", SimpleSkinMap()), core::Error);
  try {
    LoadGltfBody(dir / "bad.gltf", SimpleSkinMap());
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("bad.gltf"));
  }
  core::WriteFileAtomically(dir / "map.yaml", "joint_map:\n  HipCenter: a\n");
  try {
    LoadGltfBodyConfig(dir / "map.yaml");
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    EXPECT_THAT(e.what(), testing::HasSubstr("Spine"));
  }
}

}  // namespace
}  // namespace posebench::bodymodels
