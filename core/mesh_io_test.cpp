#include "core/mesh_io.h"

#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <zlib.h>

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

// One triangle in Collada, with a skin controller so that <vertex_weights> is read too.
std::string ColladaTriangle() {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="tri-pos">
        <float_array id="tri-pos-array" count="9">0 0 0 1 0 0 0 1 0</float_array>
        <technique_common>
          <accessor source="#tri-pos-array" count="3" stride="3">
            <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
          </accessor>
        </technique_common>
      </source>
      <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_controllers>
    <controller id="skin"><skin source="#tri">
      <vertex_weights count="3"><vcount>1 1 1</vcount><v>0 0 0 0 0 0</v></vertex_weights>
    </skin></controller>
  </library_controllers>
  <library_visual_scenes>
    <visual_scene id="scene"><node id="n"><instance_geometry url="#tri"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
}

// `text` with its first `from` replaced by `to`.
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// An uncompressed ("stored") zip archive holding `files`.
std::string StoredZip(const std::vector<std::pair<std::string, std::string>>& files) {
  auto le = [](std::string& out, uint32_t value, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
  };
  std::string zip, directory;
  for (const auto& [name, data] : files) {
    const auto crc = static_cast<uint32_t>(
        crc32(0, reinterpret_cast<const Bytef*>(data.data()), static_cast<uInt>(data.size())));
    const auto offset = static_cast<uint32_t>(zip.size());
    const auto size = static_cast<uint32_t>(data.size());
    const auto name_length = static_cast<uint32_t>(name.size());
    zip += "PK\3\4";
    le(zip, 10, 2), le(zip, 0, 2), le(zip, 0, 2), le(zip, 0, 4), le(zip, crc, 4);
    le(zip, size, 4), le(zip, size, 4), le(zip, name_length, 2), le(zip, 0, 2);
    zip += name + data;
    directory += "PK\1\2";
    le(directory, 20, 2), le(directory, 10, 2), le(directory, 0, 2), le(directory, 0, 2);
    le(directory, 0, 4), le(directory, crc, 4), le(directory, size, 4), le(directory, size, 4);
    le(directory, name_length, 2), le(directory, 0, 2), le(directory, 0, 2), le(directory, 0, 2);
    le(directory, 0, 2), le(directory, 0, 4), le(directory, offset, 4);
    directory += name;
  }
  const auto directory_offset = static_cast<uint32_t>(zip.size());
  zip += directory + "PK\5\6";
  le(zip, 0, 4), le(zip, static_cast<uint32_t>(files.size()), 2);
  le(zip, static_cast<uint32_t>(files.size()), 2);
  le(zip, static_cast<uint32_t>(directory.size()), 4), le(zip, directory_offset, 4), le(zip, 0, 2);
  return zip;
}

// The bad-input message LoadMesh gives for `bytes` written to `name`, or "" when it loads.
std::string LoadError(const std::string& name, const std::string& bytes) {
  ScopedTempDir dir;
  WriteFileAtomically(dir.path() / name, bytes);
  try {
    LoadMesh(dir.path() / name);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput) << e.what();
    EXPECT_NE(std::string(e.what()).find((dir.path() / name).string()), std::string::npos);
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    return e.what();
  }
  return "";
}

// The pre-checks and the scene-tree check refuse none of the Collada, 3DS and binary glTF files of
// assimp-testmodels (some hold only cameras or lights and fail for that, with assimp's message).
TEST(LoadMesh, PreChecksPassEveryColladaAnd3dsTestModel) {
  const auto models = RequireDataFile("duck").parent_path().parent_path();
  int checked = 0;
  for (const char* folder : {"Collada", "3DS"}) {
    for (const auto& entry : std::filesystem::directory_iterator(models / folder)) {
      std::string extension = entry.path().extension().string();
      for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (extension != ".dae" && extension != ".zae" && extension != ".3ds") continue;
      ++checked;
      try {
        LoadMesh(entry.path());
      } catch (const Error& e) {
        for (const char* ours : {"bad Collada", "bad 3DS", "root node", "scene node", "mesh list",
                                 "children are missing", "nest deeper"}) {
          EXPECT_EQ(std::string(e.what()).find(ours), std::string::npos) << e.what();
        }
      }
    }
  }
  EXPECT_GE(checked, 35);  // 37 in assimp-testmodels 5.2.5.
  int binary_gltf = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(models)) {
    if (entry.path().extension() != ".glb") continue;
    ++binary_gltf;
    try {
      LoadMesh(entry.path());
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).find("bad binary glTF"), std::string::npos) << e.what();
    }
  }
  EXPECT_GE(binary_gltf, 5);
}

