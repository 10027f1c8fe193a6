#include "core/mesh.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace posebench::core {
namespace {

// A unit cube centred at the origin, 12 triangles wound counter-clockwise seen from outside.
TriangleMesh UnitCube() {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i)
    mesh.positions.emplace_back((i & 1) - 0.5f, ((i >> 1) & 1) - 0.5f, ((i >> 2) & 1) - 0.5f);
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

TEST(TriangleMesh, CubeHasAreaSixAndOutwardNormals) {
  TriangleMesh cube = UnitCube();
  cube.Validate("cube");
  EXPECT_NEAR(cube.SurfaceArea(), 6.0, 1e-9);
  cube.ComputeVertexNormals();
  for (size_t i = 0; i < cube.num_vertices(); ++i) {
    // Corner normals point away from the centre, along the diagonal.
    EXPECT_GT(cube.normals[i].dot(cube.positions[i]), 0.8f) << "vertex " << i;
    EXPECT_NEAR(cube.normals[i].norm(), 1.0f, 1e-6f);
  }
  EXPECT_TRUE(cube.Bounds().isApprox(
      Eigen::AlignedBox3f(Eigen::Vector3f::Constant(-0.5f), Eigen::Vector3f::Constant(0.5f))));
}

TEST(TriangleMesh, ValidateRefusesBrokenMeshes) {
  TriangleMesh bad_index = UnitCube();
  bad_index.triangles[3][1] = 8;
  EXPECT_THROW(bad_index.Validate("mesh.obj"), Error);
  TriangleMesh bad_attribute = UnitCube();
  bad_attribute.vertex_int_attributes["part"] = std::vector<int32_t>(7, 0);
  EXPECT_THROW(bad_attribute.Validate("mesh.obj"), Error);
  TriangleMesh nan = UnitCube();
  nan.positions[2].x() = std::numeric_limits<float>::quiet_NaN();
  try {
    nan.Validate("mesh.obj");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "mesh.obj: vertex 2 has a non-finite position");
  }
}

}  // namespace
}  // namespace posebench::core
