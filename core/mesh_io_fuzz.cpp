// Fuzz target: mesh files through our assimp wrapper (core/mesh_io.h), textures included. The first
// byte picks the file extension (assimp chooses the importer by it and by the content), the rest
// is the file. Seeds: a textured quad written by core::WriteMeshPly and WriteMeshObj here, and
// scripts/fuzz.sh adds the small models of assimp-testmodels and glmark2-data (docs/fuzzing.md).
#include <array>
#include <string>
#include <vector>

#include "core/internal/fuzz_target.h"
#include "core/mesh_io.h"

namespace core = posebench::core;

namespace {

// The importer is chosen by extension; scripts/fuzz.sh prefixes its seeds with the same indices.
constexpr std::array<const char*, 8> kExtensions = {"obj", "ply",  "stl", "dae",
                                                    "zae", "gltf", "glb", "3ds"};

}  // namespace

POSEBENCH_FUZZ_TARGET(mesh_io_fuzz, data) {
  if (data.empty()) return;
  const char* extension = kExtensions[data[0] % kExtensions.size()];
  const auto path =
      core::internal::WriteFuzzFile(std::string("mesh.") + extension, data.subspan(1));
  core::internal::ExpectSuccessOrBadInput([&] { core::LoadMesh(path); });
}

POSEBENCH_FUZZ_SEEDS(mesh_io_fuzz) {
  core::TriangleMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.normals.assign(4, Eigen::Vector3f(0, 0, 1));
  mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  const auto dir = core::internal::FuzzScratchDir() / "seeds";
  std::filesystem::create_directories(dir);
  core::WriteMeshPly(dir / "quad.ply", mesh);
  core::WriteMeshObj(dir / "quad.obj", mesh);
  return {std::string(1, '\1') + core::internal::ReadFuzzFile(dir / "quad.ply"),
          std::string(1, '\0') + core::internal::ReadFuzzFile(dir / "quad.obj")};
}