// assimp reserves a 3DS keyframe track at its stated key count (fuzzing: 55 GB from 4 KB).
TEST(LoadMesh, ThreeDsTrackWithMoreKeysThanBytesIsBadInput) {
  auto chunk = [](uint16_t id, const std::string& body) {
    std::string out;
    const auto length = static_cast<uint32_t>(6 + body.size());
    out.push_back(static_cast<char>(id & 0xff));
    out.push_back(static_cast<char>(id >> 8));
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((length >> (8 * i)) & 0xff));
    return out + body;
  };
  std::string track(10, '\0');  // 2^31 keys, room for 2 (appended: gcc 12 -O3 misreads +).
  track.append("\0\0\0\x80", 4).append(12, '\0');
  const std::string file = chunk(0x4d4d, chunk(0xb000, chunk(0xb002, chunk(0xb021, track))));
  const std::string error = LoadError("track.3ds", file);
  EXPECT_NE(
      error.find("bad 3DS file: keyframe track chunk 0xb021 at byte 18 states 2147483648 keys"),
      std::string::npos)
      << error;
  std::cout << "RELIABILITY | 3DS | track key count 2^31 | " << error << "\n";
}

TEST(LoadMesh, ReadsTheSmallColladaTriangle) {
  EXPECT_EQ(LoadError("tri.dae", ColladaTriangle()), "");
  EXPECT_EQ(LoadError("tri.zae", StoredZip({{"tri.dae", ColladaTriangle()}})), "");
}

// Debian's assimp grows a vector without end on a stray byte in <p> (fuzzing findings 11, 12).
TEST(LoadMesh, ColladaIndexListWithAStrayByteIsBadInputNamingTheElement) {
  const std::string bad = Replaced(ColladaTriangle(), "<p>0 1 2</p>", "<p>0 1 \x01 2</p>");
  std::cout << "RELIABILITY | Collada | byte 0x01 in <p> | " << LoadError("tri.dae", bad) << "\n";
  std::cout << "RELIABILITY | Collada | the same in a .zae | "
            << LoadError("tri.zae", StoredZip({{"tri.dae", bad}})) << "\n";
  EXPECT_NE(LoadError("tri.dae", bad).find(":14: bad Collada file: <p> holds '\\x01'"),
            std::string::npos)
      << LoadError("tri.dae", bad);
  EXPECT_NE(LoadError("tri.zae", StoredZip({{"tri.dae", bad}})).find("tri.dae:14: bad Collada"),
            std::string::npos);
  EXPECT_NE(LoadError("tri.xml", bad).find("bad Collada"), std::string::npos);  // Sniffed.
  EXPECT_NE(
      LoadError("tri.dae", Replaced(ColladaTriangle(), "<p>0 1 2</p>", "<p>0 1 <!-- x --> 2</p>"))
          .find("markup inside <p>"),
      std::string::npos);
}

TEST(LoadMesh, ColladaCountsBeyondTheDataAreBadInput) {
  const std::vector<std::array<std::string, 3>> cases = {
      {R"(count="9">0 0 0)", R"(count="900000000">0 0 0)", "holds 9 values"},
      {R"(<triangles count="1">)", R"(<triangles count="100000000">)", "its <p> elements hold 3"},
      {R"(offset="0"/><p>)", R"(offset="2000000000"/><p>)", "with 2000000001 inputs"},
      {R"(offset="0"/><p>)", R"(offset="-1"/><p>)", "not an integer in 0..2147483647"},
      {R"(count="3" stride="3")", R"(count="300000000" stride="3")", "reads 900000000 values"},
      {R"(<vertex_weights count="3">)", R"(<vertex_weights count="30000000">)", "3 <vcount>"},
      {"<vcount>1 1 1</vcount>", "<vcount>1 1 100000000</vcount>", "adds up to 100000002"},
      {R"(<vertex_weights count="3"><vcount>1 1 1</vcount><v>0 0 0 0 0 0</v>)",
       R"(<vertex_weights count="2"><vcount>1 1</vcount><v>0 0 0 0</v>)",
       "has fewer entries than the 3 positions of geometry 'tri'"},
  };
  for (const auto& [from, to, message] : cases) {
    const std::string error = LoadError("tri.dae", Replaced(ColladaTriangle(), from, to));
    EXPECT_NE(error.find(message), std::string::npos) << to << ": " << error;
    std::cout << "RELIABILITY | Collada | " << to << " | " << error << "\n";  // docs/reliability.md
  }
}

