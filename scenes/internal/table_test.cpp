#include "scenes/internal/table.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace posebench::scenes::internal {
namespace {

TEST(Table, SquareAtZeroFacingUpWithTheTextureTiledPerPeriod) {
  const auto texture = MakeTableTexture(1, 0, 16);
  const core::TriangleMesh table = MakeTable(2.0, 0.25, texture);
  ASSERT_EQ(table.num_vertices(), 4u);
  ASSERT_EQ(table.num_triangles(), 2u);
  const Eigen::AlignedBox3f box = table.Bounds();
  EXPECT_EQ(box.min(), Eigen::Vector3f(-1, -1, 0));
  EXPECT_EQ(box.max(), Eigen::Vector3f(1, 1, 0));
  for (const auto& n : table.normals) EXPECT_EQ(n, Eigen::Vector3f::UnitZ());
  for (const auto& uv : table.uvs) EXPECT_TRUE(uv.x() == 0 || uv.x() == 8) << uv.transpose();
  ASSERT_EQ(table.materials.size(), 1u);
  EXPECT_EQ(table.materials[0].diffuse_texture, texture);
}

TEST(Table, TextureIsDeterministicPerFrame) {
  const auto a = MakeTableTexture(7, 3, 32);
  const auto b = MakeTableTexture(7, 3, 32);
  const auto c = MakeTableTexture(7, 4, 32);
  ASSERT_EQ(a->width(), 32);
  ASSERT_EQ(a->height(), 32);
  ASSERT_EQ(a->channels(), 3);
  EXPECT_TRUE(std::equal(a->pixels().begin(), a->pixels().end(), b->pixels().begin()));
  EXPECT_FALSE(std::equal(a->pixels().begin(), a->pixels().end(), c->pixels().begin()));
}

}  // namespace
}  // namespace posebench::scenes::internal
