#include "core/mesh_io.h"

#include <gtest/gtest.h>

#include "core/data_paths.h"
#include "core/error.h"
#include "core/file.h"
#include "core/temp_dir.h"

namespace posebench::core {
namespace {

TEST(LoadMesh, ReadsTheStanfordBunnyFromObj) {
  const TriangleMesh bunny = LoadMesh(RequireDataFile("bunny"));
  EXPECT_EQ(bunny.num_vertices(), 34835u);
  EXPECT_EQ(bunny.num_triangles(), 69666u);
  EXPECT_EQ(bunny.normals.size(), bunny.num_vertices());
  EXPECT_TRUE(bunny.uvs.empty());
  ASSERT_EQ(bunny.materials.size(), 1u);
  EXPECT_TRUE(bunny.triangle_materials.empty());
  for (const auto& n : bunny.normals) ASSERT_NEAR(n.norm(), 1.0f, 1e-4f);
}

TEST(LoadMesh, ReadsTheColladaDuckWithItsTgaTexture) {
  const TriangleMesh duck = LoadMesh(RequireDataFile("duck"));
  EXPECT_EQ(duck.num_vertices(), 2399u);
  EXPECT_EQ(duck.num_triangles(), 4212u);
  EXPECT_EQ(duck.uvs.size(), duck.num_vertices());
  ASSERT_EQ(duck.materials.size(), 1u);
  ASSERT_NE(duck.materials[0].diffuse_texture, nullptr);
  EXPECT_GT(duck.materials[0].diffuse_texture->width(), 0);
  EXPECT_GE(duck.materials[0].diffuse_texture->channels(), 3);
}

TEST(LoadMesh, ReadsTheZippedMakeHumanMeshWithEmbeddedEyeTexture) {
  const TriangleMesh human = LoadMesh(RequireDataFile("makehuman"));
  EXPECT_EQ(human.num_vertices(), 15593u);
  EXPECT_EQ(human.num_triangles(), 28796u);  // Body 26,756 + eyes 2,040.
  ASSERT_EQ(human.materials.size(), 2u);
  EXPECT_EQ(human.materials[0].name, "DefaultSkin");
  EXPECT_EQ(human.materials[0].diffuse_texture, nullptr);
  ASSERT_NE(human.materials[1].diffuse_texture, nullptr);  // PNG inside the .zae archive.
  EXPECT_GT(human.materials[1].diffuse_texture->width(), 0);
  ASSERT_EQ(human.triangle_materials.size(), human.num_triangles());
  // Metres, Y up: about 1.66 m tall standing on y = 0.
  const Eigen::AlignedBox3f box = human.Bounds();
  EXPECT_NEAR(box.max().y(), 1.66f, 0.01f);
  EXPECT_NEAR(box.min().y(), 0.0f, 0.01f);
}

TEST(LoadMesh, AppliesTheScale) {
  const TriangleMesh bunny = LoadMesh(RequireDataFile("bunny"), {.scale = 0.1});
  EXPECT_NEAR(bunny.Bounds().max().x(), 0.1f, 1e-4f);
}

TEST(LoadMesh, MissingFileIsBadInputNamingIt) {
  try {
    LoadMesh("/nonexistent/mesh.obj");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/mesh.obj"), std::string::npos);
  }
}

TEST(LoadMesh, GarbageFileIsBadInputNamingIt) {
  ScopedTempDir dir;
  const auto path = dir.path() / "garbage.ply";
  WriteFileAtomically(path, "ply\nthis is not a ply file\n");
  try {
    LoadMesh(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

// Corner positions of every triangle must match; vertex order may differ after a reload.
void ExpectSameTriangles(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.num_triangles(), b.num_triangles());
  for (size_t t = 0; t < a.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(a.positions[a.triangles[t][k]].isApprox(b.positions[b.triangles[t][k]], 1e-6f))
          << "triangle " << t << " corner " << k;
    }
  }
}

TEST(WriteMeshPly, RoundTripsThroughLoadMesh) {
  const TriangleMesh human = LoadMesh(RequireDataFile("makehuman"), {.load_textures = false});
  ScopedTempDir dir;
  WriteMeshPly(dir.path() / "human.ply", human);
  const TriangleMesh back = LoadMesh(dir.path() / "human.ply");
  EXPECT_EQ(back.num_vertices(), human.num_vertices());
  ExpectSameTriangles(human, back);
  ASSERT_EQ(back.uvs.size(), back.num_vertices());
  for (size_t v = 0; v < human.num_vertices(); ++v) {
    ASSERT_TRUE(human.positions[v] == back.positions[v]) << "binary floats are exact, vertex " << v;
    ASSERT_TRUE(human.uvs[v].isApprox(back.uvs[v], 1e-6f)) << v;
  }
}

TEST(WriteMeshPly, StoresVertexAttributesAsProperties) {
  TriangleMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  mesh.vertex_int_attributes["part"] = {3, 4, 5};
  mesh.vertex_float_attributes["embedding"] = {3, std::vector<float>(9, 0.5f)};
  ScopedTempDir dir;
  WriteMeshPly(dir.path() / "tri.ply", mesh);
  const std::string bytes = ReadFileToString(dir.path() / "tri.ply");
  EXPECT_NE(bytes.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(bytes.find("property int part\n"), std::string::npos);
  EXPECT_NE(bytes.find("property float embedding_2\n"), std::string::npos);
  const size_t header = bytes.find("end_header\n") + 11;
  EXPECT_EQ(bytes.size() - header, 3u * (3 * 4 + 4 + 3 * 4) + (1 + 3 * 4));
  EXPECT_EQ(LoadMesh(dir.path() / "tri.ply").num_triangles(), 1u);
}

TEST(WriteMeshObj, RoundTripsWithMaterialsAndTextures) {
  const TriangleMesh human = LoadMesh(RequireDataFile("makehuman"));
  ScopedTempDir dir;
  WriteMeshObj(dir.path() / "human.obj", human);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "human.mtl"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "human_1.png"));
  const TriangleMesh back = LoadMesh(dir.path() / "human.obj");
  EXPECT_EQ(back.num_vertices(), human.num_vertices());
  ExpectSameTriangles(human, back);
  ASSERT_EQ(back.materials.size(), 2u);
  EXPECT_TRUE(back.materials[0].diffuse_rgb.isApprox(human.materials[0].diffuse_rgb, 1e-5f));
  ASSERT_NE(back.materials[1].diffuse_texture, nullptr);
  EXPECT_TRUE(SameContents<uint8_t>(back.materials[1].diffuse_texture->view(),
                                    human.materials[1].diffuse_texture->view()));
}

}  // namespace
}  // namespace posebench::core