// One textured triangle in glTF 2: positions and 4 image bytes in one embedded buffer, the image
// in a bufferView with `image` as its JSON (so that assimp imports it as an embedded texture).
std::string GltfTriangle(
    const std::string& image = R"({"bufferView":1,"mimeType":"image/png"})",
    const std::string& buffer_header = "data:application/octet-stream;base64") {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"material":0}]}],)"
         R"("materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],)"
         R"("textures":[{"source":0}],"images":[)" +
         image +
         R"(],"accessors":[{"bufferView":0,"componentType":5126,"count":3,)"
         R"("type":"VEC3","min":[0,0,0],"max":[1,1,0]}],)"
         R"("bufferViews":[{"buffer":0,"byteLength":36},)"
         R"({"buffer":0,"byteOffset":36,"byteLength":4}],"buffers":[{"byteLength":40,"uri":")" +
         buffer_header + R"(,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAA=="}]})";
}

// assimp's glTF importers take an embedded image's extension as strchr(mimeType, '/') + 1 without
// a check: a mimeType without '/' made them read address 0x1 (fuzzing, finding 18).
TEST(LoadMesh, GltfImageTypeWithoutASlashIsBadInputNamingTheKey) {
  EXPECT_EQ(LoadError("tri.gltf", GltfTriangle()), "");
  EXPECT_NE(LoadError("tri.gltf", GltfTriangle(R"({"bufferView":1,"mimeType":"image`png"})"))
                .find("bad glTF: images[0].mimeType: 'image`png' is no MIME type"),
            std::string::npos);
  // assimp reads the mimeType up to its first NUL, and the first of duplicate keys.
  EXPECT_NE(LoadError("tri.gltf", GltfTriangle(R"({"bufferView":1,"mimeType":"image\u0000/png"})"))
                .find("images[0].mimeType"),
            std::string::npos);
  EXPECT_NE(LoadError("tri.gltf", GltfTriangle(R"({"bufferView":1,"mimeType":"imagepng",)"
                                               R"("mimeType":"image/png"})"))
                .find("images[0].mimeType"),
            std::string::npos);
  EXPECT_EQ(LoadError("tri.gltf", GltfTriangle(R"({"bufferView":1,"mimeType":"image/png",)"
                                               R"("mimeType":"imagepng"})")),
            "");
  // A data URI's media type is the mimeType of the image it holds.
  EXPECT_NE(LoadError("tri.gltf", GltfTriangle(R"({"uri":"data:imagepng;base64,AAAAAA=="})"))
                .find("bad glTF: images[0].uri: data URI media type 'imagepng' has no '/'"),
            std::string::npos);
  EXPECT_EQ(LoadError("tri.gltf", GltfTriangle(R"({"uri":"data:image/png;base64,AAAAAA=="})")), "");
  // The same in a binary glTF: the JSON chunk is checked.
  std::string json = GltfTriangle(R"({"bufferView":1,"mimeType":"image`png"})");
  json.resize((json.size() + 3) / 4 * 4, ' ');
  auto le = [](uint32_t value) {
    std::string out;
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
    return out;
  };
  const std::string glb = "glTF" + le(2) + le(static_cast<uint32_t>(20 + json.size())) +
                          le(static_cast<uint32_t>(json.size())) + "JSON" + json;
  EXPECT_NE(LoadError("tri.glb", glb).find("images[0].mimeType"), std::string::npos);
}

// assimp's data-URI parser keeps the header's offsets in a signed char; JSON that does not parse
// (assimp's reader takes invalid UTF-8, which could hide a key from the check) is refused.
TEST(LoadMesh, GltfLongDataUriHeaderAndBadJsonAreBadInput) {
  const std::string header = "data:application/octet-stream;x=";
  EXPECT_EQ(LoadError("tri.gltf",
                      GltfTriangle(R"({"bufferView":1,"mimeType":"image/png"})",
                                   header + std::string(127 - 8 - header.size(), 'y') + ";base64")),
            "");
  EXPECT_NE(LoadError("tri.gltf",
                      GltfTriangle(R"({"bufferView":1,"mimeType":"image/png"})",
                                   header + std::string(127 - 7 - header.size(), 'y') + ";base64"))
                .find("bad glTF: buffers[0].uri: data URI header of 128 characters"),
            std::string::npos);
  EXPECT_NE(LoadError("tri.gltf", GltfTriangle(R"({"bufferView":1,"mimeType":"image/png","name":")"
                                               "\xff"
                                               R"("})"))
                .find("bad glTF: "),
            std::string::npos);
}

// The glTF check refuses none of the glTF 1 and 2 models of assimp-testmodels.
TEST(LoadMesh, GltfCheckPassesEveryGltfTestModel) {
  const auto models = RequireDataFile("duck").parent_path().parent_path();
  int checked = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(models)) {
    if (entry.path().extension() != ".gltf" && entry.path().extension() != ".glb") continue;
    ++checked;
    try {
      LoadMesh(entry.path());
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).find("bad glTF"), std::string::npos) << e.what();
    }
  }
  EXPECT_GE(checked, 50);  // 53 in assimp-testmodels 5.2.5.
}

// assimp sizes a PLY mesh by its first vertex and first face element and writes later ones past
// the arrays (fuzzing, finding 19: heap corruption).
TEST(LoadMesh, PlyWithASecondVertexOrFaceElementIsBadInput) {
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const std::string list = "property list uchar int vertex_indices\n";
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz;
  const std::string data = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_EQ(LoadError("tri.ply", head + "element face 1\n" + list + "end_header\n" + data), "");
  EXPECT_NE(LoadError("tri.ply", head + "element vertex 5\n" + xyz + "element face 1\n" + list +
                                     "end_header\n" + data + std::string("0 0 0\n") + "0 0 0\n")
                .find("tri.ply:7: bad PLY header: a second vertex element"),
            std::string::npos);
  for (const char* second : {"face", "tristrips"}) {
    EXPECT_NE(LoadError("tri.ply", head + "element face 1\n" + list + "element " + second + " 2\n" +
                                       list + "end_header\n" + data + "3 0 1 2\n3 0 1 2\n")
                  .find("tri.ply:9: bad PLY header: a second face or tristrips element"),
              std::string::npos)
        << second;
  }
}

// The PLY header check refuses none of the (valid) PLY models of assimp-testmodels.
TEST(LoadMesh, PlyHeaderCheckPassesEveryPlyTestModel) {
  const auto models = RequireDataFile("duck").parent_path().parent_path();
  int checked = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(models)) {
    std::string extension = entry.path().extension().string();
    for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    // assimp-testmodels' invalid/empty.ply is empty: refused for that, rightly.
    if (extension != ".ply" || entry.path().parent_path().filename() == "invalid") continue;
    ++checked;
    try {
      LoadMesh(entry.path());
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).find("bad PLY header"), std::string::npos) << e.what();
    }
  }
  EXPECT_GE(checked, 5);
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

TEST(WriteMeshPly, WritesTheBytesOfEncodeMeshPly) {
  TriangleMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.normals.assign(3, Eigen::Vector3f(0, 0, 1));
  mesh.triangles = {{0, 1, 2}};
  ScopedTempDir dir;
  WriteMeshPly(dir.path() / "tri.ply", mesh);
  EXPECT_EQ(ReadFileToString(dir.path() / "tri.ply"), EncodeMeshPly(mesh));
}

// A BOP-style model (bop_toolkit's load_ply): millimetres, normals, uchar colours, no UVs.
TEST(WriteMeshPly, OptionsScalePositionsAddColoursAndDropUvsAndAttributes) {
  TriangleMesh mesh;
  mesh.positions = {{0, 0, 0}, {0.25f, 0, 0}, {0, 0.5f, 0}};
  mesh.normals.assign(3, Eigen::Vector3f(0, 0, 1));
  mesh.uvs.assign(3, Eigen::Vector2f(0.5f, 0.5f));
  mesh.triangles = {{0, 1, 2}};
  mesh.vertex_int_attributes["part"] = {3, 4, 5};
  PlyWriteOptions options;
  options.position_scale = 1000.0;
  options.comment = "model duck, millimetres";
  options.vertex_rgb = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
  options.uvs = false;
  options.vertex_attributes = false;
  const std::string bytes = EncodeMeshPly(mesh, options);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment model duck, millimetres\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(bytes.substr(0, header.size()), header);
  ASSERT_EQ(bytes.size(), header.size() + 3 * (6 * 4 + 3) + (1 + 3 * 4));
  float x1 = 0;  // Vertex 1's x: after vertex 0's 27 bytes.
  std::memcpy(&x1, bytes.data() + header.size() + 27, 4);
  EXPECT_EQ(x1, 250.0f);
  EXPECT_EQ(static_cast<uint8_t>(bytes[header.size() + 27 + 24 + 1]), 255u);  // Vertex 1 green.

  ScopedTempDir dir;
  WriteMeshPly(dir.path() / "model.ply", mesh, options);
  const TriangleMesh back = LoadMesh(dir.path() / "model.ply");
  ASSERT_EQ(back.num_triangles(), 1u);
  EXPECT_TRUE(back.uvs.empty());
  EXPECT_TRUE(back.Bounds().max().isApprox(Eigen::Vector3f(250, 500, 0)));

  options.comment.clear();
  EXPECT_EQ(EncodeMeshPly(mesh, options).find("comment"), std::string::npos);
  options.vertex_rgb.pop_back();
  try {
    EncodeMeshPly(mesh, options);
    ADD_FAILURE() << "a colour missing was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("2 PLY vertex colours for 3 vertices"), std::string::npos)
        << e.what();
  }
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
